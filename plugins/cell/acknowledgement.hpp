#pragma once
// What the cell's sequencers (motion_script, pick_sequencer) share: how a command's acknowledgement is
// read from the latched IK result, robot state and gripper state, and the tool-orientation convention.
// Internal to the plugin.

#include <cstdint>
#include <string>

#include "pipekit/time.hpp"
#include "pipekit/types/geometry.hpp"
#include "pipekit/types/robot.hpp"

namespace pipekit::cell {

/// R = Rz(yaw) Ry(pitch) Rx(roll) [rad], the convention of the robot's tool pose (the paper's R = Rz Ry Rx).
[[nodiscard]] Quat quat_from_rpy(double roll, double pitch, double yaw);

/// Seconds from `from` to `to` on the stream clock.
[[nodiscard]] double seconds_between(Timestamp from, Timestamp to);

/// Where a command stands, as the latched states tell.
struct Acknowledgement {
  enum class Kind : std::uint8_t {
    kPending,  ///< nothing about this command yet
    kDone,     ///< carried out
    kRefused,  ///< rejected or failed: `outcome`, `by` and `reason` say how
  };
  Kind kind = Kind::kPending;
  MotionOutcome outcome = MotionOutcome::kNone;  ///< kRejected or kFailed when refused
  const char* by = "";                           ///< "the IK", "the robot", "the gripper"
  std::string reason;                            ///< the refusing node's message
  /// "rejected by the IK: out of reach" (empty unless refused).
  [[nodiscard]] std::string text() const;
};

/// A motion with command id `id` (a ToolTarget through an IK node when `ik` is given, or a JointTarget):
/// done when the robot's last_id is `id` with kDone; refused when the IK rejected it or the robot
/// rejected or failed it. States of other ids are ignored.
[[nodiscard]] Acknowledgement motion_acknowledgement(const MotionResult* ik, const RobotState* robot, std::uint64_t id);

/// A gripper command with id `id`: done, refused (rejected or failed by the gripper) or pending.
[[nodiscard]] Acknowledgement gripper_acknowledgement(const GripperState* gripper, std::uint64_t id);

}  // namespace pipekit::cell
