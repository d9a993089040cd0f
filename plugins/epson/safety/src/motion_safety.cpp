#include "pipekit/robot/motion_safety.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numbers>

namespace pipekit::robot {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// Formats into the verdict's buffer (snprintf with a fixed buffer does not allocate) and marks it refused.
[[gnu::format(printf, 3, 4)]] Verdict& refuse(Verdict& v, Rule rule, const char* format, ...) noexcept {
  v.ok = false;
  v.rule = rule;
  va_list args;
  va_start(args, format);
  std::vsnprintf(v.text.data(), v.text.size(), format, args);
  va_end(args);
  return v;
}

Verdict refused(Rule rule, const char* text) noexcept {
  Verdict v;
  return refuse(v, rule, "%s", text);
}

bool all_finite(std::span<const double> values) noexcept {
  return std::all_of(values.begin(), values.end(), [](double x) { return std::isfinite(x); });
}

bool finite(const Eigen::Isometry3d& X) noexcept { return X.matrix().allFinite(); }

}  // namespace

const char* to_string(Rule rule) noexcept {
  switch (rule) {
    case Rule::kNone: return "none";
    case Rule::kJointCount: return "joint count";
    case Rule::kInvalidInput: return "invalid input";
    case Rule::kSpeed: return "speed";
    case Rule::kJointLimit: return "joint limit";
    case Rule::kTargetMismatch: return "target mismatch";
    case Rule::kWorkspace: return "workspace";
    case Rule::kTableClearance: return "table clearance";
    case Rule::kPathTooLong: return "path too long";
  }
  return "?";
}

std::vector<std::string> check_safety_limits(const SafetyLimits& limits) {
  std::vector<std::string> issues;
  const auto num = [](double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", x);
    return std::string(buffer);
  };
  if (limits.joint_count == 0 || limits.joint_count > kMaxJoints) {
    issues.push_back("the arm must have 1 to " + std::to_string(kMaxJoints) + " joints, not " +
                     std::to_string(limits.joint_count));
  }
  for (std::size_t i = 0; i < std::min(limits.joint_count, kMaxJoints); ++i) {
    const JointSafety& j = limits.joints[i];
    const std::string name = "joint " + std::string(j.name.data()[0] != '\0' ? j.name.data() : std::to_string(i + 1).c_str());
    if (!std::isfinite(j.min_rad) || !std::isfinite(j.max_rad) || !(j.min_rad < j.max_rad)) {
      issues.push_back(name + ": the limits [" + num(j.min_rad * kRadToDeg) + ", " + num(j.max_rad * kRadToDeg) +
                       "] deg are not a range");
    }
    if (!(j.max_speed_rad_s > 0.0) || !std::isfinite(j.max_speed_rad_s))
      issues.push_back(name + ": the rated speed must be positive, not " + num(j.max_speed_rad_s * kRadToDeg) + " deg/s");
    if (!(j.lever_m > 0.0) || !std::isfinite(j.lever_m))
      issues.push_back(name + ": the lever must be positive, not " + num(j.lever_m) + " m");
  }
  const char* axes = "xyz";
  for (int a = 0; a < 3; ++a) {
    const double lo = limits.workspace_min_m[a];
    const double hi = limits.workspace_max_m[a];
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
      issues.push_back(std::string("workspace: ") + axes[a] + " [" + num(lo) + ", " + num(hi) +
                       "] m is not a range (min must be below max)");
    }
  }
  if (!std::isfinite(limits.table_z_m)) issues.push_back("table_z_m is not a finite number");
  if (!(limits.min_tool_height_m >= 0.0) || !std::isfinite(limits.min_tool_height_m))
    issues.push_back("min_tool_height_m must be 0 or more, not " + num(limits.min_tool_height_m));
  if (!(limits.min_flange_height_m >= 0.0) || !std::isfinite(limits.min_flange_height_m))
    issues.push_back("min_flange_height_m must be 0 or more, not " + num(limits.min_flange_height_m));
  if (std::isfinite(limits.table_z_m) && std::isfinite(limits.workspace_max_m.z()) &&
      limits.table_z_m + std::max(limits.min_tool_height_m, 0.0) >= limits.workspace_max_m.z()) {
    issues.push_back("the table (z " + num(limits.table_z_m) + " m) plus min_tool_height_m leaves no room below the " +
                     "workspace's top (z " + num(limits.workspace_max_m.z()) + " m)");
  }
  if (!(limits.min_speed_fraction > 0.0) || !(limits.min_speed_fraction <= 1.0))
    issues.push_back("min_speed_fraction must be in (0, 1], not " + num(limits.min_speed_fraction));
  if (!(limits.max_speed_fraction > 0.0) || !(limits.max_speed_fraction <= 1.0))
    issues.push_back("max_speed_fraction must be in (0, 1], not " + num(limits.max_speed_fraction));
  if (limits.min_speed_fraction > limits.max_speed_fraction) {
    issues.push_back("min_speed_fraction " + num(limits.min_speed_fraction) + " is above max_speed_fraction " +
                     num(limits.max_speed_fraction));
  }
  if (!(limits.path_step_m >= 0.001) || !std::isfinite(limits.path_step_m))
    issues.push_back("path_step_m must be at least 0.001 m, not " + num(limits.path_step_m));
  if (!(limits.target_position_tolerance_m > 0.0) || !(limits.target_orientation_tolerance_rad > 0.0))
    issues.push_back("the target pose tolerances must be positive");
  return issues;
}

std::size_t MotionChecker::path_intervals(std::span<const double> from_rad, std::span<const double> to_rad) const noexcept {
  const std::size_t n = std::min({from_rad.size(), to_rad.size(), limits_.joint_count});
  double travel_m = 0.0;  // an upper bound on the tool point's (and the flange's) travel
  for (std::size_t i = 0; i < n; ++i) travel_m += std::abs(to_rad[i] - from_rad[i]) * limits_.joints[i].lever_m;
  const double intervals = std::ceil(travel_m / limits_.path_step_m);
  if (!(intervals >= 1.0)) return 1;
  if (intervals > static_cast<double>(kMaxPathSamples)) return kMaxPathSamples + 1;
  return static_cast<std::size_t>(intervals);
}

bool MotionChecker::check_point(std::span<const double> joints_rad, Verdict& v, Where at, double s) const noexcept {
  char where[64];
  const auto describe = [&] {
    switch (at) {
      case Where::kTarget: std::snprintf(where, sizeof where, "at the target"); break;
      case Where::kStart: std::snprintf(where, sizeof where, "at the current joints (the start of the path)"); break;
      case Where::kPath: std::snprintf(where, sizeof where, "on the path, %.0f%% of the way to the target", s * 100.0); break;
      case Where::kPose: std::snprintf(where, sizeof where, "at these joints"); break;
    }
    return where;
  };
  Eigen::Isometry3d X_BF;
  Eigen::Isometry3d X_BT;
  geometry_->forward(joints_rad, X_BF, X_BT);
  struct Point {
    const char* name;
    Eigen::Vector3d p;
    double min_height_m;
  };
  const Point points[2] = {{"tool point", X_BT.translation(), limits_.min_tool_height_m},
                           {"flange", X_BF.translation(), limits_.min_flange_height_m}};
  for (const Point& pt : points) {
    if (!pt.p.allFinite()) {
      refuse(v, Rule::kInvalidInput, "forward kinematics gave a non-finite %s %s", pt.name, describe());
      return false;
    }
    const double height_m = pt.p.z() - limits_.table_z_m;
    if (height_m < pt.min_height_m) {
      refuse(v, Rule::kTableClearance, "the %s is %.4f m above the table %s; at least %.4f m is required", pt.name,
             height_m, describe(), pt.min_height_m);
      return false;
    }
    const Eigen::Vector3d& lo = limits_.workspace_min_m;
    const Eigen::Vector3d& hi = limits_.workspace_max_m;
    if ((pt.p.array() < lo.array()).any() || (pt.p.array() > hi.array()).any()) {
      refuse(v, Rule::kWorkspace,
             "the %s (%.4f, %.4f, %.4f) m is outside the workspace x [%.3f, %.3f] y [%.3f, %.3f] z [%.3f, %.3f] m %s",
             pt.name, pt.p.x(), pt.p.y(), pt.p.z(), lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z(), describe());
      return false;
    }
  }
  return true;
}

Verdict MotionChecker::check_pose(std::span<const double> joints_rad) const noexcept {
  Verdict v;
  if (joints_rad.size() != limits_.joint_count) {
    return refuse(v, Rule::kJointCount, "%zu joints given, the arm has %zu", joints_rad.size(), limits_.joint_count);
  }
  if (!all_finite(joints_rad)) return refused(Rule::kInvalidInput, "a joint angle is not a finite number");
  check_point(joints_rad, v, Where::kPose, 0.0);
  return v;
}

Verdict MotionChecker::check_motion(std::span<const double> from_rad, std::span<const double> to_rad,
                                    double speed_fraction, const Eigen::Isometry3d* X_BT_target) const noexcept {
  Verdict v;
  const std::size_t n = limits_.joint_count;
  // Rule 1.
  if (n == 0 || n > kMaxJoints) return refused(Rule::kJointCount, "the safety limits describe no arm");
  if (to_rad.size() != n) {
    return refuse(v, Rule::kJointCount, "the target has %zu joints, the arm has %zu", to_rad.size(), n);
  }
  if (from_rad.size() != n) {
    return refuse(v, Rule::kJointCount, "the current joints have %zu values, the arm has %zu", from_rad.size(), n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(to_rad[i])) {
      return refuse(v, Rule::kInvalidInput, "joint %s target is not a finite number", limits_.joints[i].name.data());
    }
  }
  if (!all_finite(from_rad)) return refused(Rule::kInvalidInput, "the current joints are not all finite numbers");
  if (!std::isfinite(speed_fraction)) return refused(Rule::kInvalidInput, "speed_fraction is not a finite number");
  if (X_BT_target != nullptr && !finite(*X_BT_target)) {
    return refused(Rule::kInvalidInput, "the target tool pose is not finite");
  }
  // Rule 2.
  if (speed_fraction < limits_.min_speed_fraction || speed_fraction > limits_.max_speed_fraction) {
    return refuse(v, Rule::kSpeed, "speed_fraction %.4g is outside the allowed [%.4g, %.4g]", speed_fraction,
                  limits_.min_speed_fraction, limits_.max_speed_fraction);
  }
  // Rule 3.
  for (std::size_t i = 0; i < n; ++i) {
    const JointSafety& j = limits_.joints[i];
    if (to_rad[i] < j.min_rad - kLimitToleranceRad || to_rad[i] > j.max_rad + kLimitToleranceRad) {
      return refuse(v, Rule::kJointLimit, "joint %s target %.3f deg is outside its limits [%.3f, %.3f] deg",
                    j.name.data(), to_rad[i] * kRadToDeg, j.min_rad * kRadToDeg, j.max_rad * kRadToDeg);
    }
  }
  // Rule 4.
  if (X_BT_target != nullptr) {
    Eigen::Isometry3d X_BF;
    Eigen::Isometry3d X_BT;
    geometry_->forward(to_rad, X_BF, X_BT);
    const double dp = (X_BT.translation() - X_BT_target->translation()).norm();
    const Eigen::Matrix3d dR = X_BT.linear().transpose() * X_BT_target->linear();
    const double dr = std::acos(std::clamp((dR.trace() - 1.0) / 2.0, -1.0, 1.0));
    if (!(dp <= limits_.target_position_tolerance_m) || !(dr <= limits_.target_orientation_tolerance_rad)) {
      return refuse(v, Rule::kTargetMismatch,
                    "the target joints reach the tool pose %.6f m and %.6f deg away from the one asked for", dp,
                    dr * kRadToDeg);
    }
  }
  // Rule 5, then 6: the target first (its message is the clearest), then the path from the start.
  if (!check_point(to_rad, v, Where::kTarget, 1.0)) return v;
  const std::size_t intervals = path_intervals(from_rad, to_rad);
  if (intervals > kMaxPathSamples) {
    return refuse(v, Rule::kPathTooLong, "the path would need more than %zu samples to check", kMaxPathSamples);
  }
  std::array<double, kMaxJoints> q{};
  for (std::size_t k = 0; k < intervals; ++k) {
    const double s = static_cast<double>(k) / static_cast<double>(intervals);
    for (std::size_t i = 0; i < n; ++i) q[i] = from_rad[i] + (to_rad[i] - from_rad[i]) * s;
    if (!check_point(std::span<const double>(q.data(), n), v, k == 0 ? Where::kStart : Where::kPath, s)) {
      v.on_path = true;
      v.path_fraction = s;
      return v;
    }
  }
  return v;
}

}  // namespace pipekit::robot
