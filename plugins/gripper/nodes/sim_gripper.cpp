#include "sim_gripper.hpp"

#include <string>
#include <utility>

namespace pipekit::gripper {
namespace {

void append(std::string& message, const std::string& sentence) {
  if (sentence.empty()) return;
  if (!message.empty()) message += "; ";
  message += sentence;
}

}  // namespace

void SimGripper::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  setup_ = params_.jaw.setup(cfg, std::nullopt);
  if (params_.initial_deg != -1 && !setup_->allowed.contains(params_.initial_deg)) {
    cfg.fail("initial_deg", "initial_deg " + std::to_string(params_.initial_deg) + " deg is outside min_deg..max_deg " +
                                setup_->allowed.str());
  }
  world_ = cfg.resource(kWorld);
}

Status SimGripper::start(Context& ctx) {
  state_ = GripperState{};
  state_.hold = GripperHold::kEmpty;
  // An object the world already has in the jaws is ours.
  const auto snapshot = world_->snapshot();
  for (const sim::ObjectState& object : snapshot->objects) {
    if (!object.attached) continue;
    state_.hold = GripperHold::kHolding;
    state_.held_object_id = object.id;
    const bool jaws_known = snapshot->jaws.valid && snapshot->jaws.opening_m > 0;
    held_opening_m_ = jaws_known ? snapshot->jaws.opening_m : object.grip_width_m;
    opening_m_ = held_opening_m_;
    break;
  }
  const int initial_deg = params_.initial_deg == -1 ? setup_->open_deg : params_.initial_deg;
  move_jaws(initial_deg);
  state_.angle_deg = initial_deg;
  append(state_.message, "jaws at " + std::to_string(initial_deg) + " deg (" + metres(opening_m_) + "); allowed " +
                             setup_->allowed.str() + ", open " + std::to_string(setup_->open_deg) + " deg (" +
                             metres(setup_->open_opening_m()) + "), close " + std::to_string(setup_->close_deg) +
                             " deg (" + metres(setup_->close_opening_m()) + ")");
  ctx.emit(kState, state_);
  return Status::ok();
}

Status SimGripper::process(Context& ctx) {
  const GripperCommand& command = ctx.get(kCommand);
  state_.last_id = command.id;
  state_.message.clear();
  if (state_.hold == GripperHold::kHolding && !held_width_m()) {
    append(state_.message, "object " + std::to_string(state_.held_object_id) + " is no longer in the jaws");
    state_.hold = GripperHold::kEmpty;
    state_.held_object_id = -1;
  }

  const auto target = resolve_command(command, *setup_);
  if (!target) {
    append(state_.message, target.error().message);
    state_.last_outcome = MotionOutcome::kRejected;
    ctx.emit(kState, state_);
    return Status::ok();
  }
  const JawTarget& t = target.value();
  wait_for_motion(ctx, state_.angle_deg, t.angle_deg);
  switch (t.action) {
    case GripperAction::kOpen:
      opening_m_ = setup_->model.opening_m(t.angle_deg);
      world_->set_jaws(sim::JawState{opening_m_, true});
      release();
      break;
    case GripperAction::kClose:
      close_jaws();
      break;
    case GripperAction::kMoveTo:
      move_jaws(t.angle_deg);
      break;
  }
  state_.angle_deg = t.angle_deg;
  state_.last_outcome = MotionOutcome::kDone;
  ctx.emit(kState, state_);
  return Status::ok();
}

void SimGripper::move_jaws(int angle_deg) {
  const double opening_m = setup_->model.opening_m(angle_deg);
  if (state_.hold == GripperHold::kHolding) {
    const std::optional<double> width_m = held_width_m();
    if (width_m && opening_m <= *width_m) {
      // The fingers stay on the object; the servo just presses harder.
      opening_m_ = *width_m;
      append(state_.message, "still holding object " + std::to_string(state_.held_object_id) + " (" + metres(*width_m) +
                                 " between the fingers)");
      return;
    }
  }
  opening_m_ = opening_m;
  world_->set_jaws(sim::JawState{opening_m_, true});
  if (state_.hold == GripperHold::kHolding) release();
}

void SimGripper::release() {
  const int released = world_->release();
  if (released >= 0) append(state_.message, "released object " + std::to_string(released));
  state_.hold = GripperHold::kEmpty;
  state_.held_object_id = -1;
}

void SimGripper::close_jaws() {
  if (state_.hold == GripperHold::kHolding) {
    append(state_.message, "already holding object " + std::to_string(state_.held_object_id));
    return;
  }
  // The fingers sweep in from where they are now: that opening decides what fits between them.
  const sim::GraspOutcome grasped = world_->grasp(opening_m_);
  if (grasped.object_id < 0) {
    state_.hold = GripperHold::kEmpty;
    state_.held_object_id = -1;
    opening_m_ = setup_->close_opening_m();
    // The world closes the jaws fully on nothing; a close angle short of that leaves them apart.
    if (opening_m_ > 0) world_->set_jaws(sim::JawState{opening_m_, true});
    append(state_.message, grasped.reason.empty() ? std::string("nothing between the jaws") : grasped.reason);
    return;
  }
  state_.hold = GripperHold::kHolding;
  state_.held_object_id = grasped.object_id;
  // Where the fingers stopped: the world's jaws after the grasp, else the object's nominal width.
  const auto snapshot = world_->snapshot();
  held_opening_m_ = setup_->close_opening_m();
  for (const sim::ObjectState& object : snapshot->objects) {
    if (object.id == grasped.object_id) held_opening_m_ = object.grip_width_m;
  }
  if (snapshot->jaws.valid && snapshot->jaws.opening_m > 0) held_opening_m_ = snapshot->jaws.opening_m;
  opening_m_ = held_opening_m_;
  append(state_.message, "holding object " + std::to_string(grasped.object_id) + " (" + metres(held_opening_m_) +
                             " between the fingers)");
}

std::optional<double> SimGripper::held_width_m() const {
  if (state_.held_object_id < 0) return std::nullopt;
  for (const sim::ObjectState& object : world_->snapshot()->objects) {
    if (object.id == state_.held_object_id) return object.attached ? std::optional(held_opening_m_) : std::nullopt;
  }
  return std::nullopt;
}

void SimGripper::wait_for_motion(Context& ctx, double from_deg, int to_deg) const {
  // A deterministic run has a virtual clock: nothing waits for a simulated servo.
  if (params_.time_scale > 0 && !ctx.deterministic())
    wait_unless_stopped(ctx, params_.time_scale * setup_->motion_time_s(from_deg, to_deg));
}

void SimGripper::stop() {
  if (!world_ || !setup_) return;
  switch (setup_->on_stop) {
    case StopAction::kKeep:
      break;
    case StopAction::kOpen:
      opening_m_ = setup_->open_opening_m();
      world_->set_jaws(sim::JawState{opening_m_, true});
      release();
      break;
    case StopAction::kClose:
      close_jaws();
      break;
  }
}

}  // namespace pipekit::gripper
