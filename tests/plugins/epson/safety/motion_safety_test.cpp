#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "allocation_counter.hpp"
#include "pipekit/robot/motion_safety.hpp"

namespace pipekit::robot::test {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A Cartesian gantry: the tool point is (q0, q1, q2) [m], the flange 0.1 m above it. Every rule's
/// boundary is then a joint value.
class Gantry final : public ArmGeometry {
 public:
  void forward(std::span<const double> q, Eigen::Isometry3d& X_BF, Eigen::Isometry3d& X_BT) const noexcept override {
    X_BT = Eigen::Isometry3d::Identity();
    X_BT.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
    X_BF = X_BT;
    X_BF.translation().z() += 0.1;
  }
};

/// One revolute joint about the base's y axis, 0.3 m up, with a 0.5 m link: the tool point is
/// (0.5 cos q, 0, 0.3 + 0.5 sin q), the flange halfway along the link.
class Swing final : public ArmGeometry {
 public:
  void forward(std::span<const double> q, Eigen::Isometry3d& X_BF, Eigen::Isometry3d& X_BT) const noexcept override {
    X_BT = Eigen::Isometry3d::Identity();
    X_BT.translation() = Eigen::Vector3d(0.5 * std::cos(q[0]), 0.0, 0.3 + 0.5 * std::sin(q[0]));
    X_BF = Eigen::Isometry3d::Identity();
    X_BF.translation() = Eigen::Vector3d(0.25 * std::cos(q[0]), 0.0, 0.3 + 0.25 * std::sin(q[0]));
  }
};

JointSafety joint(const char* name, double lo, double hi, double lever = 1.0) {
  JointSafety j;
  std::snprintf(j.name.data(), j.name.size(), "%s", name);
  j.min_rad = lo;
  j.max_rad = hi;
  j.max_speed_rad_s = 1.0;
  j.lever_m = lever;
  return j;
}

SafetyLimits gantry_limits() {
  SafetyLimits l;
  l.joint_count = 3;
  l.joints[0] = joint("X", -2.0, 2.0);
  l.joints[1] = joint("Y", -2.0, 2.0);
  l.joints[2] = joint("Z", -1.0, 2.0);
  l.workspace_min_m = {-1.0, -1.0, 0.0};
  l.workspace_max_m = {1.0, 1.0, 1.5};
  l.table_z_m = 0.0;
  l.min_tool_height_m = 0.02;
  l.min_flange_height_m = 0.05;
  l.min_speed_fraction = 0.01;
  l.max_speed_fraction = 0.8;
  l.path_step_m = 0.005;
  return l;
}

SafetyLimits swing_limits() {
  SafetyLimits l;
  l.joint_count = 1;
  l.joints[0] = joint("J1", -kPi, kPi, 0.5);
  l.workspace_min_m = {-1.0, -1.0, 0.0};
  l.workspace_max_m = {1.0, 1.0, 1.5};
  return l;
}

class GantryCheck : public ::testing::Test {
 protected:
  Verdict check(std::vector<double> to, double speed = 0.5, std::vector<double> from = {0.0, 0.0, 0.5}) const {
    return checker_.check_motion(from, to, speed, nullptr);
  }
  Gantry gantry_;
  MotionChecker checker_{gantry_limits(), gantry_};
};

TEST_F(GantryCheck, AllowsAMoveInsideEveryLimit) {
  const Verdict v = check({0.5, -0.5, 0.3});
  EXPECT_TRUE(v.ok) << v.reason();
  EXPECT_EQ(v.rule, Rule::kNone);
  EXPECT_EQ(v.reason(), "");
}

TEST_F(GantryCheck, RejectsTheWrongNumberOfJoints) {
  Verdict v = check({0.5, 0.5});
  EXPECT_EQ(v.rule, Rule::kJointCount);
  EXPECT_EQ(v.reason(), "the target has 2 joints, the arm has 3");
  v = check({0.5, 0.5, 0.5}, 0.5, {0.0, 0.0, 0.5, 0.0});
  EXPECT_EQ(v.rule, Rule::kJointCount);
  EXPECT_EQ(v.reason(), "the current joints have 4 values, the arm has 3");
  v = check({});
  EXPECT_EQ(v.rule, Rule::kJointCount);
}

TEST_F(GantryCheck, RejectsNonFiniteNumbers) {
  Verdict v = check({0.5, kNaN, 0.5});
  EXPECT_EQ(v.rule, Rule::kInvalidInput);
  EXPECT_EQ(v.reason(), "joint Y target is not a finite number");
  v = check({0.5, std::numeric_limits<double>::infinity(), 0.5});
  EXPECT_EQ(v.rule, Rule::kInvalidInput);
  v = check({0.5, 0.5, 0.5}, 0.5, {kNaN, 0.0, 0.5});
  EXPECT_EQ(v.reason(), "the current joints are not all finite numbers");
  v = check({0.5, 0.5, 0.5}, kNaN);
  EXPECT_EQ(v.reason(), "speed_fraction is not a finite number");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().x() = kNaN;
  const std::vector<double> from{0.0, 0.0, 0.5}, to{0.5, 0.5, 0.5};
  v = checker_.check_motion(from, to, 0.5, &X);
  EXPECT_EQ(v.reason(), "the target tool pose is not finite");
}

TEST_F(GantryCheck, SpeedFractionJustInsideAndJustOutside) {
  EXPECT_TRUE(check({0.5, 0.5, 0.5}, 0.8).ok);
  EXPECT_TRUE(check({0.5, 0.5, 0.5}, 0.01).ok);
  Verdict v = check({0.5, 0.5, 0.5}, 0.8 + 1e-12);
  EXPECT_EQ(v.rule, Rule::kSpeed);
  EXPECT_EQ(v.reason(), "speed_fraction 0.8 is outside the allowed [0.01, 0.8]");
  v = check({0.5, 0.5, 0.5}, 0.0);
  EXPECT_EQ(v.rule, Rule::kSpeed);
  v = check({0.5, 0.5, 0.5}, -0.5);
  EXPECT_EQ(v.rule, Rule::kSpeed);
}

TEST_F(GantryCheck, JointLimitJustInsideAndJustOutside) {
  // The workspace (x <= 1) would refuse these first; a wider box isolates the joint rule.
  SafetyLimits l = gantry_limits();
  l.workspace_max_m.x() = 5.0;
  const MotionChecker wide(l, gantry_);
  const std::vector<double> from{0.0, 0.0, 0.5};
  EXPECT_TRUE(wide.check_motion(from, std::vector<double>{2.0 + 0.5e-9, 0.0, 0.5}, 0.5, nullptr).ok);
  const Verdict v = wide.check_motion(from, std::vector<double>{2.0 + 2e-9, 0.0, 0.5}, 0.5, nullptr);
  EXPECT_EQ(v.rule, Rule::kJointLimit);
  EXPECT_EQ(v.reason(), "joint X target 114.592 deg is outside its limits [-114.592, 114.592] deg");
  EXPECT_FALSE(v.on_path);
}

TEST_F(GantryCheck, WorkspaceJustInsideAndJustOutside) {
  EXPECT_TRUE(check({1.0, -1.0, 0.5}).ok);
  Verdict v = check({1.0 + 1e-9, 0.0, 0.5});
  EXPECT_EQ(v.rule, Rule::kWorkspace);
  EXPECT_EQ(v.reason(),
            "the tool point (1.0000, 0.0000, 0.5000) m is outside the workspace x [-1.000, 1.000] y [-1.000, 1.000] "
            "z [0.000, 1.500] m at the target");
  // The flange sits 0.1 m above the tool point: it leaves the box's top first.
  EXPECT_TRUE(check({0.0, 0.0, 1.4}).ok);
  v = check({0.0, 0.0, 1.4 + 1e-9});
  EXPECT_EQ(v.rule, Rule::kWorkspace);
  EXPECT_THAT(std::string(v.reason()), HasSubstr("the flange (0.0000, 0.0000, 1.5000) m is outside the workspace"));
}

TEST_F(GantryCheck, TableClearanceJustInsideAndJustOutside) {
  EXPECT_TRUE(check({0.5, 0.5, 0.02}).ok);
  const Verdict v = check({0.5, 0.5, 0.02 - 1e-9});
  EXPECT_EQ(v.rule, Rule::kTableClearance);
  EXPECT_EQ(v.reason(), "the tool point is 0.0200 m above the table at the target; at least 0.0200 m is required");
}

TEST_F(GantryCheck, FlangeClearanceIsItsOwnRule) {
  SafetyLimits l = gantry_limits();
  l.min_tool_height_m = 0.0;
  l.min_flange_height_m = 0.15;  // the flange is 0.1 above the tool: the tool must stay 0.05 up
  const MotionChecker c(l, gantry_);
  const std::vector<double> from{0.0, 0.0, 0.5};
  EXPECT_TRUE(c.check_motion(from, std::vector<double>{0.0, 0.0, 0.05}, 0.5, nullptr).ok);
  const Verdict v = c.check_motion(from, std::vector<double>{0.0, 0.0, 0.0499}, 0.5, nullptr);
  EXPECT_EQ(v.rule, Rule::kTableClearance);
  EXPECT_THAT(std::string(v.reason()), HasSubstr("the flange is 0.1499 m above the table at the target"));
}

TEST_F(GantryCheck, ATableAboveTheBaseMovesTheClearance) {
  SafetyLimits l = gantry_limits();
  l.table_z_m = 0.2;
  const MotionChecker c(l, gantry_);
  const std::vector<double> from{0.0, 0.0, 0.5};
  EXPECT_TRUE(c.check_motion(from, std::vector<double>{0.0, 0.0, 0.221}, 0.5, nullptr).ok);
  EXPECT_EQ(c.check_motion(from, std::vector<double>{0.0, 0.0, 0.21}, 0.5, nullptr).rule, Rule::kTableClearance);
}

TEST_F(GantryCheck, RejectsAStartOutsideTheWorkspace) {
  const Verdict v = check({0.5, 0.5, 0.5}, 0.5, {1.5, 0.0, 0.5});
  EXPECT_EQ(v.rule, Rule::kWorkspace);
  EXPECT_TRUE(v.on_path);
  EXPECT_EQ(v.path_fraction, 0.0);
  EXPECT_THAT(std::string(v.reason()), HasSubstr("at the current joints (the start of the path)"));
}

TEST_F(GantryCheck, TargetPoseMustMatchTheJoints) {
  const std::vector<double> from{0.0, 0.0, 0.5}, to{0.5, 0.5, 0.5};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.5, 0.5, 0.5);
  EXPECT_TRUE(checker_.check_motion(from, to, 0.5, &X).ok);
  X.translation().y() = 0.501;
  Verdict v = checker_.check_motion(from, to, 0.5, &X);
  EXPECT_EQ(v.rule, Rule::kTargetMismatch);
  EXPECT_EQ(v.reason(), "the target joints reach the tool pose 0.001000 m and 0.000000 deg away from the one asked for");
  X.translation().y() = 0.5;
  X.linear() = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  v = checker_.check_motion(from, to, 0.5, &X);
  EXPECT_EQ(v.rule, Rule::kTargetMismatch);
  EXPECT_THAT(std::string(v.reason()), HasSubstr("0.572958 deg"));
}

TEST_F(GantryCheck, PathSamplesAreDenseEnough) {
  // Lever 1 m per unit of joint: 0.1 m of travel in 5 mm steps.
  EXPECT_EQ(checker_.path_intervals(std::vector<double>{0.0, 0.0, 0.5}, std::vector<double>{0.1, 0.0, 0.5}), 20u);
  EXPECT_EQ(checker_.path_intervals(std::vector<double>{0.0, 0.0, 0.5}, std::vector<double>{0.0, 0.0, 0.5}), 1u);
  EXPECT_EQ(checker_.path_intervals(std::vector<double>{0.0, 0.0, 0.5}, std::vector<double>{0.1, -0.1, 0.6}), 60u);
}

TEST(SwingCheck, RejectsAJointMoveThatSwingsThroughTheTable) {
  const Swing swing;
  const MotionChecker c(swing_limits(), swing);
  // Both ends 0.05 m above the table; half way the tool is 0.2 m under it.
  const std::vector<double> from{-kPi / 6}, to{-5 * kPi / 6};
  EXPECT_TRUE(c.check_pose(from).ok);
  EXPECT_TRUE(c.check_pose(to).ok);
  const Verdict v = c.check_motion(from, to, 0.5, nullptr);
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.rule, Rule::kTableClearance);
  EXPECT_TRUE(v.on_path);
  EXPECT_GT(v.path_fraction, 0.0);
  EXPECT_LT(v.path_fraction, 0.5);
  EXPECT_THAT(std::string(v.reason()), HasSubstr("above the table on the path, "));
  EXPECT_THAT(std::string(v.reason()), HasSubstr("% of the way to the target"));
  // The other way round, over the top, is fine.
  EXPECT_TRUE(c.check_motion(std::vector<double>{kPi / 6}, std::vector<double>{5 * kPi / 6}, 0.5, nullptr).ok);
}

TEST(SwingCheck, SamplesFindAShortDip) {
  // z = 0.3 + 0.5 sin(q) >= 0.02 needs sin(q) >= -0.56, q >= -0.594 rad (the flange, half as far
  // out, stays higher): a target just past that is refused, one just before it allowed.
  const Swing swing;
  const MotionChecker c(swing_limits(), swing);
  EXPECT_TRUE(c.check_motion(std::vector<double>{0.0}, std::vector<double>{-0.59}, 0.5, nullptr).ok);
  EXPECT_EQ(c.check_motion(std::vector<double>{0.0}, std::vector<double>{-0.60}, 0.5, nullptr).rule,
            Rule::kTableClearance);
}

TEST(SafetyLimitsCheck, NamesEveryProblem) {
  SafetyLimits l = gantry_limits();
  EXPECT_TRUE(check_safety_limits(l).empty());
  l.workspace_max_m.y() = -2.0;
  l.joints[1].min_rad = 3.0;
  l.joints[2].max_speed_rad_s = 0.0;
  l.max_speed_fraction = 1.5;
  l.path_step_m = 0.0;
  const std::vector<std::string> issues = check_safety_limits(l);
  ASSERT_EQ(issues.size(), 5u);
  EXPECT_EQ(issues[0], "joint Y: the limits [171.887, 114.592] deg are not a range");
  EXPECT_EQ(issues[1], "joint Z: the rated speed must be positive, not 0 deg/s");
  EXPECT_EQ(issues[2], "workspace: y [-1, -2] m is not a range (min must be below max)");
  EXPECT_EQ(issues[3], "max_speed_fraction must be in (0, 1], not 1.5");
  EXPECT_EQ(issues[4], "path_step_m must be at least 0.001 m, not 0");
  SafetyLimits none;
  EXPECT_THAT(check_safety_limits(none).front(), HasSubstr("the arm must have 1 to 8 joints, not 0"));
}

TEST(SafetyLimitsCheck, ATableAtTheTopOfTheBoxLeavesNoRoom) {
  SafetyLimits l = gantry_limits();
  l.table_z_m = 1.49;
  const std::vector<std::string> issues = check_safety_limits(l);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_THAT(issues[0], HasSubstr("leaves no room below the workspace's top"));
}

TEST(RealTime, CheckMotionAllocatesNothing) {
  const Gantry gantry;
  const MotionChecker c(gantry_limits(), gantry);
  const Swing swing;
  const MotionChecker s(swing_limits(), swing);
  const std::vector<double> from{0.0, 0.0, 0.5}, ok{0.5, 0.5, 0.5}, low{0.5, 0.5, 0.0}, far{3.0, 0.0, 0.5};
  const std::vector<double> s_from{-kPi / 6}, s_to{-5 * kPi / 6};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.5, 0.5, 0.5);
  pipekit::test::AllocationCounter allocations;
  int refused = 0;
  for (int n = 0; n < 100; ++n) {
    refused += c.check_motion(from, ok, 0.5, &X).ok ? 0 : 1;
    refused += c.check_motion(from, low, 0.5, nullptr).ok ? 1 : 0;
    refused += c.check_motion(from, far, 0.5, nullptr).ok ? 1 : 0;
    refused += s.check_motion(s_from, s_to, 0.5, nullptr).ok ? 1 : 0;
  }
  EXPECT_EQ(allocations.stop(), 0);
  EXPECT_EQ(refused, 0);
  static_assert(noexcept(c.check_motion(from, ok, 0.5, nullptr)));
  static_assert(noexcept(c.check_pose(ok)));
}

}  // namespace
}  // namespace pipekit::robot::test
