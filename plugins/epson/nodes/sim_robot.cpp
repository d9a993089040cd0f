#include "sim_robot.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include "ptp_profile.hpp"
#include "pipekit/types/eigen.hpp"

namespace pipekit::epson {

void SimRobot::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  arm_ = make_arm(cfg, params_.model, params_.safety);
  q_ = joints_param(cfg, arm_, "initial_joints_deg", params_.initial_joints_deg);
  world_ = cfg.resource(kWorld);
  for (std::size_t i = 0; i < kJointCount; ++i) speeds_rad_s_[i] = arm_.model.joints[i].max_speed_rad_s;
}

RobotState SimRobot::state() const {
  RobotState s = make_state(arm_, q_);
  s.connected = true;
  s.motors_on = true;
  s.moving = false;
  s.last_id = last_id_;
  s.last_outcome = last_outcome_;
  s.message = message_;
  return s;
}

void SimRobot::set_world_arm(const Joints& q) {
  sim::ArmState a;
  a.joints_rad = to_vector(q);
  const Eigen::Isometry3d X_BF = arm_.kinematics->forward_flange(q);
  a.X_B_flange = to_pose(X_BF);
  a.X_BT = to_pose(X_BF * arm_.model.tool_transform());
  a.valid = true;
  world_->set_arm(a);
}

void SimRobot::emit_state(Context& ctx, RobotState s) {
  ctx.emit(kStateOut, std::move(s), std::max(ctx.timestamp(), ctx.now()));
}

Status SimRobot::start(Context& ctx) {
  set_world_arm(q_);
  emit_state(ctx, state());
  return Status::ok();
}

bool SimRobot::move(Context& ctx, const Joints& to, double speed_fraction) {
  const Joints from = q_;
  const PtpProfile profile =
      plan_ptp(span_of(from), span_of(to), speeds_rad_s_, speed_fraction, params_.ramp_s);
  // The tool moves at most lever-weighted joint travel x (s(t1) - s(t0)); s grows at most at
  // peak_rate, so equal time steps of this many keep every step within world_step_m.
  double travel_m = 0.0;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    travel_m += std::abs(to[k] - from[k]) * arm_.checker->limits().joints[i].lever_m;
  }
  const double steps_needed = travel_m * profile.peak_rate() * profile.duration_s / params_.world_step_m;
  const auto steps = static_cast<std::size_t>(std::clamp(std::ceil(steps_needed), 1.0, 1e6));
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 1; k <= steps; ++k) {
    const double t = profile.duration_s * static_cast<double>(k) / static_cast<double>(steps);
    if (params_.time_scale > 0.0 && !ctx.deterministic()) {
      if (ctx.stop_requested()) return false;
      std::this_thread::sleep_until(t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(t * params_.time_scale)));
    }
    const double s = k == steps ? 1.0 : profile.s_at(t);
    q_ = k == steps ? to : Joints(from + (to - from) * s);
    set_world_arm(q_);
  }
  return true;
}

Status SimRobot::process(Context& ctx) {
  const JointTarget* target = ctx.try_get(kTarget);
  if (target != nullptr) {
    last_id_ = target->id;
    const robot::Verdict v =
        arm_.checker->check_motion(span_of(q_), target->joints_rad, target->speed_fraction, nullptr);
    if (!v) {
      last_outcome_ = MotionOutcome::kRejected;
      message_ = std::string(v.reason());
      ctx.log(LogLevel::kWarning, "target " + std::to_string(target->id) + " rejected: " + message_);
    } else {
      Joints to;
      for (std::size_t i = 0; i < kJointCount; ++i) to[static_cast<Eigen::Index>(i)] = target->joints_rad[i];
      if (move(ctx, to, target->speed_fraction)) {
        last_outcome_ = MotionOutcome::kDone;
        message_.clear();
      } else {
        last_outcome_ = MotionOutcome::kFailed;
        message_ = "the run stopped during the motion; the arm stopped at " + format_joints_deg(q_);
        ctx.log(LogLevel::kWarning, "target " + std::to_string(target->id) + ": " + message_);
      }
    }
    emit_state(ctx, state());
    return Status::ok();
  }
  // A poll (the target is absent only when the poll woke the node).
  emit_state(ctx, state());
  return Status::ok();
}

}  // namespace pipekit::epson
