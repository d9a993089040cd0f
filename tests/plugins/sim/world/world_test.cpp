// SceneWorld's semantics: carrying, releasing into the bin, onto the table and off it; knocking over
// against a clean descent; every grasp refusal with its reason; place_object; the chessboard on the
// flange; snapshots while another thread moves the arm.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "pipekit/sim/scene_world.hpp"
#include "test_support.hpp"

namespace pipekit::sim {
namespace {

using ::testing::HasSubstr;
using testing::arm_at;
using testing::find_object;
using testing::move_line;
using testing::paper_scene;
using testing::tilt;
using testing::tool_down;

constexpr double kOpen = 0.10;

// One object of class `object` at paper position `position` (1: (0.8, 0.2) ... 4: (0.6, 0.6)).
std::unique_ptr<SceneWorld> world_with(int object, int position, SceneWorldParams p = {}) {
  auto world = std::make_unique<SceneWorld>();
  p.scene.value = paper_scene();
  p.placement = "paper_position";
  p.object = object;
  p.position = position;
  const auto errors = world->load(p);
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors[0].message);
  return world;
}

JawState jaws(double opening) { return {opening, true}; }

// From 0.30 m above the table straight down to height z over (x, y), jaws open.
Eigen::Isometry3d descend(SceneWorld& w, double x, double y, double z, double yaw = 0.0) {
  w.set_jaws(jaws(kOpen));
  const Eigen::Isometry3d above = tool_down(x, y, 0.30, yaw);
  w.set_arm(arm_at(above));
  const Eigen::Isometry3d at = tool_down(x, y, z, yaw);
  move_line(w, above, at);
  return at;
}

TEST(World, OpenFingersDescendingOverACanDoNotKnockItAndTheGraspHoldsIt) {
  auto w = world_with(1, 4);  // pepsi can, 66 mm, at (0.6, 0.6)
  const Eigen::Isometry3d at = descend(*w, 0.6, 0.6, 0.07);
  const auto before = w->snapshot();
  EXPECT_FALSE(before->objects[0].knocked_over);
  EXPECT_EQ(before->objects[0].X_BO.position_m.z, 0.0);
  const GraspOutcome g = w->grasp(kOpen);
  EXPECT_EQ(g.object_id, 1) << g.reason;
  EXPECT_EQ(g.reason, "");
  const auto held = w->snapshot();
  EXPECT_TRUE(held->objects[0].attached);
  EXPECT_NEAR(held->jaws.opening_m, 0.066, 1e-9) << "the jaws closed onto the can";
  // It moves with the tool.
  const Eigen::Isometry3d up = tool_down(0.6, 0.6, 0.35);
  move_line(*w, at, up);
  const auto s = w->snapshot();
  EXPECT_NEAR(s->objects[0].X_BO.position_m.z, 0.35 - 0.07, 1e-9);
  EXPECT_NEAR(s->objects[0].X_BO.position_m.x, 0.6, 1e-9);
  EXPECT_GT(s->version, held->version);
}

TEST(World, AFingerLandingOnACanKnocksItOverOntoItsSide) {
  auto w = world_with(1, 4);
  // Tool pointing down: its y is the base's -y, so the finger at +y_T is 0.054 m towards -y. Put that
  // finger right over the can's centre.
  const double finger = kOpen / 2 + w->gripper().finger_thickness_m / 2;
  descend(*w, 0.6, 0.6 + finger, 0.07);
  const auto s = w->snapshot();
  const ObjectState& can = s->objects[0];
  EXPECT_TRUE(can.knocked_over);
  EXPECT_NEAR(tilt(can), std::numbers::pi / 2, 1e-9) << "laid on its side";
  // Resting on the table: its lowest point at z 0, i.e. the axis one radius up.
  const Eigen::Vector3d mid = to_eigen(can.X_BO) * Eigen::Vector3d(0, 0, can.height_m / 2);
  EXPECT_NEAR(mid.z(), 0.033, 1e-9);
  EXPECT_FALSE(can.attached);
  // A knocked-over object cannot be grasped.
  w->set_arm(arm_at(tool_down(mid.x(), mid.y(), 0.05)));
  const GraspOutcome g = w->grasp(kOpen);
  EXPECT_EQ(g.object_id, -1);
  EXPECT_EQ(g.reason, "object 1 (pepsi_can) is knocked over: put it back upright before grasping it");
}

TEST(World, APalmComingDownOnATallBottleKnocksItOver) {
  auto w = world_with(18, 4);  // 235.5 mm
  // The fingers are 0.10 m long: a tool point at 0.10 m brings the palm down to 0.20 m, into the bottle.
  descend(*w, 0.6, 0.6, 0.10);
  EXPECT_TRUE(w->snapshot()->objects[0].knocked_over);
  auto ok = world_with(18, 4);
  descend(*ok, 0.6, 0.6, 0.15);
  EXPECT_FALSE(ok->snapshot()->objects[0].knocked_over);
  EXPECT_EQ(ok->grasp(kOpen).object_id, 1);
}

TEST(World, AnArmSweepingSidewaysThroughAnObjectKnocksItAwayFromTheFinger) {
  auto w = world_with(1, 4);
  w->set_jaws(jaws(kOpen));
  // Low, beside the can, then across it along +x: the fingers sweep through it.
  const Eigen::Isometry3d start = tool_down(0.45, 0.6, 0.05, std::numbers::pi / 2);
  w->set_arm(arm_at(start));
  EXPECT_FALSE(w->snapshot()->objects[0].knocked_over);
  move_line(*w, start, tool_down(0.75, 0.6, 0.05, std::numbers::pi / 2));
  const ObjectState can = w->snapshot()->objects[0];
  EXPECT_TRUE(can.knocked_over);
  EXPECT_GT(can.X_BO.position_m.x, 0.6) << "pushed along the motion";
}

TEST(World, ReleaseOverTheBinDropsItInUpright) {
  auto w = world_with(5, 1);  // water bottle at (0.8, 0.2)
  const Eigen::Isometry3d at = descend(*w, 0.8, 0.2, 0.14, 0.4);
  ASSERT_EQ(w->grasp(kOpen).object_id, 1);
  const Eigen::Isometry3d high = tool_down(0.8, 0.2, 0.45, 0.4);
  move_line(*w, at, high);
  const Eigen::Isometry3d over_bin = tool_down(0.32, -0.28, 0.45, 0.4);
  move_line(*w, high, over_bin);
  EXPECT_EQ(w->release(), 1);
  const ObjectState o = w->snapshot()->objects[0];
  EXPECT_TRUE(o.in_bin);
  EXPECT_FALSE(o.attached);
  EXPECT_FALSE(o.knocked_over);
  EXPECT_EQ(o.X_BO.position_m.z, 0.005) << "on the bin's floor";
  EXPECT_NEAR(o.X_BO.position_m.x, 0.32, 1e-9);
  EXPECT_NEAR(o.X_BO.position_m.y, -0.28, 1e-9);
  EXPECT_NEAR(tilt(o), 0.0, 1e-9);
  EXPECT_EQ(w->release(), -1) << "nothing held any more";
  // Out of play: the arm sweeping over the bin leaves it alone, and it cannot be grasped again.
  w->set_arm(arm_at(tool_down(0.32, -0.28, 0.10)));
  EXPECT_EQ(w->grasp(kOpen).object_id, -1);
}

TEST(World, ReleaseAboveTheTableSettlesItUprightKeepingXYAndYaw) {
  auto w = world_with(10, 4);  // the juice box, 63 x 40 mm, yaw 0: close across its 40 mm side (y)
  const Eigen::Isometry3d at = descend(*w, 0.6, 0.6, 0.09);
  ASSERT_EQ(w->grasp(kOpen).object_id, 1);
  EXPECT_NEAR(w->snapshot()->jaws.opening_m, 0.040, 1e-9);
  const Eigen::Isometry3d high = tool_down(0.6, 0.6, 0.40);
  move_line(*w, at, high);
  const Eigen::Isometry3d turned = tool_down(0.52, 0.45, 0.40, 0.5);
  move_line(*w, high, turned);
  EXPECT_EQ(w->release(), 1);
  const ObjectState o = w->snapshot()->objects[0];
  EXPECT_FALSE(o.in_bin);
  EXPECT_FALSE(o.knocked_over);
  EXPECT_EQ(o.X_BO.position_m.z, 0.0);
  EXPECT_NEAR(o.X_BO.position_m.x, 0.52, 1e-9);
  EXPECT_NEAR(o.X_BO.position_m.y, 0.45, 1e-9);
  EXPECT_NEAR(2 * std::atan2(o.X_BO.orientation.z, o.X_BO.orientation.w), 0.5, 1e-9);
  EXPECT_NEAR(tilt(o), 0.0, 1e-12);
  // The jaws opened clear of it: lowering the tool around it again and leaving leaves it standing.
  EXPECT_NEAR(w->snapshot()->jaws.opening_m, 0.044, 1e-9);
  const Eigen::Isometry3d low = tool_down(0.52, 0.45, 0.09, 0.5);
  move_line(*w, turned, low);
  move_line(*w, low, turned);
  EXPECT_FALSE(w->snapshot()->objects[0].knocked_over);
}

TEST(World, ReleaseWithTheObjectTiltedLaysItOnItsSide) {
  auto w = world_with(1, 4);
  const Eigen::Isometry3d at = descend(*w, 0.6, 0.6, 0.07);
  ASSERT_EQ(w->grasp(kOpen).object_id, 1);
  const Eigen::Isometry3d high = tool_down(0.6, 0.6, 0.40);
  move_line(*w, at, high);
  Eigen::Isometry3d tilted = high;
  tilted.linear() = Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitY()).toRotationMatrix() * high.linear();
  w->set_arm(arm_at(tilted));
  EXPECT_EQ(w->release(), 1);
  const ObjectState o = w->snapshot()->objects[0];
  EXPECT_TRUE(o.knocked_over);
  EXPECT_NEAR(tilt(o), std::numbers::pi / 2, 1e-9);
}

TEST(World, ReleaseBeyondTheTableDropsItToTheFloorOutOfPlay) {
  auto w = world_with(1, 4);
  descend(*w, 0.6, 0.6, 0.07);
  ASSERT_EQ(w->grasp(kOpen).object_id, 1);
  w->set_arm(arm_at(tool_down(0.6, 1.3, 0.40)));  // beyond the table's edge at y 1.10
  EXPECT_EQ(w->release(), 1);
  const ObjectState o = w->snapshot()->objects[0];
  EXPECT_NEAR(o.X_BO.position_m.z, -0.75, 1e-12);
  EXPECT_FALSE(o.in_bin);
  w->set_arm(arm_at(tool_down(0.6, 1.3, -0.70)));
  EXPECT_THAT(w->grasp(kOpen).reason, HasSubstr("no object between the jaws"));
}

TEST(World, GraspRefusalsSayWhy) {
  auto w = world_with(1, 4);  // pepsi can at (0.6, 0.6), 66 mm, 115.5 mm tall
  EXPECT_EQ(w->grasp(kOpen).reason, "the arm's pose is not known (no set_arm yet): nothing to grasp");
  // A failed grasp leaves the jaws closed; open them before moving on, as the gripper does.
  const auto move_open = [&](const Eigen::Isometry3d& X_BT) {
    w->set_jaws(jaws(kOpen));
    w->set_arm(arm_at(X_BT));
  };

  move_open(tool_down(0.3, 0.5, 0.07));
  EXPECT_EQ(w->grasp(kOpen).reason,
            "no object between the jaws (the nearest, object 1 (pepsi_can), is 0.3162 m from the tool point)");

  move_open(tool_down(0.6, 0.6, 0.07));
  EXPECT_EQ(w->grasp(0.0).reason, "the jaws were closed (opening 0 m): nothing can come between them");
  move_open(tool_down(0.6, 0.6, 0.07));
  EXPECT_EQ(w->grasp(0.05).reason, "object 1 (pepsi_can) is 0.066 m wide across the jaws, they open to 0.05 m");

  move_open(tool_down(0.6, 0.6, 0.02));
  EXPECT_EQ(w->grasp(kOpen).reason,
            "the tool point is at 17.3 % of the height of object 1 (pepsi_can) (0.02 of 0.1155 m); a grasp needs "
            "30 ... 95 %");
  move_open(tool_down(0.6, 0.6, 0.112));
  EXPECT_THAT(w->grasp(kOpen).reason, HasSubstr("the tool point is at 97 % of the height"));

  // 12 mm off along the closing direction (the base's y here): within reach of 100 mm jaws, not of 80.
  move_open(tool_down(0.6, 0.612, 0.07));
  EXPECT_EQ(w->grasp(0.08).reason,
            "object 1 (pepsi_can) is 0.012 m off the jaws' centre along the closing direction; the fingers centre "
            "it only within 0.007 m");
  // 15 mm across the closing direction: the 20 mm fingers miss the axis.
  move_open(tool_down(0.615, 0.6, 0.07));
  EXPECT_EQ(w->grasp(kOpen).reason,
            "the axis of object 1 (pepsi_can) is 0.015 m beside the fingers, across the closing direction (at most "
            "0.01 m)");
  EXPECT_FALSE(w->snapshot()->objects[0].knocked_over) << "none of these touched it";
  EXPECT_FALSE(w->snapshot()->objects[0].attached);
  EXPECT_EQ(w->snapshot()->jaws.opening_m, 0.0) << "the jaws closed on nothing";
  // Closed jaws arriving over the can land on it.
  w->set_arm(arm_at(tool_down(0.6, 0.6, 0.30)));
  move_line(*w, tool_down(0.6, 0.6, 0.30), tool_down(0.6, 0.6, 0.07));
  EXPECT_TRUE(w->snapshot()->objects[0].knocked_over);
}

TEST(World, JawsClosingAlongTheObjectsAxisAreRefused) {
  SceneWorldParams p;
  // Thin, long fingers far above and below the can, the palm 0.2 m behind it: only the grasp rule is
  // under test here.
  p.finger_length_m = 0.2;
  p.finger_width_m = p.finger_thickness_m = 0.001;
  p.palm_width_m = p.palm_depth_m = p.palm_height_m = 0.001;
  auto w = world_with(1, 4, p);
  Eigen::Isometry3d side = Eigen::Isometry3d::Identity();
  // Tool z along the base's x (a side approach), closing direction y along the base's z.
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, 1, 0);
  R.col(1) = Eigen::Vector3d(0, 0, 1);
  R.col(2) = Eigen::Vector3d(1, 0, 0);
  side.linear() = R;
  side.translation() = Eigen::Vector3d(0.6, 0.6, 0.07);
  w->set_jaws(jaws(0.3));
  w->set_arm(arm_at(side));
  EXPECT_EQ(w->grasp(0.3).reason,
            "the jaws close 90 deg off the horizontal of object 1 (pepsi_can) (at most 15 deg): the fingers would "
            "slide along it");
}

TEST(World, ASideGraspWithHorizontalJawsHolds) {
  auto w = world_with(1, 4);
  Eigen::Matrix3d R;  // tool z along the base's +x (approach), closing direction along the base's y
  R.col(0) = Eigen::Vector3d(0, 0, -1);
  R.col(1) = Eigen::Vector3d(0, 1, 0);
  R.col(2) = Eigen::Vector3d(1, 0, 0);
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.linear() = R;
  start.translation() = Eigen::Vector3d(0.45, 0.6, 0.07);
  w->set_jaws(jaws(kOpen));
  w->set_arm(arm_at(start));
  Eigen::Isometry3d at = start;
  at.translation().x() = 0.6;
  move_line(*w, start, at);
  EXPECT_FALSE(w->snapshot()->objects[0].knocked_over);
  EXPECT_EQ(w->grasp(kOpen).object_id, 1);
}

TEST(World, TheClosingFingersCentreTheObject) {
  auto w = world_with(1, 4);
  descend(*w, 0.6, 0.61, 0.07);  // 10 mm off along the closing direction: the fingers clear the can
  EXPECT_FALSE(w->snapshot()->objects[0].knocked_over);
  ASSERT_EQ(w->grasp(kOpen).object_id, 1);
  const ObjectState o = w->snapshot()->objects[0];
  EXPECT_NEAR(o.X_BO.position_m.y, 0.61, 1e-9) << "slid between the fingers";
  EXPECT_NEAR(o.X_BO.position_m.x, 0.6, 1e-9);
}

TEST(World, PlaceObjectPutsItBackUprightOnTheTable) {
  auto w = world_with(1, 4);
  descend(*w, 0.6, 0.6 + 0.054, 0.07);
  ASSERT_TRUE(w->snapshot()->objects[0].knocked_over);
  w->set_arm(arm_at(tool_down(0.6, 0.6, 0.4)));
  Pose X;
  X.position_m = {0.7, 0.5, 0.3};  // the height is not used: objects stand on the table
  X.orientation = to_quat(Eigen::Quaterniond(Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitZ())));
  EXPECT_TRUE(w->place_object(1, X));
  const ObjectState o = w->snapshot()->objects[0];
  EXPECT_FALSE(o.knocked_over);
  EXPECT_EQ(o.X_BO.position_m.x, 0.7);
  EXPECT_EQ(o.X_BO.position_m.y, 0.5);
  EXPECT_EQ(o.X_BO.position_m.z, 0.0);
  EXPECT_NEAR(2 * std::atan2(o.X_BO.orientation.z, o.X_BO.orientation.w), 0.25, 1e-12);
  EXPECT_FALSE(w->place_object(2, X)) << "no object 2";
  X.position_m = {2.0, 0.5, 0.0};
  EXPECT_TRUE(w->place_object(1, X));
  EXPECT_NEAR(w->snapshot()->objects[0].X_BO.position_m.z, -0.75, 1e-12) << "off the table: on the floor";
}

TEST(World, PosesThatAreNotPosesAreIgnored) {
  auto w = world_with(1, 4);
  w->set_jaws(jaws(kOpen));
  ArmState arm = arm_at(tool_down(0.6, 0.6, 0.07));
  arm.X_BT.position_m.x = std::nan("");
  w->set_arm(arm);
  EXPECT_FALSE(w->snapshot()->arm.valid);
  EXPECT_FALSE(w->snapshot()->objects[0].knocked_over);
  EXPECT_EQ(w->grasp(kOpen).reason, "the arm's pose is not known (no set_arm yet): nothing to grasp");
  Pose X;
  X.orientation = {0, 0, 0, 0};
  EXPECT_FALSE(w->place_object(1, X)) << "a zero quaternion is no orientation";
  X.orientation = {1, 0, 0, 0};
  X.position_m.y = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(w->place_object(1, X));
  EXPECT_EQ(w->snapshot()->objects[0].X_BO.position_m.x, 0.6);
}

TEST(World, TheChessboardFollowsTheFlange) {
  SceneWorldParams p;
  p.chessboard = true;
  auto w = world_with(1, 4, p);
  auto s = w->snapshot();
  ASSERT_TRUE(s->chessboard.has_value());
  EXPECT_TRUE(s->chessboard->attached_to_flange);
  EXPECT_EQ(s->chessboard->cols, 11);
  const Eigen::Isometry3d X_BT = tool_down(0.5, 0.3, 0.4, 0.3);
  const ArmState arm = arm_at(X_BT);
  w->set_arm(arm);
  s = w->snapshot();
  const Eigen::Isometry3d expected = to_eigen(arm.X_B_flange) * to_eigen(s->chessboard->X_F_board);
  EXPECT_TRUE(to_eigen(s->chessboard->X_B_board).isApprox(expected, 1e-12));
  // The paper's mount: the centre of the inner corners on the flange axis.
  const Eigen::Vector3d centre = to_eigen(s->chessboard->X_F_board) * Eigen::Vector3d(4.5 * 0.03, 3 * 0.03, 0);
  EXPECT_NEAR(centre.x(), 0.0, 1e-12);
  EXPECT_NEAR(centre.y(), 0.0, 1e-12);
}

TEST(World, SnapshotsAreImmutableAndVersioned) {
  auto w = world_with(1, 4);
  const auto first = w->snapshot();
  w->set_arm(arm_at(tool_down(0.5, 0.5, 0.3)));
  const auto second = w->snapshot();
  EXPECT_FALSE(first->arm.valid) << "an old snapshot does not change";
  EXPECT_TRUE(second->arm.valid);
  EXPECT_EQ(second->version, first->version + 1);
  EXPECT_EQ(w->snapshot(), second) << "no change, no new snapshot";
}

TEST(World, SnapshotsStayConsistentWhileAnotherThreadMovesTheArm) {
  auto w = world_with(1, 4);
  const Eigen::Isometry3d at = descend(*w, 0.6, 0.6, 0.07);
  ASSERT_EQ(w->grasp(kOpen).object_id, 1);
  std::atomic<bool> done{false};
  std::thread mover([&] {
    for (int i = 0; i < 3000; ++i) {
      const double t = i / 3000.0;
      w->set_arm(arm_at(tool_down(0.6 - 0.2 * t, 0.6, 0.07 + 0.3 * t, t)));
    }
    done = true;
  });
  std::uint64_t last = 0;
  int checked = 0;
  while (!done || checked == 0) {
    const auto s = w->snapshot();
    ASSERT_GE(s->version, last);
    last = s->version;
    // The held can is always where the tool is: 0.07 m below the tool point, on its axis.
    const Eigen::Isometry3d X_BT = to_eigen(s->arm.X_BT);
    const Eigen::Vector3d expected = X_BT * Eigen::Vector3d(0, 0, 0.07);
    const Vec3& p = s->objects[0].X_BO.position_m;
    ASSERT_NEAR(p.x, expected.x(), 1e-9);
    ASSERT_NEAR(p.z, expected.z(), 1e-9);
    ++checked;
  }
  mover.join();
  EXPECT_GT(checked, 0);
  EXPECT_NEAR(w->snapshot()->objects[0].X_BO.position_m.x, 0.4 + 0.2 / 3000, 1e-9);
  (void)at;
}

}  // namespace
}  // namespace pipekit::sim

namespace pipekit::sim {
namespace {

// The engine's side of configure(): parameters as a located Value map.
class FakeConfig final : public Config {
 public:
  explicit FakeConfig(Value params) : params_(std::move(params)) {}
  [[nodiscard]] const std::string& node_id() const override { return id_; }
  [[nodiscard]] const Value& param_values() const override { return params_; }
  [[nodiscard]] SourceLocation location() const override { return {"pipeline.yaml", 3, 3}; }

 protected:
  [[nodiscard]] std::shared_ptr<Resource> resource_for(std::string_view) const override { return nullptr; }

 private:
  std::string id_ = "world";
  Value params_;
};

Value located(Value v, int line) {
  v.set_where({"pipeline.yaml", line, 12});
  return v;
}

TEST(WorldConfigure, LoadsFromTheResourceParameters) {
  Value::Map map;
  map.emplace_back("scene", located(Value(paper_scene().string()), 5));
  map.emplace_back("placement", located(Value("paper_position"), 6));
  map.emplace_back("object", located(Value(13), 7));
  map.emplace_back("position", located(Value(3), 8));
  FakeConfig cfg{Value(std::move(map))};
  SceneWorld world;
  world.configure(cfg);
  const auto s = world.snapshot();
  ASSERT_EQ(s->objects.size(), 1U);
  EXPECT_EQ(s->objects[0].class_id, 13);
  EXPECT_EQ(s->objects[0].X_BO.position_m.x, 0.5);
  EXPECT_EQ(s->objects[0].X_BO.position_m.y, 0.7);
}

TEST(WorldConfigure, ProblemsAreConfigErrorsAtTheParameter) {
  testing::TempFile scene("scene.yaml", testing::small_scene("placement:\n  mode: explicit\n  objects:\n"
                                                             "    - {object: 27, x_m: 0.5, y_m: 0.3}\n"));
  Value::Map map;
  map.emplace_back("scene", located(Value(scene.str()), 5));
  FakeConfig cfg{Value(std::move(map))};
  SceneWorld world;
  try {
    world.configure(cfg);
    FAIL() << "configure accepted a scene with an unknown class";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where().str(), "pipeline.yaml:5:12");
    EXPECT_EQ(e.message(), "parameter 'scene': " + scene.str() +
                               ":11:16: placement: object 27 is not in the catalogue (paper_objects.yaml has "
                               "classes 1 ... 20)");
  }
  Value::Map no_object;
  no_object.emplace_back("scene", located(Value(paper_scene().string()), 5));
  no_object.emplace_back("placement", located(Value("grasp_region"), 6));
  no_object.emplace_back("region", located(Value(2), 7));
  FakeConfig cfg2{Value(std::move(no_object))};
  try {
    world.configure(cfg2);
    FAIL() << "configure accepted grasp_region without an object";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where().str(), "pipeline.yaml:3:3") << "object was not set: the resource's own line";
    EXPECT_EQ(e.message(), "parameter 'object': placement grasp_region needs `object`, the class to place (1 ... 20)");
  }
}

}  // namespace
}  // namespace pipekit::sim
