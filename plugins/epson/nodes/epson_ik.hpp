#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "arm_setup.hpp"
#include "pipekit/node.hpp"
#include "pipekit/types/robot.hpp"

namespace pipekit::epson {

/// epson_ik: turns tool poses into joint targets for the Epson arm: closed-form IK (every branch, each
/// joint also tried at +-360 deg, joint limits), the solution nearest the current joints, checked by the
/// motion safety check; if the nearest fails it, the next nearest that passes is taken.
///
/// The current joints are the latched robot state's; before any state arrives, initial_joints_deg; and
/// while a target this node emitted has not yet been reported in a state (state.last_id), that
/// target's joints, since the robot will be there before it takes the next one.
///
/// Inputs:
///   target   pipekit/ToolTarget   tool poses to reach (triggering)
///   state    pipekit/RobotState   the robot's state (latched, optional): the current joints
/// Outputs:
///   joints   pipekit/JointTarget  the solution, with the target's id, speed_fraction and label
///   result   pipekit/MotionResult only for a target that cannot be reached: kRejected and the reason
///                                 ("out of reach", "outside joint limits", "invalid input: ...", or the
///                                 safety check's sentence)
/// Params:
///   robot               path     shipped C4-A901S  robot model YAML, relative to the pipeline file
///   tool_xyz_m          [m]      model's   tool point in the flange frame, overrides the model's
///   tool_rpy_deg        [deg]    model's   tool orientation in the flange frame
///   initial_joints_deg  [deg]    [0, 0, 0, 0, -90, 0]  the joints before any state arrives (home)
///   workspace_min_m, workspace_max_m, table_z_m, min_tool_height_m, min_flange_height_m,
///   min_speed_fraction, max_speed_fraction, path_step_m: the safety check (docs/epson-nodes.md)
/// Example:
///   ik:
///     type: epson_ik
///     params: {robot: ../configs/robots/epson_c4_a901s.yaml, workspace_max_m: [0.9, 0.9, 1.2]}
///     inputs: {target: sequencer.tool_target, state: {from: robot.state, latched: true}}
class EpsonIk final : public Node {
 public:
  struct Params {
    ModelParams model;
    std::vector<double> initial_joints_deg = home_joints_deg();
    SafetyParams safety;
    void visit(ParamVisitor& v) {
      model.visit(v);
      v.field("initial_joints_deg", initial_joints_deg, "current joints until a robot state arrives (home)")
          .unit("deg");
      safety.visit(v);
    }
  };
  static constexpr auto kTarget = Input<ToolTarget>{"target", "tool poses to reach"};
  static constexpr auto kState = Input<RobotState>{"state", "the robot's state: the current joints"}.optional().latched();
  static constexpr auto kJoints = Output<JointTarget>{"joints", "joint targets, same id, speed and label"};
  static constexpr auto kResult = Output<MotionResult>{"result", "kRejected with the reason, for unreachable targets"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Closed-form IK of the Epson arm, nearest safe solution")
        .input(kTarget)
        .input(kState)
        .output(kJoints)
        .output(kResult);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

 private:
  Params params_;
  Arm arm_;
  Joints initial_ = Joints::Zero();
  std::unique_ptr<IkSolutions> solutions_ = std::make_unique<IkSolutions>();  // ~6 KB, reused
  std::array<std::uint8_t, kMaxIkSolutions> order_{};
  bool pending_ = false;        ///< a target was emitted that no state has reported yet
  std::uint64_t pending_id_ = 0;
  Joints pending_joints_ = Joints::Zero();
};

}  // namespace pipekit::epson
