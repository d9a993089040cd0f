#pragma once
// pipekit::sim::World: the simulated work cell that the camera, robot and gripper simulators share
// (resource type `sim_world`, plugin `sim`). This header is the whole contract between them: the
// renderer draws a WorldSnapshot, the robot simulator moves the arm, the gripper simulator grasps
// and releases. Any plugin may implement or use it.
//
// Frames: everything is in the robot base frame {0} ("base"), metres, z up. An object's frame O sits
// at the centre of its bottom face, z along its axis; its parts are placed in O.
//
// Threads: every call is safe from any thread. A snapshot is immutable; a change makes a new one, so
// a renderer can draw one frame while the arm moves on.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipekit/node.hpp"
#include "pipekit/type.hpp"
#include "pipekit/types/geometry.hpp"

namespace pipekit::sim {

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
};

/// How a surface is coloured: a base colour and, for markings, a second colour laid out in the
/// part's own coordinates (so the markings move with the object).
enum class Pattern : std::uint8_t {
  kSolid,    ///< base only
  kBands,    ///< horizontal bands of `accent` along the part's z, period_m apart, half as wide
  kStripes,  ///< vertical stripes around a frustum (period_m of arc) or along a box's x
  kChecker,  ///< squares of period_m
  kLabel,    ///< one band of accent covering the middle third of the part's height (a can's label)
};

struct Material {
  Rgb base{200, 200, 200};
  Rgb accent{40, 40, 40};
  Pattern pattern = Pattern::kSolid;
  double period_m = 0.02;
  /// Near-infrared return strength seen by a time-of-flight camera, 0 ... 1: low values (black plastic,
  /// glossy foil) lose returns at an angle, 0 never returns.
  double ir_reflectivity = 0.8;
  /// 0 matte ... 1 mirror-like: a specular highlight in colour, and missing depth near normal incidence
  /// off-axis.
  double specularity = 0.0;
};

enum class ShapeKind : std::uint8_t {
  kBox,      ///< size_m = full extents along x, y, z; centred on the part origin
  kFrustum,  ///< a truncated cone along +z from z = 0 to z = height_m (a cylinder when the radii agree)
};

/// One solid of an object: cans and bottles are stacks of frusta (body, shoulder, neck, cap), boxes
/// are boxes, the concave object is two frusta meeting at a narrow waist.
struct Primitive {
  ShapeKind kind = ShapeKind::kBox;
  Pose X_OP;                    ///< the part's frame in the object's frame
  Vec3 size_m;                  ///< kBox
  double radius_bottom_m = 0;   ///< kFrustum, at z = 0
  double radius_top_m = 0;      ///< kFrustum, at z = height_m
  double height_m = 0;          ///< kFrustum
  Material material;
};

struct ObjectState {
  int id = 0;                 ///< unique in the world
  int class_id = 0;           ///< 1 ... 20: the paper's object number
  std::string label;          ///< the class's name ("pepsi_can" ...)
  Pose X_BO;                  ///< current pose
  double height_m = 0.0;      ///< true height (the paper's Table 3 for its objects)
  double grip_width_m = 0.0;  ///< width the jaws must close to, across the object at grasp height
  std::vector<Primitive> parts;
  bool attached = false;      ///< held by the gripper, moves with the tool
  bool in_bin = false;        ///< dropped into the bin: out of play
  bool knocked_over = false;  ///< hit by the gripper and tipped over (an experiment puts it back)
};

/// A box-shaped fixed item of the cell: the table top, the drop-off bin.
struct Fixture {
  std::string name;
  Pose X_BF;    ///< centre of the fixture's top face ("table") or of its floor ("bin")
  Vec3 size_m;  ///< extents; the bin is open at the top, with walls of wall_m
  double wall_m = 0.0;
  Material material;
};

/// A planar chessboard calibration target, squares of square_m, cols x rows squares (the paper's is
/// 11 x 8, 30 mm). Its frame has its origin at the first inner corner, x along the columns, y along
/// the rows, z out of the printed face.
struct Chessboard {
  int cols = 11;
  int rows = 8;
  double square_m = 0.030;
  double margin_m = 0.015;   ///< white border around the squares
  Pose X_B_board;            ///< current pose in the base
  Pose X_F_board;            ///< where it is fixed on the flange (used when attached)
  bool attached_to_flange = false;
};

/// Where the arm is (set by the robot simulator; the renderer does not draw the arm).
struct ArmState {
  std::vector<double> joints_rad;
  Pose X_B_flange;
  Pose X_BT;       ///< the tool (gripper centre)
  bool valid = false;
};

/// The jaws (set by the gripper simulator): the fingers' current opening.
struct JawState {
  double opening_m = 0.0;  ///< distance between the fingers' inner faces
  bool valid = false;
};

struct WorldSnapshot {
  std::uint64_t version = 0;  ///< grows with every change
  std::string scene_file;     ///< where the scene came from (for messages)
  Fixture table;
  std::optional<Fixture> bin;
  std::vector<ObjectState> objects;
  std::optional<Chessboard> chessboard;
  ArmState arm;
  JawState jaws;
};

/// What a grasp found.
struct GraspOutcome {
  int object_id = -1;  ///< the object now held, or -1
  std::string reason;  ///< why nothing was grasped ("no object between the jaws", "object 3 is
                       ///< 0.094 m wide, the jaws open to 0.080 m" ...)
};

class World : public Resource {
 public:
  /// The current state. Cheap: a shared immutable object.
  [[nodiscard]] virtual std::shared_ptr<const WorldSnapshot> snapshot() const = 0;

  /// The arm moved: attached objects (and an attached chessboard) move with the tool (the flange).
  /// A robot simulator calls this along the path, not only at its end: an object the fingers or the
  /// gripper body sweep through is knocked over.
  virtual void set_arm(const ArmState& arm) = 0;

  /// The jaws moved to an opening, without grasping (an open command, a move to an angle).
  virtual void set_jaws(const JawState& jaws) = 0;

  /// The jaws closed, opening at most opening_m between the fingers before closing: attaches the
  /// object whose grasp region contains the tool point and whose grip width fits, if any.
  virtual GraspOutcome grasp(double opening_m) = 0;

  /// The jaws opened: the held object (if any) is released where it is and settles on what is below
  /// it (the table, the bin, or the floor, which takes it out of play). Returns its id or -1.
  virtual int release() = 0;

  /// Puts an object at a pose, upright and free (an experiment resetting a knocked-over object).
  /// False if there is no such id.
  virtual bool place_object(int id, const Pose& X_BO) = 0;

  /// A new random scene: objects placed on the table without overlap, as the world's own parameters
  /// say (which objects, how many), from this seed; the same seed gives the same scene. False, with
  /// the reason in `error`, when the objects do not fit.
  virtual bool scatter(std::uint64_t seed, std::string* error) = 0;
};

}  // namespace pipekit::sim

PIPEKIT_PAYLOAD_TYPE(pipekit::sim::World, "pipekit/sim/World")
