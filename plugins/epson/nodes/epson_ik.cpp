#include "epson_ik.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "pipekit/types/eigen.hpp"

namespace pipekit::epson {
namespace {

/// How far from 1 a target's quaternion norm may be before the pose is refused rather than normalised.
constexpr double kQuatNormTolerance = 1e-3;

}  // namespace

void EpsonIk::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  arm_ = make_arm(cfg, params_.model, params_.safety);
  initial_ = joints_param(cfg, arm_, "initial_joints_deg", params_.initial_joints_deg);
}

Status EpsonIk::process(Context& ctx) {
  const ToolTarget& target = ctx.get(kTarget);
  const auto reject = [&](std::string reason) {
    ctx.emit(kResult, MotionResult{target.id, MotionOutcome::kRejected, std::move(reason)});
    return Status::ok();
  };

  Joints current = initial_;
  const RobotState* state = ctx.try_get(kState);
  if (state != nullptr) {
    if (pending_ && state->last_id == pending_id_) pending_ = false;
    if (state->joints_rad.size() != kJointCount) {
      return reject("invalid input: the robot state has " + std::to_string(state->joints_rad.size()) +
                    " joints, the arm has " + std::to_string(kJointCount));
    }
    for (std::size_t i = 0; i < kJointCount; ++i) current[static_cast<Eigen::Index>(i)] = state->joints_rad[i];
  }
  if (pending_) current = pending_joints_;
  if (!current.allFinite()) return reject("invalid input: the robot state's joints are not finite numbers");

  const Vec3& p = target.X_BT.position_m;
  const Quat& q = target.X_BT.orientation;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(q.w) ||
      !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
    return reject("invalid input: the target pose is not finite");
  }
  const double norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (std::abs(norm - 1.0) > kQuatNormTolerance) {
    return reject("invalid input: the target orientation is not a unit quaternion (norm " + std::to_string(norm) + ")");
  }
  const Eigen::Isometry3d X_BT = to_eigen(target.X_BT);

  const IkStatus status = arm_.kinematics->inverse(X_BT, current, *solutions_);
  if (status != IkStatus::kOk) return reject(to_string(status));

  // Nearest first; the solver's choice (which also avoids the wrist singularity) leads.
  const std::size_t n = solutions_->count;
  std::iota(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(n), std::uint8_t{0});
  const auto& items = solutions_->items;
  const std::size_t best = solutions_->best;
  std::sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(n), [&](std::uint8_t a, std::uint8_t b) {
    if ((a == best) != (b == best)) return a == best;
    if (items[a].near_wrist_singularity != items[b].near_wrist_singularity) return !items[a].near_wrist_singularity;
    return items[a].cost < items[b].cost;
  });
  robot::Verdict first;
  for (std::size_t k = 0; k < n; ++k) {
    const IkSolution& s = items[order_[k]];
    const robot::Verdict v = arm_.checker->check_motion(span_of(current), span_of(s.phi), target.speed_fraction, &X_BT);
    if (v) {
      ctx.emit(kJoints, JointTarget{target.id, to_vector(s.phi), target.speed_fraction, target.label});
      pending_ = true;
      pending_id_ = target.id;
      pending_joints_ = s.phi;
      return Status::ok();
    }
    if (k == 0) first = v;
  }
  std::string reason(first.reason());
  if (n > 1) reason += " (the other " + std::to_string(n - 1) + " IK solutions are refused as well)";
  return reject(std::move(reason));
}

}  // namespace pipekit::epson
