#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "node_test_support.hpp"
#include "pipekit/testing/harness.hpp"

namespace pipekit::epson::test {
namespace {

using ::testing::HasSubstr;
using pipekit::testing::HarnessOptions;
using pipekit::testing::NodeHarness;

std::string ik_params(const std::string& extra = "") {
  return "{robot: " + robot_file() + (extra.empty() ? "" : ", " + extra) + "}";
}

ToolTarget tool_target(std::uint64_t id, const Eigen::Isometry3d& X, double speed = 0.4) {
  return ToolTarget{id, to_pose(X), speed, "grasp"};
}

RobotState state_at(const Joints& q, std::uint64_t last_id = 0) {
  RobotState s;
  s.joints_rad = vec(q);
  s.X_BT = to_pose(kinematics().forward(q));
  s.last_id = last_id;
  s.last_outcome = MotionOutcome::kDone;
  return s;
}

TEST(EpsonIk, ReachableTargetGivesJointsWhoseForwardKinematicsIsTheTarget) {
  NodeHarness h("epson_ik", ik_params());
  const std::vector<Eigen::Isometry3d> targets = {tool_down(0.45, 0.45, 0.15), tool_down(0.6, 0.2, 0.1),
                                                  kinematics().forward(deg({-30, -40, 110, 0, -70, 0}))};
  for (std::size_t i = 0; i < targets.size(); ++i) h.push("target", tool_target(i + 1, targets[i]), Timestamp(10 * (i + 1)));
  ASSERT_EQ(h.run(), Status::ok());
  const auto joints = h.values<JointTarget>("joints");
  ASSERT_EQ(joints.size(), targets.size());
  EXPECT_TRUE(h.outputs("result").empty());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    EXPECT_EQ(joints[i].id, i + 1);
    EXPECT_EQ(joints[i].speed_fraction, 0.4);
    EXPECT_EQ(joints[i].label, "grasp");
    ASSERT_EQ(joints[i].joints_rad.size(), 6u);
    Joints q;
    for (int k = 0; k < 6; ++k) q[k] = joints[i].joints_rad[static_cast<std::size_t>(k)];
    const Eigen::Isometry3d X = kinematics().forward(q);
    EXPECT_LT((X.translation() - targets[i].translation()).norm(), 1e-9) << i;
    EXPECT_LT((X.linear() - targets[i].linear()).norm(), 1e-9) << i;
  }
}

TEST(EpsonIk, UnreachableTargetIsRejectedWithTheReason) {
  NodeHarness h("epson_ik", ik_params());
  h.push("target", tool_target(7, tool_down(3.0, 0.0, 0.5)), Timestamp(1));
  ASSERT_EQ(h.run(), Status::ok());
  EXPECT_TRUE(h.outputs("joints").empty());
  const auto results = h.values<MotionResult>("result");
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].id, 7u);
  EXPECT_EQ(results[0].outcome, MotionOutcome::kRejected);
  EXPECT_EQ(results[0].reason, "out of reach");
}

TEST(EpsonIk, NonFinitePoseIsRejected) {
  NodeHarness h("epson_ik", ik_params());
  ToolTarget t = tool_target(1, tool_down(0.45, 0.45, 0.15));
  t.X_BT.position_m.y = std::numeric_limits<double>::quiet_NaN();
  h.push("target", t, Timestamp(1));
  ToolTarget zero = tool_target(2, tool_down(0.45, 0.45, 0.15));
  zero.X_BT.orientation = Quat{0, 0, 0, 0};
  h.push("target", zero, Timestamp(2));
  ASSERT_EQ(h.run(), Status::ok());
  const auto results = h.values<MotionResult>("result");
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].reason, "invalid input: the target pose is not finite");
  EXPECT_THAT(results[1].reason, HasSubstr("invalid input: the target orientation is not a unit quaternion (norm 0"));
  EXPECT_TRUE(h.outputs("joints").empty());
}

TEST(EpsonIk, TargetBelowTheTableIsRejectedByTheSafetyCheck) {
  NodeHarness h("epson_ik", ik_params());
  h.push("target", tool_target(3, tool_down(0.45, 0.45, 0.01)), Timestamp(1));
  ToolTarget fast = tool_target(4, tool_down(0.45, 0.45, 0.15));
  fast.speed_fraction = 1.5;
  h.push("target", fast, Timestamp(2));
  ASSERT_EQ(h.run(), Status::ok());
  EXPECT_TRUE(h.outputs("joints").empty());
  const auto results = h.values<MotionResult>("result");
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].outcome, MotionOutcome::kRejected);
  EXPECT_THAT(results[0].reason,
              HasSubstr("the tool point is 0.0100 m above the table at the target; at least 0.0200 m is required"));
  EXPECT_THAT(results[1].reason, HasSubstr("speed_fraction 1.5 is outside the allowed [0.01, 1]"));
}

TEST(EpsonIk, WorkspaceParametersApply) {
  NodeHarness h("epson_ik", ik_params("workspace_max_m: [0.5, 0.95, 1.3]"));
  h.push("target", tool_target(1, tool_down(0.6, 0.2, 0.1)), Timestamp(1));
  ASSERT_EQ(h.run(), Status::ok());
  const auto results = h.values<MotionResult>("result");
  ASSERT_EQ(results.size(), 1u);
  EXPECT_THAT(results[0].reason, HasSubstr("the tool point (0.6000, 0.2000, 0.1000) m is outside the workspace x "
                                           "[-0.600, 0.500] y [-0.600, 0.950] z [0.000, 1.300] m at the target"));
}

/// One pose, two wrist branches: which one comes out depends on the latched state alone.
TEST(EpsonIk, LatchedStateChoosesTheBranch) {
  const Joints a = deg({-60, -20, 100, 10, -60, 20});
  const Joints b = deg({-60, -20, 100, 190, 60, 200});  // the wrist flipped
  const Eigen::Isometry3d X = kinematics().forward(a);
  ASSERT_LT((kinematics().forward(b).translation() - X.translation()).norm(), 1e-12);
  for (const Joints& current : {a, b}) {
    HarnessOptions options;
    options.latched_inputs = {"state"};
    NodeHarness h("epson_ik", ik_params(), options);
    h.push("state", state_at(current), Timestamp(1));
    h.push("target", tool_target(1, X), Timestamp(2));
    ASSERT_EQ(h.run(), Status::ok());
    const auto joints = h.values<JointTarget>("joints");
    ASSERT_EQ(joints.size(), 1u);
    EXPECT_LT(max_abs_diff(joints[0].joints_rad, current), 1e-9);
  }
}

TEST(EpsonIk, InitialJointsStandInForTheState) {
  const Joints b = deg({-60, -20, 100, 190, 60, 200});
  NodeHarness h("epson_ik", ik_params("initial_joints_deg: [-60, -20, 100, 190, 60, 200]"));
  h.push("target", tool_target(1, kinematics().forward(b)), Timestamp(1));
  ASSERT_EQ(h.run(), Status::ok());
  const auto joints = h.values<JointTarget>("joints");
  ASSERT_EQ(joints.size(), 1u);
  EXPECT_LT(max_abs_diff(joints[0].joints_rad, b), 1e-9);
}

TEST(EpsonIk, RejectsAStateWithTheWrongJointCount) {
  HarnessOptions options;
  options.latched_inputs = {"state"};
  NodeHarness h("epson_ik", ik_params(), options);
  RobotState s = state_at(home());
  s.joints_rad.pop_back();
  h.push("state", s, Timestamp(1));
  h.push("target", tool_target(1, tool_down(0.45, 0.45, 0.15)), Timestamp(2));
  ASSERT_EQ(h.run(), Status::ok());
  const auto results = h.values<MotionResult>("result");
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].reason, "invalid input: the robot state has 5 joints, the arm has 6");
}

TEST(EpsonIk, ToolOverrideChangesTheSolution) {
  NodeHarness h("epson_ik", ik_params("tool_xyz_m: [0, 0, 0.2]"));
  const Eigen::Isometry3d X = tool_down(0.45, 0.45, 0.15);
  h.push("target", tool_target(1, X), Timestamp(1));
  ASSERT_EQ(h.run(), Status::ok());
  const auto joints = h.values<JointTarget>("joints");
  ASSERT_EQ(joints.size(), 1u);
  ModelLoad load = load_robot_model(robot_file());
  load.model->tool_xyz_m = Eigen::Vector3d(0, 0, 0.2);
  const Kinematics short_tool(*load.model);
  Joints q;
  for (int k = 0; k < 6; ++k) q[k] = joints[0].joints_rad[static_cast<std::size_t>(k)];
  EXPECT_LT((short_tool.forward(q).translation() - X.translation()).norm(), 1e-9);
  EXPECT_GT((kinematics().forward(q).translation() - X.translation()).norm(), 0.07);
}

/// Targets back to back, before the robot reports them: the next one starts where the last emitted
/// one ends, whatever an older state says. One pose, two wrist branches a and b, shows which.
TEST(EpsonIk, ChainsTargetsThatNoStateHasReportedYet) {
  const Joints a = deg({-60, -20, 100, 10, -60, 20});
  const Joints b = deg({-60, -20, 100, 190, 60, 200});
  const Eigen::Isometry3d X = kinematics().forward(a);
  HarnessOptions options;
  options.latched_inputs = {"state"};
  NodeHarness h("epson_ik", ik_params(), options);
  h.push("state", state_at(b, 0), Timestamp(1));
  h.push("target", tool_target(1, X), Timestamp(2));   // from b: b
  h.push("state", state_at(a, 0), Timestamp(3));       // a state from before target 1 (last_id 0)
  h.push("target", tool_target(2, X), Timestamp(4));   // still from target 1's b
  h.push("state", state_at(a, 2), Timestamp(5));       // the robot reports target 2, at a
  h.push("target", tool_target(3, X), Timestamp(6));   // from a: a
  ASSERT_EQ(h.run(), Status::ok());
  const auto joints = h.values<JointTarget>("joints");
  ASSERT_EQ(joints.size(), 3u);
  EXPECT_LT(max_abs_diff(joints[0].joints_rad, b), 1e-9);
  EXPECT_LT(max_abs_diff(joints[1].joints_rad, b), 1e-9);
  EXPECT_LT(max_abs_diff(joints[2].joints_rad, a), 1e-9);
}

TEST(EpsonIk, FindsTheShippedModelWithoutTheRobotParameter) {
  NodeHarness h("epson_ik");
  h.push("target", tool_target(1, tool_down(0.45, 0.45, 0.15)), Timestamp(1));
  ASSERT_EQ(h.run(), Status::ok());
  EXPECT_EQ(h.outputs("joints").size(), 1u);
}

TEST(EpsonIk, BadParametersAreConfigurationErrors) {
  {
    NodeHarness h("epson_ik", "{robot: /nonexistent/robot.yaml}");
    h.push("target", tool_target(1, tool_down(0.45, 0.45, 0.15)), Timestamp(1));
    const Status s = h.run();
    ASSERT_TRUE(s.is_error());
    EXPECT_THAT(s.message(), HasSubstr("node 'node'"));
    EXPECT_THAT(s.message(), HasSubstr("parameter 'robot': cannot load the robot model"));
    EXPECT_THAT(s.message(), HasSubstr("/nonexistent/robot.yaml"));
  }
  {
    NodeHarness h("epson_ik", ik_params("initial_joints_deg: [0, 0, 0]"));
    h.push("target", tool_target(1, tool_down(0.45, 0.45, 0.15)), Timestamp(1));
    const Status s = h.run();
    EXPECT_THAT(s.message(), HasSubstr("parameter 'initial_joints_deg': must be 6 joint angles [deg], got 3"));
  }
  {
    NodeHarness h("epson_ik", ik_params("initial_joints_deg: [0, 0, 230, 0, -90, 0]"));
    h.push("target", tool_target(1, tool_down(0.45, 0.45, 0.15)), Timestamp(1));
    EXPECT_THAT(h.run().message(),
                HasSubstr("parameter 'initial_joints_deg': joint J3 230 deg is outside its limits [-51, 225] deg"));
  }
  {
    NodeHarness h("epson_ik", ik_params("workspace_min_m: [1, 0, 0]"));
    h.push("target", tool_target(1, tool_down(0.45, 0.45, 0.15)), Timestamp(1));
    EXPECT_THAT(h.run().message(),
                HasSubstr("parameter 'workspace_max_m': the workspace is empty along x: max 0.95 m is not above min 1 m"));
  }
  {
    NodeHarness h("epson_ik", ik_params("workspace_min_m: [1, 0]"));
    h.push("target", tool_target(1, tool_down(0.45, 0.45, 0.15)), Timestamp(1));
    EXPECT_THAT(h.run().message(), HasSubstr("parameter 'workspace_min_m': must be 3 numbers [x, y, z], got 2"));
  }
  {
    // Home is 0.444 m up: a table above it leaves the arm starting under the table.
    NodeHarness h("epson_ik", ik_params("table_z_m: 0.5"));
    h.push("target", tool_target(1, tool_down(0.45, 0.45, 0.15)), Timestamp(1));
    EXPECT_THAT(h.run().message(), HasSubstr("parameter 'initial_joints_deg': the arm would start outside its safe "
                                             "workspace: the tool point is -0.0560 m above the table"));
  }
}

}  // namespace
}  // namespace pipekit::epson::test
