// sim_gripper through the SDK harness, on a fake World the test watches: which calls the node makes
// on the world, with which openings, and what it reports back.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "pipekit/sim/world.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/robot.hpp"

namespace pipekit::gripper {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using Harness = pipekit::testing::NodeHarness;

GripperCommand open_cmd(std::uint64_t id) { return {id, GripperAction::kOpen, 0}; }
GripperCommand close_cmd(std::uint64_t id) { return {id, GripperAction::kClose, 0}; }
GripperCommand move_cmd(std::uint64_t id, double angle_deg) { return {id, GripperAction::kMoveTo, angle_deg}; }

std::string fmt(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", v);
  return text;
}

/// A world with one object (id 3, 0.060 m wide) that a grasp takes when the jaws open wider than it,
/// recording every call.
class FakeWorld final : public sim::World {
 public:
  FakeWorld() {
    auto snap = std::make_shared<sim::WorldSnapshot>();
    sim::ObjectState can;
    can.id = 3;
    can.class_id = 1;
    can.label = "pepsi_can";
    can.grip_width_m = 0.060;
    snap->objects.push_back(can);
    snapshot_ = snap;
  }
  std::shared_ptr<const sim::WorldSnapshot> snapshot() const override {
    std::lock_guard lock(m_);
    return snapshot_;
  }
  void set_arm(const sim::ArmState&) override { record("set_arm"); }
  void set_jaws(const sim::JawState& jaws) override {
    record("set_jaws " + fmt(jaws.opening_m));
    std::lock_guard lock(m_);
    auto snap = std::make_shared<sim::WorldSnapshot>(*snapshot_);
    snap->jaws = jaws;
    snapshot_ = snap;
  }
  sim::GraspOutcome grasp(double opening_m) override {
    record("grasp " + fmt(opening_m));
    if (!object_reachable) return {-1, "no object between the jaws"};
    if (opening_m < 0.060) return {-1, "object 3 is 0.060 m wide, the jaws open to " + fmt(opening_m) + " m"};
    if (!slippery) set_attached(true);
    // As the real world does: the fingers stop on the object.
    std::lock_guard lock(m_);
    auto snap = std::make_shared<sim::WorldSnapshot>(*snapshot_);
    snap->jaws = sim::JawState{0.058, true};
    snapshot_ = snap;
    return {3, ""};
  }
  int release() override {
    record("release");
    std::lock_guard lock(m_);
    if (!snapshot_->objects[0].attached) return -1;
    auto snap = std::make_shared<sim::WorldSnapshot>(*snapshot_);
    snap->objects[0].attached = false;
    snapshot_ = snap;
    return 3;
  }
  bool place_object(int, const Pose&) override { return false; }
  bool scatter(std::uint64_t, std::string*) override { return false; }

  void set_attached(bool attached) {
    std::lock_guard lock(m_);
    auto snap = std::make_shared<sim::WorldSnapshot>(*snapshot_);
    snap->objects[0].attached = attached;
    snapshot_ = snap;
  }
  std::vector<std::string> calls() const {
    std::lock_guard lock(m_);
    return calls_;
  }

  bool object_reachable = true;
  bool slippery = false;  ///< a grasp takes the object but does not keep it

 private:
  void record(std::string call) {
    std::lock_guard lock(m_);
    calls_.push_back(std::move(call));
  }
  mutable std::mutex m_;
  std::shared_ptr<const sim::WorldSnapshot> snapshot_;
  std::vector<std::string> calls_;
};

class SimGripperTest : public ::testing::Test {
 protected:
  std::vector<GripperState> run(const std::vector<GripperCommand>& commands,
                                const std::string& params = "{time_scale: 0}") {
    Harness h("sim_gripper", params);
    h.provide<sim::World>("world", world_);
    std::int64_t t = 0;
    for (const GripperCommand& c : commands) h.push("command", c, Timestamp(t += 1'000'000));
    status_ = h.run();
    return h.values<GripperState>("state");
  }
  std::shared_ptr<FakeWorld> world_ = std::make_shared<FakeWorld>();
  Status status_;
};

TEST_F(SimGripperTest, StartsWithTheJawsOpenAndSaysSo) {
  const auto states = run({});
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  ASSERT_EQ(states.size(), 1u);
  EXPECT_EQ(states[0].last_outcome, MotionOutcome::kNone);
  EXPECT_EQ(states[0].angle_deg, 170);
  EXPECT_EQ(states[0].hold, GripperHold::kEmpty);
  EXPECT_EQ(states[0].message,
            "jaws at 170 deg (0.100 m); allowed 10..170 deg, open 170 deg (0.100 m), close 10 deg (0.000 m)");
  EXPECT_THAT(world_->calls(), ElementsAre("set_jaws 0.1000"));
}

TEST_F(SimGripperTest, CloseGraspsWithTheCurrentOpening) {
  const auto states = run({move_cmd(1, 122), close_cmd(2)});  // 122 deg: 0.070 m
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  ASSERT_EQ(states.size(), 3u);
  EXPECT_THAT(world_->calls(), ElementsAre("set_jaws 0.1000", "set_jaws 0.0700", "grasp 0.0700"));
  EXPECT_EQ(states[1].angle_deg, 122);
  EXPECT_EQ(states[1].hold, GripperHold::kEmpty);
  const GripperState& held = states[2];
  EXPECT_EQ(held.last_id, 2u);
  EXPECT_EQ(held.last_outcome, MotionOutcome::kDone);
  EXPECT_EQ(held.angle_deg, 10);
  EXPECT_EQ(held.hold, GripperHold::kHolding);
  EXPECT_EQ(held.held_object_id, 3);
  EXPECT_EQ(held.message, "holding object 3 (0.058 m between the fingers)");
}

TEST_F(SimGripperTest, ClosingOnNothingReportsEmptyWithTheWorldsReason) {
  world_->object_reachable = false;
  auto states = run({close_cmd(1)});
  ASSERT_EQ(states.size(), 2u);
  EXPECT_EQ(states[1].last_outcome, MotionOutcome::kDone);  // the jaws did close
  EXPECT_EQ(states[1].hold, GripperHold::kEmpty);
  EXPECT_EQ(states[1].held_object_id, -1);
  EXPECT_EQ(states[1].message, "no object between the jaws");
}

TEST_F(SimGripperTest, JawsTooNarrowForTheObjectGraspNothing) {
  const auto states = run({move_cmd(1, 82), close_cmd(2)});  // 82 deg: 0.045 m, the can is 0.060 m
  ASSERT_EQ(states.size(), 3u);
  EXPECT_THAT(world_->calls(), ElementsAre("set_jaws 0.1000", "set_jaws 0.0450", "grasp 0.0450"));
  EXPECT_EQ(states[2].hold, GripperHold::kEmpty);
  EXPECT_EQ(states[2].message, "object 3 is 0.060 m wide, the jaws open to 0.0450 m");
}

TEST_F(SimGripperTest, OpenSetsTheJawsThenReleases) {
  const auto states = run({close_cmd(1), open_cmd(2)});
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  ASSERT_EQ(states.size(), 3u);
  EXPECT_THAT(world_->calls(), ElementsAre("set_jaws 0.1000", "grasp 0.1000", "set_jaws 0.1000", "release"));
  EXPECT_EQ(states[1].hold, GripperHold::kHolding);
  EXPECT_EQ(states[2].hold, GripperHold::kEmpty);
  EXPECT_EQ(states[2].held_object_id, -1);
  EXPECT_EQ(states[2].angle_deg, 170);
  EXPECT_EQ(states[2].message, "released object 3");
}

TEST_F(SimGripperTest, OpeningPastTheHeldObjectDropsItNarrowingKeepsIt) {
  const auto states = run({close_cmd(1), move_cmd(2, 50), move_cmd(3, 122)});  // 0.025 m, then 0.070 m
  ASSERT_EQ(states.size(), 4u);
  EXPECT_EQ(states[2].hold, GripperHold::kHolding);
  EXPECT_EQ(states[2].message, "still holding object 3 (0.058 m between the fingers)");
  EXPECT_EQ(states[3].hold, GripperHold::kEmpty);
  EXPECT_EQ(states[3].message, "released object 3");
  EXPECT_THAT(world_->calls(), ElementsAre("set_jaws 0.1000", "grasp 0.1000", "set_jaws 0.0700", "release"));
}

TEST_F(SimGripperTest, NoticesWhenTheWorldNoLongerHasTheObjectInTheJaws) {
  world_->slippery = true;  // the grasp succeeds, then the object is out of the jaws at once
  const auto states = run({close_cmd(1), move_cmd(2, 30)});
  ASSERT_EQ(states.size(), 3u);
  EXPECT_EQ(states[1].hold, GripperHold::kHolding);
  EXPECT_EQ(states[1].message, "holding object 3 (0.058 m between the fingers)");
  EXPECT_EQ(states[2].hold, GripperHold::kEmpty);
  EXPECT_EQ(states[2].held_object_id, -1);
  EXPECT_EQ(states[2].message, "object 3 is no longer in the jaws");
}

TEST_F(SimGripperTest, TakesAnObjectTheWorldHasInTheJawsAtStartAsHeld) {
  world_->set_attached(true);
  const auto states = run({open_cmd(1)}, "{time_scale: 0, initial_deg: 10}");
  ASSERT_EQ(states.size(), 2u);
  EXPECT_EQ(states[0].hold, GripperHold::kHolding);
  EXPECT_EQ(states[0].held_object_id, 3);
  EXPECT_THAT(states[0].message,
              HasSubstr("still holding object 3 (0.060 m between the fingers); jaws at 10 deg (0.060 m)"));
  EXPECT_EQ(states[1].hold, GripperHold::kEmpty);
  EXPECT_EQ(states[1].message, "released object 3");
}

TEST_F(SimGripperTest, RefusesAnglesOutsideTheLimitsAndMovesNothing) {
  const auto states = run({move_cmd(1, 175), move_cmd(2, 9.4)});
  ASSERT_EQ(states.size(), 3u);
  EXPECT_EQ(states[1].last_outcome, MotionOutcome::kRejected);
  EXPECT_EQ(states[1].message, "move_to 175 deg is outside the allowed range 10..170 deg; nothing moved");
  EXPECT_EQ(states[1].angle_deg, 170);
  EXPECT_EQ(states[2].last_outcome, MotionOutcome::kRejected);
  EXPECT_THAT(world_->calls(), ElementsAre("set_jaws 0.1000"));  // only the start
}

TEST_F(SimGripperTest, UsesTheSameCalibrationParametersAsTheRealGripper) {
  const auto states = run({move_cmd(1, 90)},
                          "{time_scale: 0, min_deg: 20, max_deg: 160, angles_deg: [20, 90, 160], "
                          "openings_m: [0.0, 0.06, 0.08], initial_deg: 20}");
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  EXPECT_THAT(world_->calls(), ElementsAre("set_jaws 0.0000", "set_jaws 0.0600"));
}

TEST_F(SimGripperTest, NeverWaitsInADeterministicRun) {
  // The harness runs on a virtual clock: 170 -> 110 deg at 60 deg/s plus 0.5 s settling would take
  // 150 s at this time scale in a real-time run.
  const auto begin = std::chrono::steady_clock::now();
  run({move_cmd(1, 110)}, "{time_scale: 100, speed_deg_per_s: 60, settle_s: 0.5}");
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  EXPECT_LT(std::chrono::steady_clock::now() - begin, std::chrono::seconds(30));
}

TEST_F(SimGripperTest, OnStopCanOpenTheJaws) {
  run({close_cmd(1)}, "{time_scale: 0, on_stop: open}");
  EXPECT_THAT(world_->calls(), ElementsAre("set_jaws 0.1000", "grasp 0.1000", "set_jaws 0.1000", "release"));
}

TEST_F(SimGripperTest, NeedsAWorld) {
  Harness h("sim_gripper", "{time_scale: 0}");
  h.push("command", open_cmd(1), Timestamp(1));
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("needs a resource for slot 'world' (pipekit/sim/World)"));
}

TEST_F(SimGripperTest, RefusesAnInitialAngleOutsideTheLimits) {
  Harness h("sim_gripper", "{time_scale: 0, initial_deg: 5}");
  h.provide<sim::World>("world", world_);
  h.push("command", open_cmd(1), Timestamp(1));
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("initial_deg 5 deg is outside min_deg..max_deg 10..170 deg"));
}

}  // namespace
}  // namespace pipekit::gripper
