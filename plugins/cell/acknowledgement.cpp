#include "acknowledgement.hpp"

#include <cmath>

namespace pipekit::cell {

Quat quat_from_rpy(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

double seconds_between(Timestamp from, Timestamp to) { return static_cast<double>((to - from).count()) * 1e-9; }

std::string Acknowledgement::text() const {
  if (kind != Kind::kRefused) return {};
  return std::string(to_string(outcome)) + " by " + by + ": " + reason;
}

Acknowledgement motion_acknowledgement(const MotionResult* ik, const RobotState* robot, std::uint64_t id) {
  Acknowledgement a;
  if (ik != nullptr && ik->id == id && ik->outcome != MotionOutcome::kDone && ik->outcome != MotionOutcome::kNone) {
    a.kind = Acknowledgement::Kind::kRefused;
    a.outcome = ik->outcome;
    a.by = "the IK";
    a.reason = ik->reason;
    return a;
  }
  if (robot != nullptr && robot->last_id == id) {
    if (robot->last_outcome == MotionOutcome::kDone) {
      a.kind = Acknowledgement::Kind::kDone;
      a.outcome = MotionOutcome::kDone;
    } else if (robot->last_outcome == MotionOutcome::kRejected || robot->last_outcome == MotionOutcome::kFailed) {
      a.kind = Acknowledgement::Kind::kRefused;
      a.outcome = robot->last_outcome;
      a.by = "the robot";
      a.reason = robot->message;
    }
  }
  return a;
}

Acknowledgement gripper_acknowledgement(const GripperState* gripper, std::uint64_t id) {
  Acknowledgement a;
  if (gripper == nullptr || gripper->last_id != id) return a;
  if (gripper->last_outcome == MotionOutcome::kDone) {
    a.kind = Acknowledgement::Kind::kDone;
    a.outcome = MotionOutcome::kDone;
  } else if (gripper->last_outcome == MotionOutcome::kRejected || gripper->last_outcome == MotionOutcome::kFailed) {
    a.kind = Acknowledgement::Kind::kRefused;
    a.outcome = gripper->last_outcome;
    a.by = "the gripper";
    a.reason = gripper->message;
  }
  return a;
}

}  // namespace pipekit::cell
