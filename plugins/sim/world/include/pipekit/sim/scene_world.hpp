#pragma once
// SceneWorld: the pipekit::sim::World of the simulated Kinect v2 cell, loaded from a scene file
// (resource type `sim_world`, plugin `sim`). docs/sim-world.md has the scene format and the rules
// for grasping, knocking over and releasing.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "pipekit/node.hpp"
#include "pipekit/params.hpp"
#include "pipekit/sim/scene.hpp"
#include "pipekit/sim/world.hpp"

namespace pipekit::sim {

/// The gripper as the world's collision and grasp checks see it, in the tool frame T (the tool point
/// between the fingertips; y: the closing direction; z: away from the flange). Two finger boxes at
/// +-(opening/2 + thickness/2) along y, reaching from the tool point finger_length_m towards the
/// flange; above them a palm box.
struct GripperGeometry {
  double finger_length_m = 0.10;
  double finger_width_m = 0.02;      ///< along the tool's x
  double finger_thickness_m = 0.008; ///< along the tool's y
  double palm_width_m = 0.13;        ///< along y
  double palm_depth_m = 0.05;        ///< along x
  double palm_height_m = 0.04;       ///< along z, above the fingers
  double grasp_min_fraction = 0.30;  ///< the tool point must be at 30 % ... 95 % of the object's height
  double grasp_max_fraction = 0.95;
};

/// The resource's parameters. Everything but `scene` overrides what the scene file says.
struct SceneWorldParams {
  Path scene;
  Path objects;
  std::string placement = "scene";
  int object = 0;
  int position = 0;
  int region = 0;
  double yaw_deg = 0.0;
  std::int64_t seed = -1;
  std::vector<std::int64_t> classes;
  std::vector<std::int64_t> count;
  double min_gap_m = -1.0;
  std::string area = "scatter";
  bool chessboard = false;
  double finger_length_m = GripperGeometry{}.finger_length_m;
  double finger_width_m = GripperGeometry{}.finger_width_m;
  double finger_thickness_m = GripperGeometry{}.finger_thickness_m;
  double palm_width_m = GripperGeometry{}.palm_width_m;
  double palm_depth_m = GripperGeometry{}.palm_depth_m;
  double palm_height_m = GripperGeometry{}.palm_height_m;

  void visit(ParamVisitor& v) {
    v.field("scene", scene,
            "scene file (configs/scenes/*.yaml), relative to the pipeline file; not set: the shipped "
            "configs/scenes/paper.yaml");
    v.field("objects", objects, "object catalogue replacing the scene's `objects:`; empty = the scene's");
    v.field("placement", placement,
            "initial placement: scene (as the file says), none (empty table), paper_position (`object` at "
            "`position`), grasp_region (`object` in `region`, pose from `seed`), random (scatter rules, `seed`)")
        .choices({"scene", "none", "paper_position", "grasp_region", "random"});
    v.field("object", object, "paper_position, grasp_region: the object's class (the paper's number); 0 = unset")
        .min(0);
    v.field("position", position, "paper_position: which of the paper's localisation positions, 1 ... 4; 0 = unset")
        .min(0);
    v.field("region", region, "grasp_region: which grasp region, 1 ... 6; 0 = unset").min(0);
    v.field("yaw_deg", yaw_deg, "paper_position: the object's yaw about the vertical").unit("deg");
    v.field("seed", seed, "grasp_region, random: the seed of the initial pose(s); -1 = the scene's").min(-1);
    v.field("classes", classes, "random placement and scatter(): the classes drawn from; empty = the scene's");
    v.field("count", count,
            "random placement and scatter(): how many objects, [n] or [min, max]; empty = the scene's");
    v.field("min_gap_m", min_gap_m, "random placement and scatter(): clearance between objects; -1 = the scene's")
        .unit("m")
        .min(-1);
    v.field("area", area,
            "random placement and scatter(): where the footprints lie: scatter (the scene's scatter.area) or "
            "pick_area (the scene's pick area, which the arm reaches)")
        .choices({"scatter", "pick_area"});
    v.field("chessboard", chessboard, "mount the scene's chessboard on the flange (calibration)");
    v.field("finger_length_m", finger_length_m, "gripper finger length, from the tool point towards the flange")
        .unit("m")
        .min(0.001);
    v.field("finger_width_m", finger_width_m, "gripper finger width, across the closing direction").unit("m").min(0.001);
    v.field("finger_thickness_m", finger_thickness_m, "gripper finger thickness, along the closing direction")
        .unit("m")
        .min(0.001);
    v.field("palm_width_m", palm_width_m, "gripper palm width, along the closing direction").unit("m").min(0.001);
    v.field("palm_depth_m", palm_depth_m, "gripper palm depth, across the closing direction").unit("m").min(0.001);
    v.field("palm_height_m", palm_height_m, "gripper palm height, above the fingers").unit("m").min(0.001);
  }
};

/// A problem with the parameters or the files they name: the parameter to blame, and the message
/// (file:line:col: ... for problems inside the scene or catalogue).
struct WorldLoadError {
  std::string param;
  std::string message;
};

/// sim_world: the simulated cell shared by sim_kinect (draws snapshot()), sim_robot (set_arm along its
/// paths) and sim_gripper (set_jaws, grasp, release).
///
/// Params:
///   scene               path     (required)  scene file, e.g. configs/scenes/paper.yaml
///   objects             path     ""          catalogue replacing the scene's `objects:`
///   placement           string   scene       scene | none | paper_position | grasp_region | random
///   object              int      0           paper_position, grasp_region: class 1 ... 20
///   position            int      0           paper_position: 1 ... 4
///   region              int      0           grasp_region: 1 ... 6
///   yaw_deg             float    0 [deg]     paper_position: the object's yaw
///   seed                int      -1          grasp_region, random: -1 = the scene's
///   classes             int list []          random, scatter(): classes drawn from; [] = the scene's
///   count               int list []          random, scatter(): [n] or [min, max]; [] = the scene's
///   min_gap_m           float    -1 [m]      random, scatter(): clearance; -1 = the scene's
///   chessboard          bool     false       mount the chessboard on the flange
///   finger_length_m ... palm_height_m [m]    the gripper's boxes (GripperGeometry)
/// Example:
///   resources:
///     world:
///       type: sim_world
///       params: {scene: ../configs/scenes/paper.yaml, placement: grasp_region, object: 13, region: 4, seed: 2}
class SceneWorld final : public World {
 public:
  using Params = SceneWorldParams;

  static ResourceSpec spec() {
    return ResourceSpec::make<Params>("The simulated work cell: table, bin, the paper's 20 objects, gripper contact");
  }
  void configure(Config& cfg) override;

  /// Loads the scene and carries out its placement; on failure the world is left as it was.
  [[nodiscard]] std::vector<WorldLoadError> load(const SceneWorldParams& params);

  [[nodiscard]] std::shared_ptr<const WorldSnapshot> snapshot() const override;
  void set_arm(const ArmState& arm) override;
  void set_jaws(const JawState& jaws) override;
  GraspOutcome grasp(double opening_m) override;
  int release() override;
  bool place_object(int id, const Pose& X_BO) override;
  bool scatter(std::uint64_t seed, std::string* error) override;

  /// The loaded scene (empty before load()).
  [[nodiscard]] const Scene& scene() const { return scene_; }
  [[nodiscard]] const GripperGeometry& gripper() const { return gripper_; }
  /// The scatter rules after the parameters' overrides.
  [[nodiscard]] const ScatterSpec& scatter_spec() const { return scatter_; }

 private:
  void publish_locked();
  void put_objects_locked(const std::vector<Placed>& placed);
  void check_contacts_locked(const ArmState* previous);
  void knock_over_locked(ObjectState& object, const Eigen::Vector3d& push_B);
  void settle_locked(ObjectState& object, double surface_z_m);
  void update_chessboard_locked();

  mutable std::mutex mutex_;
  Scene scene_;
  GripperGeometry gripper_;
  ScatterSpec scatter_;
  WorldSnapshot state_;
  std::shared_ptr<const WorldSnapshot> published_ = std::make_shared<const WorldSnapshot>();
  int held_id_ = -1;
  Eigen::Isometry3d X_TO_held_ = Eigen::Isometry3d::Identity();
  double held_width_m_ = 0.0;  ///< what the jaws closed to on the held object
};

}  // namespace pipekit::sim
