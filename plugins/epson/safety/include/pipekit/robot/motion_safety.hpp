#pragma once
// The motion safety check every robot node runs on every joint target before anything moves
// (docs/epson-nodes.md, "The safety rules"). Robot-agnostic: it knows joint limits and rated speeds,
// a workspace box in the robot base frame, the table's height and the speed fractions a cell allows,
// and it asks an ArmGeometry (the arm's forward kinematics) where the flange and the tool point are.
//
// The rules, in the order they are checked:
//   1. the target has as many joints as the arm, and every number is finite;
//   2. speed_fraction lies in [min_speed_fraction, max_speed_fraction];
//   3. every target joint lies inside its limits (kLimitToleranceRad of round-off allowed);
//   4. when the caller says which tool pose the joints are meant to reach, forward kinematics of the
//      target agrees with it (a wrong IK branch or a stale model is caught here);
//   5. at the target, the tool point and the flange lie inside the workspace box, the tool point at
//      least min_tool_height_m and the flange at least min_flange_height_m above the table;
//   6. the same along the path: the joint-space straight line from the current joints to the target
//      (what a point-to-point move follows) is sampled so densely that the tool point moves at most
//      path_step_m between two samples, and rule 5 is checked at every sample, the start included.
//      A joint move can swing the gripper through the table even when both ends are fine.
//
// Real-time rules: check_motion() is noexcept and allocates nothing; the reason is formatted into the
// Verdict's own buffer. Limits are checked once, by check_safety_limits(), when a node is configured.
//
//   pipekit::robot::MotionChecker checker(limits, geometry);   // once, at configure time
//   const pipekit::robot::Verdict v = checker.check_motion(current, target, 0.5, &X_BT_target);
//   if (!v) reject(v.reason());  // "joint J3 target 230.000 deg is outside its limits [-51.000, 225.000] deg"

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace pipekit::robot {

/// The most joints an arm described here may have.
inline constexpr std::size_t kMaxJoints = 8;
/// A target this close outside a joint limit counts as on it: an IK round trip is ~1e-15 rad off.
inline constexpr double kLimitToleranceRad = 1e-9;
/// The most samples of one path; a path that would need more is refused (it cannot happen with
/// path_step_m >= 1 mm and the levers of an arm of a few metres).
inline constexpr std::size_t kMaxPathSamples = 200000;

/// One joint as the safety check sees it.
struct JointSafety {
  std::array<char, 16> name{};   ///< for messages ("J3"), NUL-terminated
  double min_rad = 0.0;          ///< lower limit
  double max_rad = 0.0;          ///< upper limit
  double max_speed_rad_s = 0.0;  ///< rated speed at speed_fraction 1
  /// An upper bound on the distance from this joint's axis to the tool point and to the flange [m]:
  /// a joint step of d rad moves them at most lever_m * d. Sets the density of the path samples.
  double lever_m = 0.0;
};

/// Everything the check enforces. Frames: the robot base B, metres, z up.
struct SafetyLimits {
  std::size_t joint_count = 0;
  std::array<JointSafety, kMaxJoints> joints{};
  Eigen::Vector3d workspace_min_m = Eigen::Vector3d::Zero();  ///< box the tool point and flange stay in
  Eigen::Vector3d workspace_max_m = Eigen::Vector3d::Zero();
  double table_z_m = 0.0;            ///< height of the table top in the base frame
  double min_tool_height_m = 0.02;   ///< the tool point stays this far above the table
  double min_flange_height_m = 0.05; ///< and the flange this far (the gripper's body is between them)
  double min_speed_fraction = 0.01;  ///< slowest accepted speed_fraction
  double max_speed_fraction = 1.0;   ///< fastest accepted speed_fraction (a cell may cap it lower)
  double path_step_m = 0.005;        ///< most tool-point travel between two checked path samples
  /// Rule 4: how far forward kinematics of the target may be from the stated tool pose.
  double target_position_tolerance_m = 1e-6;
  double target_orientation_tolerance_rad = 1e-6;
};

/// Every problem of a SafetyLimits, one sentence each (empty when usable): non-finite numbers, an empty
/// or inverted box or joint range, a table above the box, speed fractions outside (0, 1] or inverted.
[[nodiscard]] std::vector<std::string> check_safety_limits(const SafetyLimits& limits);

/// Where an arm's flange and tool are for given joints: its forward kinematics.
class ArmGeometry {
 public:
  virtual ~ArmGeometry() = default;
  /// Poses of the flange F and the tool T in the base B. Must be noexcept and allocation-free.
  virtual void forward(std::span<const double> joints_rad, Eigen::Isometry3d& X_BF,
                       Eigen::Isometry3d& X_BT) const noexcept = 0;
};

/// Which rule refused a motion.
enum class Rule : std::uint8_t {
  kNone,            ///< nothing refused: the motion is allowed
  kJointCount,      ///< the target (or the current joints) has the wrong number of joints
  kInvalidInput,    ///< a NaN or infinite joint, speed or pose
  kSpeed,           ///< speed_fraction outside [min_speed_fraction, max_speed_fraction]
  kJointLimit,      ///< a target joint outside its limits
  kTargetMismatch,  ///< forward kinematics of the target is not the stated tool pose
  kWorkspace,       ///< the tool point or the flange leaves the workspace box
  kTableClearance,  ///< the tool point or the flange comes too close to the table
  kPathTooLong,     ///< the path would need more than kMaxPathSamples samples
};

/// "none", "joint count", "invalid input", "speed", "joint limit", "target mismatch", "workspace",
/// "table clearance", "path too long".
[[nodiscard]] const char* to_string(Rule rule) noexcept;

/// The outcome of one check: allowed, or the rule that refused it and a sentence saying why.
struct Verdict {
  bool ok = true;
  Rule rule = Rule::kNone;
  bool on_path = false;       ///< the violation lies between the ends (rule 6), not at the target
  double path_fraction = 0;   ///< where along the path, 0 = the current joints, 1 = the target
  std::array<char, 256> text{};

  explicit operator bool() const noexcept { return ok; }
  /// Why it was refused; empty when ok.
  [[nodiscard]] std::string_view reason() const noexcept { return text.data(); }
};

class MotionChecker {
 public:
  /// limits must pass check_safety_limits() (the node checks them at configure time); the geometry
  /// must outlive the checker.
  MotionChecker(const SafetyLimits& limits, const ArmGeometry& geometry) noexcept
      : limits_(limits), geometry_(&geometry) {}

  [[nodiscard]] const SafetyLimits& limits() const noexcept { return limits_; }

  /// Checks a joint move from `from_rad` (where the arm is) to `to_rad` at speed_fraction. X_BT_target,
  /// when not null, is the tool pose `to_rad` is meant to reach (rule 4). noexcept, no allocation.
  [[nodiscard]] Verdict check_motion(std::span<const double> from_rad, std::span<const double> to_rad,
                                     double speed_fraction, const Eigen::Isometry3d* X_BT_target) const noexcept;

  /// Rules 5 for one set of joints (no limits, no path): the tool point and the flange in the box and
  /// above the table. noexcept, no allocation.
  [[nodiscard]] Verdict check_pose(std::span<const double> joints_rad) const noexcept;

  /// Number of samples (intervals) check_motion() uses for this path: the tool moves at most
  /// path_step_m between two of them. At least 1.
  [[nodiscard]] std::size_t path_intervals(std::span<const double> from_rad, std::span<const double> to_rad) const noexcept;

 private:
  enum class Where : std::uint8_t { kTarget, kStart, kPath, kPose };
  /// Rule 5 at one configuration (s along the path); writes a refusal into v and returns false.
  bool check_point(std::span<const double> joints_rad, Verdict& v, Where at, double s) const noexcept;

  SafetyLimits limits_;
  const ArmGeometry* geometry_;
};

}  // namespace pipekit::robot
