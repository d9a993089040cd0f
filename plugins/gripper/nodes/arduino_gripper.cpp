#include "arduino_gripper.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace pipekit::gripper {
namespace {

std::chrono::milliseconds to_ms(double seconds) {
  return std::chrono::milliseconds(std::max<long long>(1, std::llround(std::ceil(seconds * 1000.0))));
}

AngleRange board_range(const GripperClient& client) { return {client.board().min_deg, client.board().max_deg}; }

void append(std::string& message, const std::string& sentence) {
  if (sentence.empty()) return;
  if (!message.empty()) message += "; ";
  message += sentence;
}

}  // namespace

void ArduinoGripper::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  // Everything that does not need the board is checked first: a bad parameter must not reset it.
  (void)params_.jaw.setup(cfg, std::nullopt);
  if (params_.device.empty()) cfg.fail("device", "is empty; name the board's serial device, e.g. /dev/ttyACM0");
  if (!baud_to_speed(params_.baud)) {
    cfg.fail("baud",
             std::to_string(params_.baud) +
                 " is not a standard serial rate (1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, 230400)");
  }
  config_.serial.device = params_.device;
  config_.serial.baud = params_.baud;
  config_.min_deg = params_.jaw.min_deg;
  config_.max_deg = params_.jaw.max_deg;
  config_.banner_timeout = to_ms(params_.banner_timeout_s);
  config_.reply_timeout = to_ms(params_.reply_timeout_s);
  config_.retries = params_.retries;
  config_.checksum = params_.checksum;

  auto client = GripperClient::connect(config_);
  if (!client) {
    const Error& e = client.error();
    // Limits that do not overlap the board's are the limits' fault; anything else is the device's.
    if (e.code == Errc::kInvalidArgument) cfg.fail("min_deg", e.message);
    cfg.fail("device", "cannot connect to the gripper: " + e.message);
  }
  client_.emplace(std::move(client).value());
  setup_ = params_.jaw.setup(cfg, board_range(*client_));
  resets_seen_ = client_->counters().board_resets;
}

Status ArduinoGripper::start(Context& ctx) {
  state_ = GripperState{};
  state_.hold = GripperHold::kUnknown;
  auto angle = client_->status();
  if (!angle) return Status::error("status query at start failed: " + angle.error().message);
  state_.angle_deg = angle.value();
  const JawSetup& s = *setup_;
  state_.message = "connected: \"" + client_->board().banner + "\"; allowed " + s.allowed.str() + ", open " +
                   std::to_string(s.open_deg) + " deg (" + metres(s.open_opening_m()) + "), close " +
                   std::to_string(s.close_deg) + " deg (" + metres(s.close_opening_m()) + ")";
  if (angle.value() < 0) append(state_.message, "the servo has not been driven since the board's boot");
  append(state_.message, resets_note(false));
  ctx.emit(kState, state_);
  return Status::ok();
}

Status ArduinoGripper::process(Context& ctx) {
  const GripperCommand& command = ctx.get(kCommand);
  state_.last_id = command.id;
  state_.message.clear();
  const auto emit = [&](MotionOutcome outcome) {
    state_.last_outcome = outcome;
    append(state_.message, std::exchange(link_note_, {}));
    ctx.emit(kState, state_);
    return Status::ok();
  };

  auto target = resolve_command(command, *setup_);
  if (target && !client_) {
    if (auto reopened = reconnect(); !reopened) {
      state_.message = reopened.error().message;
      return emit(MotionOutcome::kFailed);
    }
    target = resolve_command(command, *setup_);  // the board's limits may have changed
  }
  if (!target) {
    state_.message = "gripper on " + params_.device + ": " + target.error().message;
    return emit(MotionOutcome::kRejected);
  }

  const double from_deg = state_.angle_deg;
  Result<int> acked = send(target.value());
  if (!acked && acked.error().code == Errc::kTimeout && client_ && client_->counters().board_resets != resets_seen_) {
    // Every attempt went to a booting board; its banner has come since, so it listens now.
    acked = send(target.value());
  }
  if (!acked) {
    state_.message = acked.error().message;
    const std::string resets = client_ ? resets_note(false) : std::string();
    if (!resets.empty()) state_.angle_deg = -1;  // the board forgot its angle and let go of the servo
    append(state_.message, resets);
    return emit(acked.error().code == Errc::kOutOfRange ? MotionOutcome::kRejected : MotionOutcome::kFailed);
  }
  state_.angle_deg = acked.value();
  const std::string resets = resets_note(true);
  append(state_.message, resets);
  // The board acknowledges when it sets the pulse width, not when the horn arrives. After a reboot the
  // unpowered horn may be anywhere.
  if (params_.wait_for_motion) {
    wait_unless_stopped(ctx, setup_->motion_time_s(resets.empty() ? from_deg : -1.0, acked.value()));
  }
  return emit(MotionOutcome::kDone);
}

Result<int> ArduinoGripper::send(const JawTarget& target) {
  Result<int> acked = target.board_command
                          ? (target.action == GripperAction::kOpen ? client_->open_jaws() : client_->close_jaws())
                          : client_->move_to(target.angle_deg);
  if (!acked && (acked.error().code == Errc::kDisconnected || acked.error().code == Errc::kIoError)) {
    Error error = std::move(acked).error();
    error.message += "; the port will be reopened at the next command";
    client_.reset();
    return error;
  }
  return acked;
}

Result<Done> ArduinoGripper::reconnect() {
  auto client = GripperClient::connect(config_);
  if (!client) {
    Error error = std::move(client).error();
    error.message = "the link to the gripper was lost; reopening it failed: " + error.message;
    return error;
  }
  std::optional<JawSetup> setup;
  if (auto problem = params_.jaw.resolve(board_range(client.value()), &setup)) {
    return Error{Errc::kInvalidArgument, "gripper on " + params_.device +
                                             ": after reopening the port: " + problem->param + ": " + problem->message};
  }
  client_.emplace(std::move(client).value());
  setup_ = std::move(setup);
  resets_seen_ = client_->counters().board_resets;
  state_.angle_deg = -1;  // opening the port reset the board
  link_note_ = "the port was reopened and the board reset (\"" + client_->board().banner + "\")";
  return Done{};
}

std::string ArduinoGripper::resets_note(bool moved) {
  const int resets = client_->counters().board_resets;
  if (resets == resets_seen_) return {};
  const int new_resets = resets - std::exchange(resets_seen_, resets);
  const std::string rebooted = "the board rebooted" +
                               (new_resets > 1 ? " " + std::to_string(new_resets) + " times" : std::string()) +
                               " (its banner came again)";
  // A rebooted board has forgotten its angle and leaves the servo unpowered until it is commanded.
  if (moved) return rebooted + ": the command was sent again after the reboot and carried out";
  return rebooted + ": it has forgotten its angle and leaves the servo unpowered until a motion command reaches it";
}

void ArduinoGripper::stop() {
  if (client_ && setup_ && setup_->on_stop != StopAction::kKeep) {
    const bool open = setup_->on_stop == StopAction::kOpen;
    const JawTarget target{open ? GripperAction::kOpen : GripperAction::kClose,
                           open ? setup_->open_deg : setup_->close_deg,
                           open ? setup_->open_is_board : setup_->close_is_board};
    if (auto acked = send(target); !acked) {
      // stop() cannot fail the run any more; say it where an operator sees it.
      std::fprintf(stderr, "arduino_gripper: on_stop %s: %s\n", open ? "open" : "close", acked.error().message.c_str());
    }
  }
  client_.reset();
}

}  // namespace pipekit::gripper
