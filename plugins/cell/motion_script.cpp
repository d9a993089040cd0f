#include "motion_script.hpp"

#include <cmath>
#include <numbers>
#include <string_view>

#include "acknowledgement.hpp"
#include "pipekit/error.hpp"

namespace pipekit::cell {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

[[noreturn]] void step_error(const Value& at, std::size_t k, const std::string& message) {
  throw ConfigError(at.where(), "parameter 'steps': step " + std::to_string(k + 1) + ": " + message);
}

std::vector<double> numbers(const Value& v, std::size_t k, std::string_view key, std::size_t count) {
  if (!v.is_list() || v.as_list().size() != count)
    step_error(v, k, "'" + std::string(key) + "' must be a list of " + std::to_string(count) + " numbers, got " + v.to_string());
  std::vector<double> out;
  for (const Value& e : v.as_list()) {
    if (!e.is_number() || !std::isfinite(e.as_double()))
      step_error(e, k, "'" + std::string(key) + "' must hold finite numbers, got " + e.to_string());
    out.push_back(e.as_double());
  }
  return out;
}

const char* action_name(MotionScript::Action a) {
  switch (a) {
    case MotionScript::Action::kMoveTo: return "move_to";
    case MotionScript::Action::kMoveJoints: return "move_joints_deg";
    case MotionScript::Action::kGripper: return "gripper";
    case MotionScript::Action::kWait: return "wait_s";
  }
  return "?";
}

}  // namespace

void MotionScript::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  const Value& list = params_.steps;
  if (!list.is_list()) cfg.fail("steps", "must be a list of steps, got " + list.to_string());
  if (list.as_list().empty()) cfg.fail("steps", "is empty: give at least one step");
  static constexpr std::string_view kActions[] = {"move_to", "move_joints_deg", "gripper", "gripper_angle_deg", "wait_s"};
  static constexpr std::string_view kOptions[] = {"speed", "label", "timeout_s"};
  const auto& items = list.as_list();
  for (std::size_t k = 0; k < items.size(); ++k) {
    const Value& s = items[k];
    if (!s.is_map()) step_error(s, k, "must be a map with one action (move_to, move_joints_deg, gripper, gripper_angle_deg, wait_s)");
    Step step;
    const auto id = static_cast<std::uint64_t>(params_.first_id) + k;
    double speed = params_.speed;
    std::string label;
    step.timeout_s = params_.step_timeout_s;
    int actions = 0;
    for (const auto& [key, value] : s.as_map()) {
      bool known = false;
      for (std::string_view a : kActions) known = known || key == a;
      for (std::string_view o : kOptions) known = known || key == o;
      if (!known)
        step_error(value, k, "unknown key '" + key +
                                 "' (actions: move_to, move_joints_deg, gripper, gripper_angle_deg, wait_s; options: "
                                 "speed, label, timeout_s)");
      if (key == "speed") {
        if (!value.is_number() || !(value.as_double() > 0.0 && value.as_double() <= 1.0))
          step_error(value, k, "speed must be a number in (0, 1], got " + value.to_string());
        speed = value.as_double();
      } else if (key == "label") {
        label = value.is_string() ? value.as_string() : value.to_string();
      } else if (key == "timeout_s") {
        if (!value.is_number() || !(value.as_double() > 0.0))
          step_error(value, k, "timeout_s must be a number > 0, got " + value.to_string());
        step.timeout_s = value.as_double();
      } else {
        ++actions;
        if (key == "move_to") {
          if (!value.is_map()) step_error(value, k, "move_to must be a map {xyz_m: [x, y, z], rpy_deg: [r, p, y]}");
          const Value* xyz = value.find("xyz_m");
          const Value* rpy = value.find("rpy_deg");
          if (xyz == nullptr || rpy == nullptr) step_error(value, k, "move_to needs both xyz_m and rpy_deg");
          for (const auto& [mk, mv] : value.as_map())
            if (mk != "xyz_m" && mk != "rpy_deg") step_error(mv, k, "move_to has an unknown key '" + mk + "' (xyz_m, rpy_deg)");
          const auto p = numbers(*xyz, k, "xyz_m", 3);
          const auto r = numbers(*rpy, k, "rpy_deg", 3);
          step.action = Action::kMoveTo;
          step.tool.X_BT.position_m = {p[0], p[1], p[2]};
          step.tool.X_BT.orientation = quat_from_rpy(r[0] * kDegToRad, r[1] * kDegToRad, r[2] * kDegToRad);
        } else if (key == "move_joints_deg") {
          if (!value.is_list() || value.as_list().empty())
            step_error(value, k, "move_joints_deg must be a list of joint angles in degrees");
          step.action = Action::kMoveJoints;
          for (double d : numbers(value, k, "move_joints_deg", value.as_list().size()))
            step.joints.joints_rad.push_back(d * kDegToRad);
        } else if (key == "gripper") {
          if (!value.is_string() || (value.as_string() != "open" && value.as_string() != "close"))
            step_error(value, k, "gripper must be 'open' or 'close', got " + value.to_string());
          step.action = Action::kGripper;
          step.gripper.action = value.as_string() == "open" ? GripperAction::kOpen : GripperAction::kClose;
        } else if (key == "gripper_angle_deg") {
          if (!value.is_number() || !std::isfinite(value.as_double()))
            step_error(value, k, "gripper_angle_deg must be a number, got " + value.to_string());
          step.action = Action::kGripper;
          step.gripper.action = GripperAction::kMoveTo;
          step.gripper.angle_deg = value.as_double();
        } else {  // wait_s
          if (!value.is_number() || !(value.as_double() >= 0.0))
            step_error(value, k, "wait_s must be a number >= 0, got " + value.to_string());
          step.action = Action::kWait;
          step.wait_s = value.as_double();
        }
      }
    }
    if (actions != 1)
      step_error(s, k, actions == 0 ? std::string("has no action (move_to, move_joints_deg, gripper, gripper_angle_deg, wait_s)")
                                    : std::string("has more than one action; give one per step"));
    step.tool.id = step.joints.id = step.gripper.id = id;
    step.tool.speed_fraction = step.joints.speed_fraction = speed;
    step.tool.label = step.joints.label = label;
    step.text = "step " + std::to_string(k + 1) + " (" + (label.empty() ? "" : label + ": ") + action_name(step.action) + ")";
    steps_.push_back(std::move(step));
  }
}

Status MotionScript::issue(Context& ctx, std::size_t k) {
  const Step& s = steps_[k];
  in_flight_ = true;
  issued_at_ = ctx.timestamp();
  switch (s.action) {
    case Action::kMoveTo: ctx.emit(kToolTarget, s.tool); break;
    case Action::kMoveJoints: ctx.emit(kJointTarget, s.joints); break;
    case Action::kGripper: ctx.emit(kGripperCommand, s.gripper); break;
    case Action::kWait: break;
  }
  ctx.log(LogLevel::kInfo, s.text + " started");
  return Status::ok();
}

Status MotionScript::check(Context& ctx, bool& acknowledged) {
  acknowledged = false;
  const Step& s = steps_[next_];
  const double elapsed_s = seconds_between(issued_at_, ctx.timestamp());
  const std::uint64_t id = s.tool.id;
  Acknowledgement ack;
  switch (s.action) {
    case Action::kWait:
      acknowledged = elapsed_s >= s.wait_s;
      return Status::ok();
    case Action::kMoveTo:
    case Action::kMoveJoints:
      ack = motion_acknowledgement(s.action == Action::kMoveTo ? ctx.try_get(kIk) : nullptr, ctx.try_get(kRobot), id);
      break;
    case Action::kGripper: {
      const GripperState* g = ctx.try_get(kGripper);
      ack = gripper_acknowledgement(g, id);
      if (ack.kind == Acknowledgement::Kind::kDone && params_.require_hold && s.gripper.action == GripperAction::kClose &&
          g->hold != GripperHold::kHolding)
        return Status::error(s.text + ": the gripper closed on nothing" + (g->message.empty() ? "" : ": " + g->message));
      break;
    }
  }
  if (ack.kind == Acknowledgement::Kind::kDone) {
    acknowledged = true;
    return Status::ok();
  }
  if (ack.kind == Acknowledgement::Kind::kRefused) return Status::error(s.text + ": " + ack.text());
  if (elapsed_s > s.timeout_s)
    return Status::error(s.text + ": not acknowledged within " + std::to_string(s.timeout_s) + " s");
  return Status::ok();
}

Status MotionScript::process(Context& ctx) {
  if (finished_) return Status::ok();
  // Several steps may complete within one tick (a wait of 0, a simulator that acknowledges at once);
  // each is checked against the states that woke this tick.
  for (;;) {
    if (!in_flight_) return issue(ctx, next_);
    bool acknowledged = false;
    if (Status st = check(ctx, acknowledged); !st.is_ok()) {
      in_flight_ = false;
      finished_ = true;
      return st;
    }
    if (!acknowledged) return Status::ok();
    ctx.log(LogLevel::kInfo, steps_[next_].text + " done");
    in_flight_ = false;
    if (++next_ == steps_.size()) {
      finished_ = true;
      ctx.emit(kDone, true);
      return Status::ok();
    }
    // The next motion waits for the next tick: its acknowledgement cannot be in this tick's states.
    if (steps_[next_].action != Action::kWait) return issue(ctx, next_);
  }
}

}  // namespace pipekit::cell
