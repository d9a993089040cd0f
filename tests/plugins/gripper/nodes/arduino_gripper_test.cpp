// arduino_gripper through the SDK harness, against FakeBoard on a pseudo-terminal: the node is loaded
// by type name from the built plugin, exactly as a pipeline loads it. Timeouts are 100-300 ms.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "../fake_board.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/robot.hpp"

namespace pipekit::gripper {
namespace {

using namespace std::chrono_literals;
using ::testing::ElementsAre;
using testing::FakeBoard;
using testing::FakeBoardOptions;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using Clock = std::chrono::steady_clock;
using Harness = pipekit::testing::NodeHarness;

GripperCommand open_cmd(std::uint64_t id) { return {id, GripperAction::kOpen, 0}; }
GripperCommand close_cmd(std::uint64_t id) { return {id, GripperAction::kClose, 0}; }
GripperCommand move_cmd(std::uint64_t id, double angle_deg) { return {id, GripperAction::kMoveTo, angle_deg}; }

class ArduinoGripperTest : public ::testing::Test {
 protected:
  void start_board(FakeBoardOptions options = {}) {
    board_ = std::make_unique<FakeBoard>(std::move(options));
    ASSERT_TRUE(board_->ok()) << board_->error();
  }
  /// The node's parameters: short timeouts, no waiting for the servo, plus `extra` ("k: v, ...").
  std::string params(const std::string& extra = "") const {
    return "{device: " + board_->device() + ", banner_timeout_s: 0.3, reply_timeout_s: 0.1, retries: 2, " +
           "wait_for_motion: false" + (extra.empty() ? "" : ", " + extra) + "}";
  }
  /// Runs the node on `commands` (one per millisecond) and returns its states.
  std::vector<GripperState> run(const std::vector<GripperCommand>& commands, const std::string& extra = "") {
    Harness h("arduino_gripper", params(extra));
    std::int64_t t = 0;
    for (const GripperCommand& c : commands) h.push("command", c, Timestamp(t += 1'000'000));
    status_ = h.run();
    return h.values<GripperState>("state");
  }

  std::unique_ptr<FakeBoard> board_;
  Status status_;
};

TEST_F(ArduinoGripperTest, EmitsTheBoardsStateAtStart) {
  start_board();
  const auto states = run({});
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  EXPECT_EQ(board_->boots(), 1);
  ASSERT_EQ(states.size(), 1u);
  EXPECT_EQ(states[0].last_id, 0u);
  EXPECT_EQ(states[0].last_outcome, MotionOutcome::kNone);
  EXPECT_EQ(states[0].angle_deg, -1);  // not driven since the board's boot
  EXPECT_EQ(states[0].hold, GripperHold::kUnknown);
  EXPECT_EQ(states[0].message,
            "connected: \"READY gripper v1 min=10 max=170\"; allowed 10..170 deg, open 170 deg (0.100 m), close 10 deg "
            "(0.000 m); the servo has not been driven since the board's boot");
  EXPECT_THAT(board_->received(), ElementsAre("S #1"));
}

TEST_F(ArduinoGripperTest, OpensMovesAndClosesWithTheAcknowledgedAngles) {
  start_board();
  const auto states = run({open_cmd(1), move_cmd(2, 42), close_cmd(3), move_cmd(4, 99.6)});
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  ASSERT_EQ(states.size(), 5u);
  const std::vector<double> angles{170, 42, 10, 100};
  for (std::size_t i = 0; i < 4; ++i) {
    const GripperState& s = states[i + 1];
    EXPECT_EQ(s.last_id, i + 1);
    EXPECT_EQ(s.last_outcome, MotionOutcome::kDone) << s.message;
    EXPECT_EQ(s.angle_deg, angles[i]);
    EXPECT_EQ(s.hold, GripperHold::kUnknown);
    EXPECT_EQ(s.message, "");
  }
  // The board's own open and close, then whole degrees.
  EXPECT_THAT(board_->received(), ElementsAre("S #1", "O #2", "A 42 #3", "C #4", "A 100 #5"));
  EXPECT_EQ(board_->angle(), 100);
}

TEST_F(ArduinoGripperTest, ConfiguredOpenAndCloseAnglesAreSentAsAngles) {
  start_board();
  const auto states = run({open_cmd(1), close_cmd(2)}, "open_deg: 150, close_deg: 30, checksum: true");
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  ASSERT_EQ(states.size(), 3u);
  EXPECT_EQ(states[1].angle_deg, 150);
  EXPECT_EQ(states[2].angle_deg, 30);
  EXPECT_THAT(board_->received(), ElementsAre("S #1*61", "A 150 #2*64", "A 30 #3*52"));
}

TEST_F(ArduinoGripperTest, RefusesAnglesOutsideTheLimitsAndSendsNothing) {
  start_board({.min_deg = 10, .max_deg = 170});
  const auto states = run({move_cmd(1, 42), move_cmd(2, 160), move_cmd(3, std::nan("")), move_cmd(4, 5)},
                          "min_deg: 20, max_deg: 150, angles_deg: [20, 150], openings_m: [0, 0.08]");
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  ASSERT_EQ(states.size(), 5u);
  EXPECT_EQ(states[1].last_outcome, MotionOutcome::kDone);
  EXPECT_EQ(states[2].last_id, 2u);
  EXPECT_EQ(states[2].last_outcome, MotionOutcome::kRejected);
  EXPECT_EQ(states[2].message, "gripper on " + board_->device() +
                                   ": move_to 160 deg is outside the allowed range 20..150 deg (min_deg..max_deg "
                                   "20..150 deg, the board's 10..170 deg); nothing moved");
  EXPECT_EQ(states[2].angle_deg, 42);  // still where the last command put it
  EXPECT_EQ(states[3].last_outcome, MotionOutcome::kRejected);
  EXPECT_THAT(states[3].message, HasSubstr("not a number"));
  EXPECT_EQ(states[4].last_outcome, MotionOutcome::kRejected);
  EXPECT_THAT(board_->received(), ElementsAre("S #1", "A 42 #2"));
}

TEST_F(ArduinoGripperTest, ASilentBoardFailsAfterTheRetriesInBoundedTime) {
  start_board({.silent_after_replies = 1});  // answers the status query at start, then nothing
  const auto begin = Clock::now();
  const auto states = run({move_cmd(1, 42), move_cmd(2, 50)});
  const auto elapsed = Clock::now() - begin;
  ASSERT_TRUE(status_.is_ok()) << status_.message();  // a failed command is a state, not a failed run
  ASSERT_EQ(states.size(), 3u);
  EXPECT_EQ(states[1].last_outcome, MotionOutcome::kFailed);
  EXPECT_EQ(states[1].message,
            "gripper on " + board_->device() + ": no reply to \"A 42 #2\" after 3 attempts of 100 ms");
  EXPECT_EQ(states[1].angle_deg, -1);  // the last acknowledged angle: none yet
  EXPECT_EQ(states[2].last_outcome, MotionOutcome::kFailed);
  EXPECT_THAT(board_->received(),
              ElementsAre("S #1", "A 42 #2", "A 42 #2", "A 42 #2", "A 50 #3", "A 50 #3", "A 50 #3"));
  // Two commands of 3 x 100 ms each, plus the connection: well under 2 s.
  EXPECT_LT(elapsed, 2s);
}

TEST_F(ArduinoGripperTest, ABoardErrorIsAFailure) {
  start_board({.force_error = 5});
  Harness h("arduino_gripper", params());
  h.push("command", move_cmd(1, 42), Timestamp(1));
  // The status query at start is refused too: the run does not start.
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("start() failed: status query at start failed: gripper on " + board_->device() +
                                     ": the board rejected \"S #1\": error 5 (forced)"));
}

TEST_F(ArduinoGripperTest, SkipsNoiseOnTheLine) {
  using namespace std::string_literals;
  start_board({.noise_before_reply = "\x01\x02\xff garbage\r\nOK #99 12\r\nREADY gripper\r\n"s});
  const auto states = run({open_cmd(1), move_cmd(2, 42), close_cmd(3)});
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  ASSERT_EQ(states.size(), 4u);
  EXPECT_EQ(states[1].angle_deg, 170);
  EXPECT_EQ(states[2].angle_deg, 42);
  EXPECT_EQ(states[3].angle_deg, 10);
  for (std::size_t i = 1; i < 4; ++i) EXPECT_EQ(states[i].last_outcome, MotionOutcome::kDone) << states[i].message;
  EXPECT_THAT(board_->received(), ElementsAre("S #1", "O #2", "A 42 #3", "C #4"));  // nothing resent
}

TEST_F(ArduinoGripperTest, ABoardThatRebootsMidRunIsCommandedAgainAndSaysSo) {
  // The board browns out right after acknowledging the first move: the next command is lost while it
  // boots, its banner comes, and the resent command is carried out.
  start_board({.reboot_after_replies = 2, .reboot_delay = 150ms});
  const auto states = run({move_cmd(1, 42), move_cmd(2, 60), move_cmd(3, 70)});
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  ASSERT_EQ(states.size(), 4u);
  EXPECT_EQ(states[1].last_outcome, MotionOutcome::kDone);
  EXPECT_EQ(states[2].last_outcome, MotionOutcome::kDone) << states[2].message;
  EXPECT_EQ(states[2].angle_deg, 60);
  EXPECT_EQ(states[2].message,
            "the board rebooted (its banner came again): the command was sent again after the reboot and carried out");
  EXPECT_EQ(states[3].message, "");  // said once
  EXPECT_EQ(board_->angle(), 70);
}

TEST_F(ArduinoGripperTest, ABootLongerThanTheRetriesIsFollowedByOneMoreAttemptAfterTheBanner) {
  // One attempt of 300 ms against a boot of 150 ms: the attempt goes to the booting board, the banner
  // comes while it waits, and the command is sent once more.
  start_board({.reboot_after_replies = 2, .reboot_delay = 150ms});
  Harness h("arduino_gripper",
            "{device: " + board_->device() +
                ", banner_timeout_s: 0.3, reply_timeout_s: 0.3, retries: 0, wait_for_motion: false}");
  h.push("command", move_cmd(1, 42), Timestamp(1));
  h.push("command", move_cmd(2, 60), Timestamp(2));
  const Status s = h.run();
  ASSERT_TRUE(s.is_ok()) << s.message();
  const auto states = h.values<GripperState>("state");
  ASSERT_EQ(states.size(), 3u);
  EXPECT_EQ(states[2].last_outcome, MotionOutcome::kDone) << states[2].message;
  EXPECT_EQ(states[2].angle_deg, 60);
  EXPECT_THAT(states[2].message, HasSubstr("the board rebooted"));
  EXPECT_EQ(board_->angle(), 60);
  // "A 60 #3" was lost in the boot; the board heard the command sent after its banner, numbered anew.
  EXPECT_THAT(board_->received(), ElementsAre("S #1", "A 42 #2", "A 60 #4"));
}

TEST_F(ArduinoGripperTest, AHangUpFailsTheCommandAndTheNextOneTriesToReopenThePort) {
  start_board({.hang_up_after_replies = 2});
  const auto begin = Clock::now();
  const auto states = run({move_cmd(1, 42), move_cmd(2, 60), move_cmd(3, 70)});
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  ASSERT_EQ(states.size(), 4u);
  EXPECT_EQ(states[1].last_outcome, MotionOutcome::kDone);
  EXPECT_EQ(states[2].last_outcome, MotionOutcome::kFailed);
  EXPECT_THAT(states[2].message, StartsWith("gripper on " + board_->device()));
  EXPECT_THAT(states[2].message, HasSubstr("the port will be reopened at the next command"));
  EXPECT_EQ(states[3].last_outcome, MotionOutcome::kFailed);
  EXPECT_THAT(states[3].message, StartsWith("the link to the gripper was lost; reopening it failed: "));
  EXPECT_LT(Clock::now() - begin, 3s);
}

TEST_F(ArduinoGripperTest, AMissingDeviceIsAConfigurationErrorAtDevice) {
  Harness h("arduino_gripper", "{device: /dev/ttyACM_nonexistent}");
  h.push("command", open_cmd(1), Timestamp(1));
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("node 'node' (arduino_gripper)"));
  EXPECT_THAT(s.message(), HasSubstr("parameter 'device'"));
  EXPECT_THAT(s.message(), HasSubstr("cannot connect to the gripper: serial port /dev/ttyACM_nonexistent: open failed: "
                                     "No such file or directory (errno 2)"));
}

TEST_F(ArduinoGripperTest, ABoardWithoutABannerIsAConfigurationErrorAtDevice) {
  start_board({.send_banner = false});
  Harness h("arduino_gripper", params());
  h.push("command", open_cmd(1), Timestamp(1));
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("node 'node' (arduino_gripper): parameter 'device'"));
  EXPECT_THAT(s.message(),
              HasSubstr("cannot connect to the gripper: gripper on " + board_->device() + ": no banner within 300 ms"));
}

TEST_F(ArduinoGripperTest, LimitsThatMissTheBoardsAreAnErrorAtTheLimits) {
  start_board({.min_deg = 100, .max_deg = 170});
  Harness h("arduino_gripper", params("min_deg: 10, max_deg: 90"));
  h.push("command", open_cmd(1), Timestamp(1));
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("parameter 'min_deg': gripper on " + board_->device() +
                                     ": the configured limits 10..90 deg and the board's limits 100..170 deg do "
                                     "not overlap"));
}

TEST_F(ArduinoGripperTest, BadParametersAreRefusedBeforeTheBoardIsTouched) {
  start_board();
  for (const auto& [extra, expected] : std::vector<std::pair<std::string, std::string>>{
           {"baud: 9601", "9601 is not a standard serial rate"},
           {"open_deg: 175", "open_deg 175 deg is outside min_deg..max_deg 10..170 deg"},
           {"angles_deg: [20, 170]", "the calibration points cover 20..170 deg"},
           {"openings_m: [0, 0.1, 0.2]", "has 3 openings for 2 angles"},
           {"on_stop: drop", "on_stop"},
           {"reply_timeout_s: 0", "reply_timeout_s"}}) {
    SCOPED_TRACE(extra);
    Status s;
    try {
      Harness h("arduino_gripper", params(extra));
      h.push("command", open_cmd(1), Timestamp(1));
      s = h.run();
    } catch (const pipekit::Error& e) {  // refused by the declaration, before configure()
      s = Status::error(e.what());
    }
    ASSERT_TRUE(s.is_error());
    EXPECT_THAT(s.message(), HasSubstr(expected));
  }
  EXPECT_EQ(board_->boots(), 0);  // the port was never opened: opening it would reset a real board
}

TEST_F(ArduinoGripperTest, WaitsForTheServoBeforeReportingDone) {
  start_board();
  Harness h("arduino_gripper",
            "{device: " + board_->device() +
                ", banner_timeout_s: 0.3, reply_timeout_s: 0.1, speed_deg_per_s: 600, settle_s: 0.05}");
  h.push("command", move_cmd(1, 70), Timestamp(1));   // from unknown: the whole range, 160 deg
  h.push("command", move_cmd(2, 130), Timestamp(2));  // 60 deg
  const auto begin = Clock::now();
  ASSERT_EQ(h.run(), Status::ok());
  const auto elapsed = Clock::now() - begin;
  // At least (160 + 60) / 600 s + 2 x 0.05 s of motion; the board acknowledges at once.
  EXPECT_GE(elapsed, 466ms);
  EXPECT_EQ(h.values<GripperState>("state").back().angle_deg, 130);
}

TEST_F(ArduinoGripperTest, OnStopCanOpenTheJaws) {
  start_board();
  run({close_cmd(1)}, "on_stop: open");
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  EXPECT_THAT(board_->received(), ElementsAre("S #1", "C #2", "O #3"));
  EXPECT_EQ(board_->angle(), 170);
}

TEST_F(ArduinoGripperTest, ByDefaultTheJawsStayAsTheyAreWhenTheRunStops) {
  start_board();
  run({close_cmd(1)});
  ASSERT_TRUE(status_.is_ok()) << status_.message();
  EXPECT_THAT(board_->received(), ElementsAre("S #1", "C #2"));
  EXPECT_EQ(board_->angle(), 10);
}

}  // namespace
}  // namespace pipekit::gripper
