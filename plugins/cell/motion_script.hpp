#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pipekit/node.hpp"
#include "pipekit/types/robot.hpp"

namespace pipekit::cell {

/// motion_script: drives an arm and a gripper through a fixed list of steps, one at a time, each
/// only after the previous one was acknowledged: a cell's smoke test, a calibration's pose list, a
/// scripted demonstration. The steps go out as ToolTargets (through an IK node), JointTargets or
/// GripperCommands; the robot's and gripper's states (and the IK's rejections) come back on latched
/// inputs, and a tick (camera frames, a counter) makes the script look at them.
///
/// Inputs:
///   tick             any                    wakes the script (its timestamp is the script's clock)
///   robot            pipekit/RobotState     latched; last_id / last_outcome acknowledge motions
///   gripper          pipekit/GripperState   latched, optional; acknowledges gripper steps
///   ik               pipekit/MotionResult   latched, optional; an IK's rejections
/// Outputs:
///   tool_target      pipekit/ToolTarget     for `move_to` steps
///   joint_target     pipekit/JointTarget    for `move_joints_deg` steps
///   gripper_command  pipekit/GripperCommand for `gripper` / `gripper_angle_deg` steps
///   done             pipekit/Bool           once, true, when the last step is acknowledged
/// Params:
///   steps            list   (required)  each a map with one action:
///                                       move_to: {xyz_m: [x, y, z], rpy_deg: [roll, pitch, yaw]}
///                                       move_joints_deg: [j1, ..., j6]
///                                       gripper: open | close
///                                       gripper_angle_deg: a
///                                       wait_s: s
///                                       and optionally speed (0, 1], label, timeout_s
///   speed            float  0.5          default speed fraction of the motions
///   step_timeout_s   float  60 [s]       a step not acknowledged within this (tick time) fails
///   first_id         int    1            command id of the first step; step k uses first_id + k
///   require_hold     bool   false        a `gripper: close` step fails unless the gripper reports
///                                        it holds something (a simulator can tell; a hobby servo cannot)
/// A rejected or failed step is an error of this node (its on_error policy applies) naming the step.
/// Example:
///   script:
///     type: motion_script
///     inputs: {tick: camera.color, robot: robot.state, gripper: gripper.state, ik: ik.result}
///     params:
///       steps:
///         - {move_to: {xyz_m: [0.6, 0.4, 0.40], rpy_deg: [180, 0, 0]}, label: approach}
///         - {gripper: open}
///         - {move_to: {xyz_m: [0.6, 0.4, 0.10], rpy_deg: [180, 0, 0]}, label: grasp, speed: 0.2}
///         - {gripper: close}
class MotionScript final : public Node {
 public:
  struct Params {
    Value steps;
    double speed = 0.5;
    double step_timeout_s = 60.0;
    std::int64_t first_id = 1;
    bool require_hold = false;
    void visit(ParamVisitor& v) {
      v.field("steps", steps, "the steps, in order: each a map with one action (see --describe)").required();
      v.field("speed", speed, "default speed fraction of the motions").min(1e-3).max(1.0);
      v.field("step_timeout_s", step_timeout_s, "a step not acknowledged within this fails").unit("s").min(0.001);
      v.field("first_id", first_id, "command id of the first step; step k uses first_id + k").min(1);
      v.field("require_hold", require_hold, "a close step fails unless the gripper reports it holds something");
    }
  };

  enum class Action : std::uint8_t { kMoveTo, kMoveJoints, kGripper, kWait };
  struct Step {
    Action action = Action::kWait;
    std::string text;  ///< "step 3 (grasp: move_to)"
    ToolTarget tool;
    JointTarget joints;
    GripperCommand gripper;
    double wait_s = 0.0;
    double timeout_s = 0.0;
  };

  static constexpr auto kTick = Input<AnyPayload>{"tick", "wakes the script"};
  static constexpr auto kRobot = Input<RobotState>{"robot", "the robot's state (acknowledges motions)"}.latched();
  static constexpr auto kGripper =
      Input<GripperState>{"gripper", "the gripper's state (acknowledges gripper steps)"}.latched().optional();
  static constexpr auto kIk = Input<MotionResult>{"ik", "an IK node's rejections"}.latched().optional();
  static constexpr auto kToolTarget = Output<ToolTarget>{"tool_target", "move_to steps"};
  static constexpr auto kJointTarget = Output<JointTarget>{"joint_target", "move_joints_deg steps"};
  static constexpr auto kGripperCommand = Output<GripperCommand>{"gripper_command", "gripper steps"};
  static constexpr auto kDone = Output<bool>{"done", "true, once, when the last step is acknowledged"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Runs a fixed list of arm and gripper steps, each after the last was acknowledged")
        .input(kTick)
        .input(kRobot)
        .input(kGripper)
        .input(kIk)
        .output(kToolTarget)
        .output(kJointTarget)
        .output(kGripperCommand)
        .output(kDone);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

  /// The steps as parsed (for tests and --describe-like listings).
  [[nodiscard]] const std::vector<Step>& steps() const { return steps_; }

 private:
  Status issue(Context& ctx, std::size_t k);
  /// Ok while waiting, ok + advance when acknowledged, error when refused or failed.
  Status check(Context& ctx, bool& acknowledged);

  Params params_;
  std::vector<Step> steps_;
  std::size_t next_ = 0;       // index of the step in flight (or the next to issue)
  bool in_flight_ = false;
  bool finished_ = false;
  Timestamp issued_at_;
};

}  // namespace pipekit::cell
