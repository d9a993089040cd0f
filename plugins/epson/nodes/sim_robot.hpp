#pragma once

#include <array>
#include <memory>
#include <vector>

#include "arm_setup.hpp"
#include "pipekit/node.hpp"
#include "pipekit/sim/world.hpp"
#include "pipekit/types/robot.hpp"

namespace pipekit::epson {

/// sim_robot: the Epson arm simulated in the shared world, with the ports and state semantics of
/// epson_rc_driver, so that one replaces the other by its `type:`.
///
/// Every joint target passes the motion safety check first; a refused one moves nothing (the world is
/// not touched) and is reported in the state (last_outcome kRejected, message = the reason). An
/// accepted one is a synchronised point-to-point move (every joint arrives together, the slowest at
/// its rated speed x speed_fraction, ramps of ramp_s; see ptp_profile.hpp): the world's arm is set
/// along the path in steps in which the tool moves at most world_step_m, so the world sees the sweep
/// (and knocks over what the gripper passes through). time_scale 0 does not wait; 1 sleeps for the
/// motion's duration, as the real arm takes, except in a --deterministic run, which never sleeps.
///
/// Inputs:
///   target  pipekit/JointTarget  joint targets (triggering)
///   poll    any                  optional: every packet emits the current state
/// Outputs:
///   state   pipekit/RobotState   in start(), after every target (at the end of the motion), per poll
/// Resources:
///   world   pipekit/sim/World    the simulated cell
/// Params:
///   robot, tool_xyz_m, tool_rpy_deg          the robot model (as epson_ik)
///   initial_joints_deg  [deg]  [0, 0, 0, 0, -90, 0]  where the arm starts (home)
///   time_scale          -      0      0: no waiting; 1: real time; 2: twice as slow
///   ramp_s              [s]    0.2    acceleration time to full speed
///   world_step_m        [m]    0.005  most tool travel between two set_arm calls
///   safety check parameters as epson_ik (docs/epson-nodes.md)
/// Example:
///   robot:
///     type: sim_robot
///     resources: {world: world}
///     inputs: {target: ik.joints}
class SimRobot final : public Node {
 public:
  struct Params {
    ModelParams model;
    std::vector<double> initial_joints_deg = home_joints_deg();
    double time_scale = 0.0;
    double ramp_s = 0.2;
    double world_step_m = 0.005;
    SafetyParams safety;
    void visit(ParamVisitor& v) {
      model.visit(v);
      v.field("initial_joints_deg", initial_joints_deg, "where the arm starts (home)").unit("deg");
      v.field("time_scale", time_scale, "0: no waiting; 1: motions take real time; 2: twice as long").range(0, 100);
      v.field("ramp_s", ramp_s, "time to accelerate to full speed (and to brake)").unit("s").range(0.001, 10);
      v.field("world_step_m", world_step_m, "most tool travel between two updates of the world's arm")
          .unit("m")
          .range(0.0005, 0.05);
      safety.visit(v);
    }
  };
  static constexpr auto kTarget = Input<JointTarget>{"target", "joint targets to move to"};
  static constexpr auto kPoll = Input<AnyPayload>{"poll", "any packet: emit the current state"}.optional();
  static constexpr auto kStateOut = Output<RobotState>{"state", "the arm's state"};
  static constexpr auto kWorld = ResourceSlot<sim::World>{"world", "the simulated cell"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("The Epson arm simulated in the shared world")
        .input(kTarget)
        .input(kPoll)
        .output(kStateOut)
        .resource(kWorld)
        .wake_on_any()
        .blocks();
  }
  void configure(Config& cfg) override;
  Status start(Context& ctx) override;
  Status process(Context& ctx) override;

 private:
  [[nodiscard]] RobotState state() const;
  void set_world_arm(const Joints& q);
  /// Moves along the checked path; false if the run stopped on the way (q_ is where it stopped).
  bool move(Context& ctx, const Joints& to, double speed_fraction);
  void emit_state(Context& ctx, RobotState s);

  Params params_;
  Arm arm_;
  std::shared_ptr<sim::World> world_;
  std::array<double, kJointCount> speeds_rad_s_{};
  Joints q_ = Joints::Zero();
  std::uint64_t last_id_ = 0;
  MotionOutcome last_outcome_ = MotionOutcome::kNone;
  std::string message_;
};

}  // namespace pipekit::epson
