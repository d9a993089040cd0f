#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "harness_util.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/robot.hpp"

namespace pipekit::cell::test {
namespace {

using ::testing::HasSubstr;
using pipekit::testing::NodeHarness;

void ticks(NodeHarness& h, int count, std::int64_t period_ms = 10) {
  for (int i = 0; i < count; ++i) h.push("tick", std::int64_t{i}, Timestamp(i * period_ms * kMs));
}

TEST(MotionScript, IssuesEachStepOnlyAfterThePreviousWasAcknowledged) {
  NodeHarness h("motion_script",
                "{steps: [{move_joints_deg: [0, 10, 20, 0, 30, 90], speed: 0.25, label: home}, {gripper: close},"
                " {wait_s: 0.02}, {move_to: {xyz_m: [0.6, 0.4, 0.3], rpy_deg: [180, 0, 0]}}]}",
                options());
  ticks(h, 12);
  h.push("robot", robot_ack(0, MotionOutcome::kNone), Timestamp(0));
  h.push("robot", robot_ack(1, MotionOutcome::kDone), Timestamp(15 * kMs));    // acknowledges step 1
  h.push("gripper", gripper_ack(2, MotionOutcome::kDone), Timestamp(35 * kMs));  // step 2
  h.push("robot", robot_ack(4, MotionOutcome::kDone), Timestamp(95 * kMs));    // step 4
  ASSERT_EQ(h.run(), Status::ok());

  const auto joints = h.values<JointTarget>("joint_target");
  ASSERT_EQ(joints.size(), 1U);
  EXPECT_EQ(joints[0].id, 1U);
  EXPECT_EQ(joints[0].label, "home");
  EXPECT_DOUBLE_EQ(joints[0].speed_fraction, 0.25);
  ASSERT_EQ(joints[0].joints_rad.size(), 6U);
  EXPECT_NEAR(joints[0].joints_rad[5], std::numbers::pi / 2, 1e-12);

  const auto& grip = h.outputs("gripper_command");
  ASSERT_EQ(grip.size(), 1U);
  EXPECT_EQ(grip[0].get<GripperCommand>().id, 2U);
  EXPECT_EQ(grip[0].get<GripperCommand>().action, GripperAction::kClose);
  EXPECT_EQ(grip[0].timestamp(), Timestamp(20 * kMs));  // the first tick after the robot's ack

  // The wait starts at the gripper's acknowledgement (tick 40 ms) and ends 20 ms later.
  const auto& tool = h.outputs("tool_target");
  ASSERT_EQ(tool.size(), 1U);
  EXPECT_EQ(tool[0].timestamp(), Timestamp(60 * kMs));
  const ToolTarget& t = tool[0].get<ToolTarget>();
  EXPECT_EQ(t.id, 4U);
  EXPECT_DOUBLE_EQ(t.X_BT.position_m.x, 0.6);
  // roll 180 deg: the tool's z axis points down; q = (0, 1, 0, 0).
  EXPECT_NEAR(std::abs(t.X_BT.orientation.x), 1.0, 1e-12);
  EXPECT_NEAR(t.X_BT.orientation.w, 0.0, 1e-12);

  const auto& done = h.outputs("done");
  ASSERT_EQ(done.size(), 1U);
  EXPECT_EQ(done[0].timestamp(), Timestamp(100 * kMs));
}

TEST(MotionScript, AnIkRejectionFailsTheStepWithItsReason) {
  NodeHarness h("motion_script", "{steps: [{move_to: {xyz_m: [2, 0, 0.3], rpy_deg: [180, 0, 0]}, label: approach}]}",
                options());
  ticks(h, 5);
  h.push("robot", robot_ack(0, MotionOutcome::kNone), Timestamp(0));
  h.push("ik", MotionResult{1, MotionOutcome::kRejected, "out of reach"}, Timestamp(5 * kMs));
  const Status s = h.run();
  ASSERT_FALSE(s.is_ok());
  EXPECT_THAT(s.message(), HasSubstr("step 1 (approach: move_to): rejected by the IK: out of reach"));
  EXPECT_TRUE(h.outputs("done").empty());
}

TEST(MotionScript, ARobotFailureFailsTheStep) {
  NodeHarness h("motion_script", "{steps: [{move_joints_deg: [0, 0, 0, 0, 0, 0]}]}", options());
  ticks(h, 5);
  h.push("robot", robot_ack(1, MotionOutcome::kFailed, "controller error 4001"), Timestamp(5 * kMs));
  const Status s = h.run();
  ASSERT_FALSE(s.is_ok());
  EXPECT_THAT(s.message(), HasSubstr("step 1 (move_joints_deg): failed by the robot: controller error 4001"));
}

TEST(MotionScript, AStepNotAcknowledgedInTimeFails) {
  NodeHarness h("motion_script", "{steps: [{gripper: open, timeout_s: 0.03}]}", options());
  ticks(h, 10);
  h.push("robot", robot_ack(0, MotionOutcome::kNone), Timestamp(0));
  const Status s = h.run();
  ASSERT_FALSE(s.is_ok());
  EXPECT_THAT(s.message(), HasSubstr("step 1 (gripper): not acknowledged within 0.03"));
}

TEST(MotionScript, RequireHoldFailsACloseOnNothing) {
  NodeHarness h("motion_script", "{steps: [{gripper: close}], require_hold: true}", options());
  ticks(h, 5);
  h.push("robot", robot_ack(0, MotionOutcome::kNone), Timestamp(0));
  h.push("gripper", gripper_ack(1, MotionOutcome::kDone, GripperHold::kEmpty), Timestamp(5 * kMs));
  const Status s = h.run();
  ASSERT_FALSE(s.is_ok());
  EXPECT_THAT(s.message(), HasSubstr("step 1 (gripper): the gripper closed on nothing"));
}

TEST(MotionScript, IgnoresAcknowledgementsOfOtherCommands) {
  NodeHarness h("motion_script", "{steps: [{move_joints_deg: [0, 0, 0, 0, 0, 0]}], first_id: 100, step_timeout_s: 1}",
                options());
  ticks(h, 5);
  h.push("robot", robot_ack(7, MotionOutcome::kFailed, "someone else's"), Timestamp(5 * kMs));
  ASSERT_EQ(h.run(), Status::ok());
  EXPECT_EQ(h.values<JointTarget>("joint_target").at(0).id, 100U);
  EXPECT_TRUE(h.outputs("done").empty());
}

std::string config_error(const std::string& yaml) {
  NodeHarness h("motion_script", yaml, options());
  h.push("tick", std::int64_t{0}, Timestamp(0));
  h.push("robot", robot_ack(0, MotionOutcome::kNone), Timestamp(0));
  const Status s = h.run();
  return s.is_ok() ? std::string("no error") : s.message();
}

TEST(MotionScript, NamesTheStepOfEveryConfigurationError) {
  EXPECT_THAT(config_error("{steps: []}"), HasSubstr("parameter 'steps': is empty"));
  EXPECT_THAT(config_error("{steps: [{gripper: shut}]}"),
              HasSubstr("parameter 'steps': step 1: gripper must be 'open' or 'close', got \"shut\""));
  EXPECT_THAT(config_error("{steps: [{gripper: open}, {wait_s: 1, gripper: close}]}"),
              HasSubstr("step 2: has more than one action"));
  EXPECT_THAT(config_error("{steps: [{speed: 0.5}]}"), HasSubstr("step 1: has no action"));
  EXPECT_THAT(config_error("{steps: [{move_too: {}}]}"), HasSubstr("step 1: unknown key 'move_too'"));
  EXPECT_THAT(config_error("{steps: [{move_to: {xyz_m: [1, 2], rpy_deg: [0, 0, 0]}}]}"),
              HasSubstr("step 1: 'xyz_m' must be a list of 3 numbers, got [1, 2]"));
  EXPECT_THAT(config_error("{steps: [{move_to: {xyz_m: [1, 2, .nan], rpy_deg: [0, 0, 0]}}]}"),
              HasSubstr("step 1: 'xyz_m' must hold finite numbers"));
  EXPECT_THAT(config_error("{steps: [{move_joints_deg: [0, 0, 0, 0, 0, 0], speed: 2}]}"),
              HasSubstr("step 1: speed must be a number in (0, 1], got 2"));
}

}  // namespace
}  // namespace pipekit::cell::test
