#pragma once
// What the cell's node tests share: the harness options of a node that reads the robot's, the
// gripper's and the IK's states, times in milliseconds, and the state packets that acknowledge a
// command.
#include <cstdint>
#include <string>
#include <utility>

#include "pipekit/testing/harness.hpp"
#include "pipekit/types/robot.hpp"

namespace pipekit::cell::test {

inline constexpr std::int64_t kMs = 1'000'000;

inline Timestamp at_ms(std::int64_t ms) { return Timestamp(ms * kMs); }

/// The robot, gripper and ik inputs latched: the node sees their last state on every other input.
inline pipekit::testing::HarnessOptions options() {
  pipekit::testing::HarnessOptions o;
  o.latched_inputs = {"robot", "gripper", "ik"};
  return o;
}

/// A connected robot with its motors on (six joints at 0) whose last command `id` ended with `outcome`.
inline RobotState robot_ack(std::uint64_t id, MotionOutcome outcome, std::string message = {}) {
  RobotState s;
  s.joints_rad.assign(6, 0.0);
  s.connected = s.motors_on = true;
  s.last_id = id;
  s.last_outcome = outcome;
  s.message = std::move(message);
  return s;
}

/// A gripper whose last command `id` ended with `outcome`; holding object 7 when `hold` is kHolding.
inline GripperState gripper_ack(std::uint64_t id, MotionOutcome outcome, GripperHold hold = GripperHold::kUnknown,
                                std::string message = {}) {
  GripperState g;
  g.last_id = id;
  g.last_outcome = outcome;
  g.hold = hold;
  g.held_object_id = hold == GripperHold::kHolding ? 7 : -1;
  g.message = std::move(message);
  return g;
}

}  // namespace pipekit::cell::test
