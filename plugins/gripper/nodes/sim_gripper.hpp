#pragma once

#include <memory>
#include <optional>

#include "jaw_setup.hpp"
#include "pipekit/node.hpp"
#include "pipekit/sim/world.hpp"
#include "pipekit/types/robot.hpp"

namespace pipekit::gripper {

/// sim_gripper: the servo gripper in the simulated cell: the ports, parameters, limits and
/// angle-opening model of arduino_gripper, acting on the shared world instead of a serial line.
///
/// open sets the jaws to the open angle's opening and releases the held object where it is (it
/// settles on the table, in the bin, or falls out of play); close grasps with the current opening:
/// an object whose grasp region holds the tool point and whose grip width fits is attached to the
/// tool (hold: holding, held_object_id), else the state says empty with the world's reason;
/// move_to sets the jaws to the angle's opening, and releases a held object once the fingers open
/// wider than it. Only close grasps. A motion takes as long as the servo would (speed_deg_per_s,
/// settle_s) times time_scale; 0 is instant. The jaws start at initial_deg. An angle outside
/// min_deg..max_deg is refused and nothing moves.
///
/// Inputs:
///   command          pipekit/GripperCommand  open, close, or move_to an angle
/// Outputs:
///   state            pipekit/GripperState    one at start, then one per command: last_id, outcome
///                                            (done, rejected), angle, hold, held_object_id, message
/// Resources:
///   world            pipekit/sim/World       the simulated cell (sim_world)
/// Params:
///   time_scale       float   1.0           motion time factor: 1 = as long as the servo, 0 = instant
///   initial_deg      int     -1 [deg]      the jaws' angle at start; -1: the open angle
///   min_deg .. on_stop                      as arduino_gripper: limits, open_deg/close_deg,
///                                           angles_deg/openings_m (default 10..170 deg -> 0..0.10 m),
///                                           speed_deg_per_s, settle_s, on_stop
/// Example:
///   gripper:
///     type: sim_gripper
///     params: {time_scale: 0}
///     resources: {world: world}
///     inputs: {command: sequencer.grip}
class SimGripper final : public Node {
 public:
  struct Params {
    double time_scale = 1.0;
    int initial_deg = -1;
    JawParams jaw;
    void visit(ParamVisitor& v) {
      v.field("time_scale", time_scale, "how long a motion takes, as a fraction of the real servo's time; 0 = instant")
          .range(0, 100);
      v.field("initial_deg", initial_deg, "the jaws' angle at start; -1: the open angle").unit("deg").range(-1, 180);
      jaw.visit(v);
    }
  };
  static constexpr auto kCommand = Input<GripperCommand>{"command", "open, close, or move_to a servo angle"};
  static constexpr auto kState = Output<GripperState>{"state", "the gripper after start and after every command"};
  static constexpr auto kWorld = ResourceSlot<sim::World>{"world", "the simulated cell the jaws act on"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("The servo gripper in the simulated cell")
        .input(kCommand)
        .output(kState)
        .resource(kWorld)
        .blocks();
  }
  void configure(Config& cfg) override;
  Status start(Context& ctx) override;
  Status process(Context& ctx) override;
  void stop() override;

 private:
  /// Moves the jaws to an angle, without grasping; a held object falls once the fingers are wider
  /// than it. Appends what happened to state_.message.
  void move_jaws(int angle_deg);
  /// Lets go of the held object (if any).
  void release();
  void close_jaws();
  /// The opening the held object keeps the fingers at, or nothing when the world no longer has it
  /// attached.
  std::optional<double> held_width_m() const;
  void wait_for_motion(Context& ctx, double from_deg, int to_deg) const;

  Params params_;
  std::optional<JawSetup> setup_;
  std::shared_ptr<sim::World> world_;
  GripperState state_;
  double opening_m_ = 0.0;       ///< between the fingers now (a held object's width while holding)
  double held_opening_m_ = 0.0;  ///< where the fingers stopped on the held object
};

}  // namespace pipekit::gripper
