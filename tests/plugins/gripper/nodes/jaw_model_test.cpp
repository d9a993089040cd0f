// The angle-opening model and the checks both gripper nodes share, without a node around them.
#include "nodes/jaw_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nodes/jaw_setup.hpp"

namespace pipekit::gripper {
namespace {

using ::testing::HasSubstr;

JawModel make_or_die(std::vector<double> angles, std::vector<double> openings) {
  JawModel::Problem problem;
  auto model = JawModel::make(std::move(angles), std::move(openings), &problem);
  if (!model) ADD_FAILURE() << problem.param << ": " << problem.message;
  return *model;
}

JawModel::Problem problem_of(std::vector<double> angles, std::vector<double> openings) {
  JawModel::Problem problem;
  EXPECT_FALSE(JawModel::make(std::move(angles), std::move(openings), &problem).has_value());
  return problem;
}

TEST(JawModel, TwoPointsGiveALinearMap) {
  const JawModel model = make_or_die({10, 170}, {0.0, 0.10});
  EXPECT_DOUBLE_EQ(model.opening_m(10), 0.0);
  EXPECT_DOUBLE_EQ(model.opening_m(170), 0.10);
  EXPECT_DOUBLE_EQ(model.opening_m(90), 0.05);
  EXPECT_DOUBLE_EQ(model.opening_m(50), 0.025);
  EXPECT_DOUBLE_EQ(model.max_opening_m(), 0.10);
}

TEST(JawModel, MorePointsFollowALinkagesCurve) {
  // A lever gripper measured at four angles: its fingertips move on arcs, fast near closed, slowly near open.
  const JawModel model = make_or_die({10, 50, 90, 170}, {0.0, 0.04, 0.07, 0.09});
  EXPECT_DOUBLE_EQ(model.opening_m(30), 0.02);
  EXPECT_DOUBLE_EQ(model.opening_m(70), 0.055);
  EXPECT_DOUBLE_EQ(model.opening_m(130), 0.08);
  EXPECT_DOUBLE_EQ(model.opening_m(90), 0.07);
}

TEST(JawModel, AFlippedHornMayCloseWithTheAngle) {
  const JawModel model = make_or_die({20, 160}, {0.08, 0.01});
  EXPECT_DOUBLE_EQ(model.opening_m(20), 0.08);
  EXPECT_DOUBLE_EQ(model.opening_m(90), 0.045);
  EXPECT_DOUBLE_EQ(model.max_opening_m(), 0.08);
}

TEST(JawModel, NeverExtrapolates) {
  const JawModel model = make_or_die({10, 170}, {0.0, 0.10});
  EXPECT_DOUBLE_EQ(model.opening_m(0), 0.0);
  EXPECT_DOUBLE_EQ(model.opening_m(180), 0.10);
  EXPECT_DOUBLE_EQ(model.opening_m(std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_TRUE(model.covers(10, 170));
  EXPECT_FALSE(model.covers(5, 170));
  EXPECT_FALSE(model.covers(10, 171));
}

TEST(JawModel, RefusesBadTablesNamingTheList) {
  auto p = problem_of({90}, {0.05});
  EXPECT_EQ(p.param, "angles_deg");
  EXPECT_EQ(p.message, "the calibration needs at least two points (angle, opening); got 1");
  p = problem_of({10, 170}, {0.0});
  EXPECT_EQ(p.param, "openings_m");
  EXPECT_EQ(p.message, "has 1 openings for 2 angles in angles_deg; give one per angle");
  p = problem_of({10, 190}, {0.0, 0.1});
  EXPECT_EQ(p.param, "angles_deg");
  EXPECT_EQ(p.message, "angle 190 (point 2) is not a servo angle in 0...180 deg");
  p = problem_of({10, 90, 90}, {0.0, 0.05, 0.06});
  EXPECT_EQ(p.message, "angles must increase strictly; 90 follows 90 (point 3)");
  p = problem_of({10, 170}, {0.0, 100.0});
  EXPECT_EQ(p.param, "openings_m");
  EXPECT_EQ(p.message, "opening 100 m (point 2) is not in 0...1 m (openings are in metres)");
  p = problem_of({10, 90, 170}, {0.0, 0.06, 0.05});
  EXPECT_EQ(p.message,
            "openings must grow or shrink strictly with the angle; 0.05 m at 170 deg follows 0.06 m at 90 deg");
  p = problem_of({10, 170}, {0.05, 0.05});
  EXPECT_THAT(p.message, HasSubstr("strictly"));
  p = problem_of({10, 170}, {0.0, std::numeric_limits<double>::infinity()});
  EXPECT_EQ(p.param, "openings_m");
}

std::optional<JawSetup> resolve_or_die(const JawParams& params, std::optional<AngleRange> board = std::nullopt) {
  std::optional<JawSetup> setup;
  if (auto problem = params.resolve(board, &setup)) ADD_FAILURE() << problem->param << ": " << problem->message;
  return setup;
}

JawModel::Problem resolve_problem(const JawParams& params, std::optional<AngleRange> board = std::nullopt) {
  std::optional<JawSetup> setup;
  auto problem = params.resolve(board, &setup);
  EXPECT_TRUE(problem.has_value());
  return problem.value_or(JawModel::Problem{});
}

TEST(JawSetup, DefaultsAreTheFirmwaresAngles) {
  const auto setup = resolve_or_die(JawParams{});
  ASSERT_TRUE(setup);
  EXPECT_EQ(setup->allowed.str(), "10..170 deg");
  EXPECT_EQ(setup->open_deg, 170);
  EXPECT_EQ(setup->close_deg, 10);
  EXPECT_DOUBLE_EQ(setup->open_opening_m(), 0.10);
  EXPECT_DOUBLE_EQ(setup->close_opening_m(), 0.0);
  EXPECT_FALSE(setup->open_is_board);  // no board: a simulator
}

TEST(JawSetup, OpenAndCloseAreTheBoardsOwnWhenItsLimitsAreInside) {
  auto setup = resolve_or_die(JawParams{}, AngleRange{10, 170});
  EXPECT_TRUE(setup->open_is_board);
  EXPECT_TRUE(setup->close_is_board);
  EXPECT_EQ(setup->limits_note, " (min_deg..max_deg 10..170 deg, the board's 10..170 deg)");
  // A board wider than the limits: open and close are angles at the limits.
  setup = resolve_or_die(JawParams{}, AngleRange{0, 180});
  EXPECT_FALSE(setup->open_is_board);
  EXPECT_EQ(setup->open_deg, 170);
  // A narrower board: its limits are the allowed range.
  setup = resolve_or_die(JawParams{}, AngleRange{20, 150});
  EXPECT_EQ(setup->allowed.str(), "20..150 deg");
  EXPECT_TRUE(setup->open_is_board);
  EXPECT_EQ(setup->open_deg, 150);
}

TEST(JawSetup, RefusesInconsistentParametersNamingThem) {
  JawParams p;
  p.min_deg = 120;
  p.max_deg = 100;
  EXPECT_EQ(resolve_problem(p).message, "min_deg 120 deg is above max_deg 100 deg");

  p = JawParams{};
  p.min_deg = 0;
  auto problem = resolve_problem(p);
  EXPECT_EQ(problem.param, "angles_deg");
  EXPECT_EQ(problem.message,
            "the calibration points cover 10..170 deg but min_deg..max_deg is 0..170 deg: measure the opening at the "
            "limits too (the model does not extrapolate)");

  p = JawParams{};
  p.open_deg = 175;
  problem = resolve_problem(p);
  EXPECT_EQ(problem.param, "open_deg");
  EXPECT_EQ(problem.message, "open_deg 175 deg is outside min_deg..max_deg 10..170 deg");

  p = JawParams{};
  p.open_deg = 160;
  problem = resolve_problem(p, AngleRange{20, 150});
  EXPECT_EQ(problem.message,
            "open_deg 160 deg is outside the allowed range 20..150 deg (min_deg..max_deg 10..170 deg, the board's "
            "20..150 deg)");

  p = JawParams{};
  p.open_deg = 90;
  p.close_deg = 90;
  EXPECT_EQ(resolve_problem(p).message, "'open' and 'close' are both 90 deg: the jaws could not move");

  p = JawParams{};
  p.openings_m = {0.10, 0.0};  // horn flipped, open and close left at their defaults
  problem = resolve_problem(p);
  EXPECT_EQ(problem.param, "open_deg");
  EXPECT_EQ(problem.message,
            "'open' (170 deg, 0.000 m) does not open wider than 'close' (10 deg, 0.100 m): set open_deg and close_deg, "
            "or check openings_m");
  p.open_deg = 10;
  p.close_deg = 170;
  EXPECT_TRUE(resolve_or_die(p).has_value());

  p = JawParams{};
  problem = resolve_problem(p, AngleRange{175, 180});
  EXPECT_EQ(problem.param, "min_deg");
  EXPECT_EQ(problem.message, "min_deg..max_deg 10..170 deg and the board's limits 175..180 deg do not overlap");
}

TEST(JawSetup, CommandsResolveToWholeDegreesInsideTheRange) {
  const auto setup = resolve_or_die(JawParams{});
  auto t = resolve_command({1, GripperAction::kMoveTo, 42.4}, *setup);
  ASSERT_TRUE(t);
  EXPECT_EQ(t.value().angle_deg, 42);
  t = resolve_command({2, GripperAction::kMoveTo, 170.4}, *setup);
  ASSERT_TRUE(t);
  EXPECT_EQ(t.value().angle_deg, 170);
  t = resolve_command({3, GripperAction::kMoveTo, 170.5}, *setup);
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().message, "move_to 170.5 deg is outside the allowed range 10..170 deg; nothing moved");
  t = resolve_command({4, GripperAction::kMoveTo, -1e300}, *setup);
  EXPECT_EQ(t.error().message, "move_to -1e+300 deg is outside the allowed range 10..170 deg; nothing moved");
  t = resolve_command({5, GripperAction::kMoveTo, std::nan("")}, *setup);
  EXPECT_EQ(t.error().message, "move_to angle nan is not a number of degrees; nothing moved");
  t = resolve_command({6, static_cast<GripperAction>(7), 0}, *setup);
  EXPECT_EQ(t.error().message, "unknown gripper action 7; nothing moved");
  t = resolve_command({7, GripperAction::kClose, 99}, *setup);  // close ignores the angle
  EXPECT_EQ(t.value().angle_deg, 10);
}

TEST(JawSetup, MotionTimeFollowsTheServoSpeed) {
  JawParams p;
  p.speed_deg_per_s = 600;
  p.settle_s = 0.05;
  const auto setup = resolve_or_die(p);
  EXPECT_DOUBLE_EQ(setup->motion_time_s(10, 70), 0.1 + 0.05);
  EXPECT_DOUBLE_EQ(setup->motion_time_s(70, 10), 0.1 + 0.05);
  EXPECT_DOUBLE_EQ(setup->motion_time_s(-1, 90), 160.0 / 600 + 0.05);  // unknown start: the whole range
}

}  // namespace
}  // namespace pipekit::gripper
