#include <gmock/gmock.h>

#include <chrono>
#include <gtest/gtest.h>

#include <memory>
#include <mutex>

#include "node_test_support.hpp"
#include "pipekit/sim/world.hpp"
#include "pipekit/testing/harness.hpp"

namespace pipekit::epson::test {
namespace {

using ::testing::HasSubstr;
using pipekit::testing::HarnessOptions;
using pipekit::testing::NodeHarness;

/// A world that records where the arm was set, and nothing else.
class FakeWorld final : public sim::World {
 public:
  std::shared_ptr<const sim::WorldSnapshot> snapshot() const override {
    std::lock_guard lock(mutex_);
    auto s = std::make_shared<sim::WorldSnapshot>();
    if (!arms_.empty()) s->arm = arms_.back();
    return s;
  }
  void set_arm(const sim::ArmState& arm) override {
    std::lock_guard lock(mutex_);
    arms_.push_back(arm);
  }
  void set_jaws(const sim::JawState&) override {}
  sim::GraspOutcome grasp(double) override { return {}; }
  int release() override { return -1; }
  bool place_object(int, const Pose&) override { return false; }
  bool scatter(std::uint64_t, std::string* error) override {
    if (error) *error = "not in the fake";
    return false;
  }
  std::vector<sim::ArmState> arms() const {
    std::lock_guard lock(mutex_);
    return arms_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<sim::ArmState> arms_;
};

struct SimRun {
  std::shared_ptr<FakeWorld> world = std::make_shared<FakeWorld>();
  std::unique_ptr<NodeHarness> h;
  explicit SimRun(const std::string& params = "", std::vector<std::string> latched = {"poll"}) {
    HarnessOptions options;
    options.latched_inputs = std::move(latched);
    h = std::make_unique<NodeHarness>("sim_robot", "{robot: " + robot_file() + (params.empty() ? "" : ", " + params) + "}",
                                      options);
    h->provide<sim::World>("world", world);
  }
};

TEST(SimRobot, StartPutsTheArmIntoTheWorldAndEmitsTheState) {
  SimRun run;
  ASSERT_EQ(run.h->run(), Status::ok());
  const auto arms = run.world->arms();
  ASSERT_EQ(arms.size(), 1u);
  EXPECT_TRUE(arms[0].valid);
  EXPECT_LT(max_abs_diff(arms[0].joints_rad, home()), 1e-12);
  EXPECT_NEAR(arms[0].X_BT.position_m.z, 0.444, 1e-9);
  EXPECT_NEAR(arms[0].X_B_flange.position_m.z, 0.720, 1e-9);
  const auto states = run.h->values<RobotState>("state");
  ASSERT_EQ(states.size(), 1u);
  EXPECT_EQ(states[0].last_outcome, MotionOutcome::kNone);
  EXPECT_TRUE(states[0].connected);
  EXPECT_NEAR(states[0].X_BT.position_m.y, 0.5, 1e-9);
}

TEST(SimRobot, MovesAlongThePathInSmallStepsAtRatedSpeed) {
  SimRun run("ramp_s: 0.2");
  const Joints target = joints_for(tool_down(0.45, 0.45, 0.15));
  const double fraction = 0.5;
  run.h->push("target", joint_target(11, target, fraction, "approach"), Timestamp(5));
  ASSERT_EQ(run.h->run(), Status::ok());

  const auto arms = run.world->arms();
  ASSERT_GT(arms.size(), 20u);
  // Steps: the tool and the flange move at most 5 mm between two updates of the world.
  double longest_step = 0;
  for (std::size_t k = 1; k < arms.size(); ++k) {
    longest_step = std::max(longest_step, (to_eigen(arms[k].X_BT.position_m) - to_eigen(arms[k - 1].X_BT.position_m)).norm());
    longest_step = std::max(longest_step, (to_eigen(arms[k].X_B_flange.position_m) - to_eigen(arms[k - 1].X_B_flange.position_m)).norm());
  }
  EXPECT_LE(longest_step, 0.005 + 1e-12);
  EXPECT_GT(longest_step, 0.0005);  // and not absurdly many of them
  EXPECT_LT(max_abs_diff(arms.back().joints_rad, target), 1e-12);

  // Timing: the updates are equally spaced in time over T = tau + ramp, tau the slowest joint's
  // distance over its speed. No joint exceeds its rated speed x fraction, and the slowest reaches it.
  const ModelLoad load = load_robot_model(robot_file());
  const Joints from = home();
  double tau = 0;
  int slowest = 0;
  for (int i = 0; i < 6; ++i) {
    const double t = std::abs(target[i] - from[i]) / (load.model->joints[static_cast<std::size_t>(i)].max_speed_rad_s * fraction);
    if (t > tau) {
      tau = t;
      slowest = i;
    }
  }
  ASSERT_GT(tau, 0.2);
  const double duration = tau + 0.2;
  const double dt = duration / static_cast<double>(arms.size() - 1);
  std::array<double, 6> peak{};
  for (std::size_t k = 1; k < arms.size(); ++k) {
    for (std::size_t i = 0; i < 6; ++i) {
      peak[i] = std::max(peak[i], std::abs(arms[k].joints_rad[i] - arms[k - 1].joints_rad[i]) / dt);
    }
  }
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_LE(peak[i], load.model->joints[i].max_speed_rad_s * fraction * (1 + 1e-9)) << "joint " << i + 1;
  }
  const double rated = load.model->joints[static_cast<std::size_t>(slowest)].max_speed_rad_s * fraction;
  EXPECT_NEAR(peak[static_cast<std::size_t>(slowest)], rated, 1e-6 * rated);
  // The ramp: the first step is much shorter than a cruise step.
  EXPECT_LT(std::abs(arms[1].joints_rad[static_cast<std::size_t>(slowest)] - from[slowest]) / dt, 0.2 * rated);

  const auto states = run.h->values<RobotState>("state");
  ASSERT_EQ(states.size(), 2u);
  const RobotState& s = states[1];
  EXPECT_EQ(s.last_id, 11u);
  EXPECT_EQ(s.last_outcome, MotionOutcome::kDone);
  EXPECT_EQ(s.message, "");
  EXPECT_FALSE(s.moving);
  EXPECT_LT(max_abs_diff(s.joints_rad, target), 1e-12);
  EXPECT_LT((to_eigen(s.X_BT.position_m) - Eigen::Vector3d(0.45, 0.45, 0.15)).norm(), 1e-9);
}

TEST(SimRobot, RejectedTargetLeavesTheWorldUntouched) {
  SimRun run;
  Joints bad = home();
  bad[2] = 230 * kDeg;
  run.h->push("target", joint_target(3, bad), Timestamp(1));
  run.h->push("target", joint_target(4, joints_for(tool_down(0.45, 0.45, -0.02))), Timestamp(2));
  JointTarget short_target = joint_target(5, home());
  short_target.joints_rad.resize(5);
  run.h->push("target", short_target, Timestamp(3));
  ASSERT_EQ(run.h->run(), Status::ok());
  EXPECT_EQ(run.world->arms().size(), 1u);  // start() only
  const auto states = run.h->values<RobotState>("state");
  ASSERT_EQ(states.size(), 4u);
  EXPECT_EQ(states[1].last_id, 3u);
  EXPECT_EQ(states[1].last_outcome, MotionOutcome::kRejected);
  EXPECT_EQ(states[1].message, "joint J3 target 230.000 deg is outside its limits [-51.000, 225.000] deg");
  EXPECT_LT(max_abs_diff(states[1].joints_rad, home()), 1e-12);
  EXPECT_EQ(states[2].last_outcome, MotionOutcome::kRejected);
  EXPECT_THAT(states[2].message, HasSubstr("the tool point is -0.0200 m above the table at the target"));
  EXPECT_EQ(states[3].message, "the target has 5 joints, the arm has 6");
}

TEST(SimRobot, PathLeavingTheWorkspaceIsRejected) {
  // Both ends low over the table, the tool pointing down; the joint-space line between them swings the
  // tool out of the workspace (y > 0.95 m) on the way.
  const Joints start = joints_for(tool_down(0.45, 0.45, 0.08));
  const Joints target = deg({143.680330, -4.644216, 224.681266, 0, 49.962950, 126.319670});
  ASSERT_LT((kinematics().forward(target).translation() - Eigen::Vector3d(0.103, 0.140, 0.185)).norm(), 1e-3);
  std::string initial = "initial_joints_deg: [";
  for (int i = 0; i < 6; ++i) initial += (i ? ", " : "") + std::to_string(start[i] / kDeg);
  SimRun run(initial + "]");
  run.h->push("target", joint_target(8, target), Timestamp(1));
  ASSERT_EQ(run.h->run(), Status::ok());
  const auto states = run.h->values<RobotState>("state");
  ASSERT_EQ(states.size(), 2u);
  EXPECT_EQ(states[1].last_outcome, MotionOutcome::kRejected);
  EXPECT_THAT(states[1].message, HasSubstr("is outside the workspace x [-0.600, 0.950] y [-0.600, 0.950] z [0.000, "
                                           "1.300] m on the path, 19% of the way to the target"));
  EXPECT_EQ(run.world->arms().size(), 1u);
}

TEST(SimRobot, RealTimeScaleWaitsAlongThePathAndArrivesTheSame) {
  // 1/1000 of real time: the ~1 s move sleeps ~1 ms in small steps (the sleeping path, not its timing).
  SimRun run("time_scale: 0.001");
  const Joints target = joints_for(tool_down(0.45, 0.45, 0.15));
  run.h->push("target", joint_target(1, target), Timestamp(1));
  ASSERT_EQ(run.h->run(), Status::ok());
  const auto states = run.h->values<RobotState>("state");
  ASSERT_EQ(states.size(), 2u);
  EXPECT_EQ(states[1].last_outcome, MotionOutcome::kDone);
  EXPECT_LT(max_abs_diff(run.world->arms().back().joints_rad, target), 1e-12);
}

TEST(SimRobot, EveryPollEmitsTheState) {
  SimRun run("", {"target"});
  for (int i = 0; i < 3; ++i) run.h->push("poll", std::int64_t{i}, Timestamp(10 + i));
  ASSERT_EQ(run.h->run(), Status::ok());
  const auto states = run.h->values<RobotState>("state");
  ASSERT_EQ(states.size(), 4u);
  for (const RobotState& s : states) EXPECT_LT(max_abs_diff(s.joints_rad, home()), 1e-12);
}

TEST(SimRobot, TargetsAndPollsEachWakeTheNodeInTimestampOrder) {
  SimRun run("", {});
  Joints target = home();
  target[0] = 0.2;
  run.h->push("poll", std::int64_t{0}, Timestamp(5));
  run.h->push("target", joint_target(1, target), Timestamp(10));
  run.h->push("poll", std::int64_t{1}, Timestamp(15));
  ASSERT_EQ(run.h->run(), Status::ok());
  const auto& states = run.h->outputs("state");
  ASSERT_EQ(states.size(), 4u);  // start(), poll, target, poll
  EXPECT_EQ(states[1].timestamp(), Timestamp(5));
  EXPECT_LT(max_abs_diff(states[1].get<RobotState>().joints_rad, home()), 1e-12);
  EXPECT_EQ(states[2].get<RobotState>().last_id, 1u);
  EXPECT_EQ(states[2].get<RobotState>().last_outcome, MotionOutcome::kDone);
  EXPECT_EQ(states[3].timestamp(), Timestamp(15));
  EXPECT_LT(max_abs_diff(states[3].get<RobotState>().joints_rad, target), 1e-12);
}

TEST(SimRobot, NeverSleepsInADeterministicRun) {
  SimRun run("time_scale: 100", {});
  Joints target = home();
  target[0] = 1.0;  // about a second of motion, a hundred seconds at this time scale
  run.h->push("target", joint_target(1, target), Timestamp(10));
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run.h->run(), Status::ok());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
  EXPECT_EQ(run.h->values<RobotState>("state").back().last_outcome, MotionOutcome::kDone);
}

TEST(SimRobot, NeedsAWorld) {
  HarnessOptions options;
  options.latched_inputs = {"poll"};
  NodeHarness h("sim_robot", "{}", options);
  h.push("target", joint_target(1, home()), Timestamp(1));
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("world"));
}

}  // namespace
}  // namespace pipekit::epson::test
