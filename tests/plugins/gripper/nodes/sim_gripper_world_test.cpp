// sim_gripper on the real simulated cell (sim_world of the plugin `sim`, the paper's scene): once made
// by the harness from YAML as a pipeline makes it, and once made here, so that the test can put the
// arm where a grasp is possible and look at the object afterwards.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "pipekit/sim/scene_world.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/robot.hpp"

namespace pipekit::gripper {
namespace {

using ::testing::HasSubstr;
using Harness = pipekit::testing::NodeHarness;

const std::string kScene = PIPEKIT_PAPER_SCENE;

GripperCommand open_cmd(std::uint64_t id) { return {id, GripperAction::kOpen, 0}; }
GripperCommand close_cmd(std::uint64_t id) { return {id, GripperAction::kClose, 0}; }

TEST(SimGripperInTheCell, GetsTheWorldFromYamlAndReportsItsReason) {
  pipekit::testing::HarnessOptions options;
  options.resources_yaml = "{world: {type: sim_world, params: {scene: " + kScene + "}}}";
  Harness h("sim_gripper", "{time_scale: 0}", options);
  h.push("command", close_cmd(1), Timestamp(1));
  h.push("command", open_cmd(2), Timestamp(2));
  const Status s = h.run();
  ASSERT_TRUE(s.is_ok()) << s.message();
  const auto states = h.values<GripperState>("state");
  ASSERT_EQ(states.size(), 3u);
  EXPECT_EQ(states[1].last_outcome, MotionOutcome::kDone);
  EXPECT_EQ(states[1].hold, GripperHold::kEmpty);
  // Nothing has told the world where the arm is.
  EXPECT_EQ(states[1].message, "the arm's pose is not known (no set_arm yet): nothing to grasp");
  EXPECT_EQ(states[2].hold, GripperHold::kEmpty);
  EXPECT_EQ(states[2].message, "");  // nothing to release
}

/// Hands the node the test's own SceneWorld. The harness calls configure() on a resource the test
/// provides, with no parameters, which would make a SceneWorld reload without a scene; this wrapper
/// forwards everything else.
class SharedWorld final : public sim::World {
 public:
  explicit SharedWorld(std::shared_ptr<sim::World> world) : world_(std::move(world)) {}
  void configure(Config&) override {}
  std::shared_ptr<const sim::WorldSnapshot> snapshot() const override { return world_->snapshot(); }
  void set_arm(const sim::ArmState& arm) override { world_->set_arm(arm); }
  void set_jaws(const sim::JawState& jaws) override { world_->set_jaws(jaws); }
  sim::GraspOutcome grasp(double opening_m) override { return world_->grasp(opening_m); }
  int release() override { return world_->release(); }
  bool place_object(int id, const Pose& X_BO) override { return world_->place_object(id, X_BO); }
  bool scatter(std::uint64_t seed, std::string* error) override { return world_->scatter(seed, error); }

 private:
  std::shared_ptr<sim::World> world_;
};

class SimGripperWithACan : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::SceneWorldParams params;
    params.scene.value = kScene;
    params.placement = "paper_position";
    params.object = 1;  // the Pepsi can
    params.position = 1;
    const auto errors = world_->load(params);
    ASSERT_TRUE(errors.empty()) << errors.front().param << ": " << errors.front().message;
    ASSERT_EQ(world_->snapshot()->objects.size(), 1u);
    can_ = world_->snapshot()->objects[0];
  }
  /// The tool point on the can's axis at `fraction` of its height plus `lift_m`, the fingers pointing
  /// down and closing along the base's y.
  void put_tool(double fraction, double lift_m) {
    sim::ArmState arm;
    arm.X_BT.position_m = {can_.X_BO.position_m.x, can_.X_BO.position_m.y,
                           can_.X_BO.position_m.z + fraction * can_.height_m + lift_m};
    arm.X_BT.orientation = {0.0, 1.0, 0.0, 0.0};  // half a turn about x: z down, y reversed
    arm.valid = true;
    world_->set_arm(arm);
  }
  [[nodiscard]] sim::ObjectState can_now() const { return world_->snapshot()->objects[0]; }

  std::shared_ptr<sim::SceneWorld> world_ = std::make_shared<sim::SceneWorld>();
  sim::ObjectState can_;
};

TEST_F(SimGripperWithACan, ClosesOnTheCanCarriesItAndPutsItDown) {
  world_->set_jaws({0.10, true});  // open before the fingers come down around it
  put_tool(0.6, 0.0);
  ASSERT_FALSE(can_now().knocked_over);
  {
    Harness h("sim_gripper", "{time_scale: 0}");
    h.provide<sim::World>("world", std::make_shared<SharedWorld>(world_));
    h.push("command", close_cmd(1), Timestamp(1));
    const Status s = h.run();
    ASSERT_TRUE(s.is_ok()) << s.message();
    const auto states = h.values<GripperState>("state");
    ASSERT_EQ(states.size(), 2u);
    EXPECT_EQ(states[1].hold, GripperHold::kHolding) << states[1].message;
    EXPECT_EQ(states[1].held_object_id, can_.id);
    EXPECT_THAT(states[1].message, HasSubstr("holding object " + std::to_string(can_.id)));
  }
  ASSERT_TRUE(can_now().attached);
  EXPECT_GT(world_->snapshot()->jaws.opening_m, 0.03);  // the fingers stopped on the can
  put_tool(0.6, 0.10);                                  // lift: the can goes with the tool
  EXPECT_NEAR(can_now().X_BO.position_m.z, can_.X_BO.position_m.z + 0.10, 1e-6);
  {
    // A later run finds the can in the jaws (and keeps it: the jaws start closed), then opens.
    Harness h("sim_gripper", "{time_scale: 0, initial_deg: 10}");
    h.provide<sim::World>("world", std::make_shared<SharedWorld>(world_));
    h.push("command", open_cmd(2), Timestamp(1));
    const Status s = h.run();
    ASSERT_TRUE(s.is_ok()) << s.message();
    const auto states = h.values<GripperState>("state");
    ASSERT_EQ(states.size(), 2u);
    EXPECT_EQ(states[0].hold, GripperHold::kHolding);
    EXPECT_EQ(states[1].hold, GripperHold::kEmpty);
    EXPECT_EQ(states[1].message, "released object " + std::to_string(can_.id));
  }
  const sim::ObjectState released = can_now();
  EXPECT_FALSE(released.attached);
  EXPECT_NEAR(released.X_BO.position_m.z, can_.X_BO.position_m.z, 1e-6);  // back on the table
  EXPECT_NEAR(world_->snapshot()->jaws.opening_m, 0.10, 1e-12);
}

TEST_F(SimGripperWithACan, NarrowingTheJawsAroundTheCanKnocksItOver) {
  world_->set_jaws({0.10, true});
  put_tool(0.6, 0.0);
  Harness h("sim_gripper", "{time_scale: 0, initial_deg: 170}");
  h.provide<sim::World>("world", std::make_shared<SharedWorld>(world_));
  h.push("command", GripperCommand{1, GripperAction::kMoveTo, 50}, Timestamp(1));  // 0.025 m: into the can
  h.push("command", close_cmd(2), Timestamp(2));
  const Status s = h.run();
  ASSERT_TRUE(s.is_ok()) << s.message();
  const auto states = h.values<GripperState>("state");
  ASSERT_EQ(states.size(), 3u);
  EXPECT_TRUE(can_now().knocked_over);
  EXPECT_EQ(states[2].hold, GripperHold::kEmpty);
  EXPECT_THAT(states[2].message, HasSubstr("object " + std::to_string(can_.id) + " (pepsi_can)"));
  EXPECT_FALSE(can_now().attached);
}

}  // namespace
}  // namespace pipekit::gripper
