#include "localisation_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "geometry_util.hpp"

namespace pipekit::experiments {
namespace {

constexpr double kPoseTolM = 1e-6;
constexpr double kYawTolRad = 1e-6;

double angle_diff(double a, double b) {
  double d = std::fmod(a - b, 2.0 * std::numbers::pi);
  if (d > std::numbers::pi) d -= 2.0 * std::numbers::pi;
  if (d < -std::numbers::pi) d += 2.0 * std::numbers::pi;
  return std::abs(d);
}

bool at_xy(const Pose& p, double x, double y) {
  return std::abs(p.position_m.x - x) <= kPoseTolM && std::abs(p.position_m.y - y) <= kPoseTolM;
}

}  // namespace

void LocalisationProtocol::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  world_ = cfg.resource(kWorld);
  if (params_.positions_m.empty() || params_.positions_m.size() % 2 != 0)
    cfg.fail("positions_m", "needs x, y pairs: got " + std::to_string(params_.positions_m.size()) + " numbers");
  for (double v : params_.positions_m)
    if (!std::isfinite(v)) cfg.fail("positions_m", "has a value that is not finite");
  const auto n_positions = static_cast<std::int64_t>(params_.positions_m.size() / 2);
  std::vector<std::int64_t> positions = params_.positions;
  if (positions.empty())
    for (std::int64_t p = 1; p <= n_positions; ++p) positions.push_back(p);
  for (std::int64_t p : positions)
    if (p < 1 || p > n_positions)
      cfg.fail("positions", "position " + std::to_string(p) + " is not one of 1 ... " + std::to_string(n_positions) +
                                " (positions_m has " + std::to_string(n_positions) + ")");
  if (params_.yaws_deg.empty()) cfg.fail("yaws_deg", "needs at least one yaw");
  for (double v : params_.yaws_deg)
    if (!std::isfinite(v)) cfg.fail("yaws_deg", "has a value that is not finite");
  if (params_.park_xy_m.size() != 2 || !std::isfinite(params_.park_xy_m[0]) || !std::isfinite(params_.park_xy_m[1]))
    cfg.fail("park_xy_m", "needs two finite numbers, x and y [m]");

  const std::shared_ptr<const sim::WorldSnapshot> snap = world_->snapshot();
  std::set<int> classes;
  for (const sim::ObjectState& o : snap->objects) {
    classes.insert(o.class_id);
    all_ids_.push_back(o.id);
  }
  std::vector<std::int64_t> objects = params_.objects;
  if (objects.empty()) objects.assign(classes.begin(), classes.end());
  if (objects.empty())
    cfg.fail("objects", "the world holds no objects: the scene's placement must put them in the world");
  std::string have;
  for (int c : classes) have += (have.empty() ? "" : ", ") + std::to_string(c);
  std::set<std::int64_t> seen;
  for (std::int64_t k : objects) {
    if (!seen.insert(k).second) cfg.fail("objects", "class " + std::to_string(k) + " is listed twice");
    if (classes.count(static_cast<int>(k)) == 0)
      cfg.fail("objects", "class " + std::to_string(k) + " is not in the world (it holds classes " + have +
                              "); give the world a placement that holds every class the protocol places, such as "
                              "the paper scene's default");
  }
  for (std::size_t i = 0; i < all_ids_.size(); ++i) {
    Pose p;
    p.position_m = {params_.park_xy_m[0], params_.park_xy_m[1] + params_.park_spacing_m * static_cast<double>(i), 0.0};
    park_.push_back(p);
  }
  for (std::int64_t k : objects) {
    int id = 0;
    for (const sim::ObjectState& o : snap->objects)
      if (o.class_id == k) {
        id = o.id;
        break;
      }
    for (std::int64_t p : positions)
      for (double yaw_deg : params_.yaws_deg) {
        Trial t;
        t.class_id = static_cast<int>(k);
        t.object_id = id;
        t.position = static_cast<int>(p);
        t.x_m = params_.positions_m[static_cast<std::size_t>(2 * (p - 1))];
        t.y_m = params_.positions_m[static_cast<std::size_t>(2 * (p - 1) + 1)];
        t.yaw_rad = yaw_deg * std::numbers::pi / 180.0;
        trials_.push_back(t);
      }
  }
}

std::string LocalisationProtocol::trial_text(std::size_t i) const {
  const Trial& t = trials_[i];
  std::string s = "trial " + std::to_string(i + 1) + " of " + std::to_string(trials_.size()) + " (class " +
                  std::to_string(t.class_id) + " at position " + std::to_string(t.position) + " " +
                  xy_text(t.x_m, t.y_m);
  if (params_.yaws_deg.size() > 1 || t.yaw_rad != 0.0)
    s += ", yaw " + std::to_string(static_cast<int>(std::lround(t.yaw_rad * 180.0 / std::numbers::pi))) + " deg";
  return s + ")";
}

void LocalisationProtocol::set_trial(Context& ctx) {
  const Trial& t = trials_[current_];
  // Park everything else first and place the trial's object last: a frame drawn between two of these
  // calls never shows the trial's object at its pose with another object still in view.
  for (std::size_t i = 0; i < all_ids_.size(); ++i)
    if (all_ids_[i] != t.object_id) world_->place_object(all_ids_[i], park_[i]);
  Pose X_BO;
  X_BO.position_m = {t.x_m, t.y_m, 0.0};
  X_BO.orientation = yaw_quat(t.yaw_rad);
  world_->place_object(t.object_id, X_BO);
  frames_in_trial_ = 0;
  stale_in_a_row_ = 0;
  ctx.log(LogLevel::kInfo, trial_text(current_));
}

Status LocalisationProtocol::start(Context& ctx) {
  set_trial(ctx);
  return Status::ok();
}

Status LocalisationProtocol::process(Context& ctx) {
  ++frames_seen_;
  if (done_) return Status::ok();  // frames drawn after the last trial, still in flight
  const GroundTruth& gt = ctx.get(kGroundTruthIn);
  const Trial& t = trials_[current_];
  const GroundTruthObject* subject = nullptr;
  bool others_parked = true;
  for (const GroundTruthObject& o : gt.objects) {
    if (o.id == t.object_id) {
      subject = &o;
      continue;
    }
    const auto it = std::find(all_ids_.begin(), all_ids_.end(), o.id);
    const bool parked =
        it != all_ids_.end() && at_xy(o.X_BO, park_[static_cast<std::size_t>(it - all_ids_.begin())].position_m.x,
                                      park_[static_cast<std::size_t>(it - all_ids_.begin())].position_m.y);
    if (!parked) {
      others_parked = false;
    } else if (o.visible_fraction > 0.0) {
      return Status::error("frame " + std::to_string(gt.frame) + ": parked object " + std::to_string(o.id) + " (" +
                           o.label + ") is in view (visible fraction " + std::to_string(o.visible_fraction) +
                           "): set park_xy_m to a place the camera cannot see");
    }
  }
  const bool shows_trial = subject != nullptr && others_parked && at_xy(subject->X_BO, t.x_m, t.y_m) &&
                           angle_diff(yaw_rad(subject->X_BO.orientation), t.yaw_rad) <= kYawTolRad;
  if (!shows_trial) {
    ++stale_total_;
    if (++stale_in_a_row_ > params_.max_stale_frames)
      return Status::error(std::to_string(stale_in_a_row_) + " frames in a row do not show " + trial_text(current_) +
                           ": the camera must render the same world resource the protocol sets");
    return Status::ok();
  }
  if (subject->attached)
    return Status::error("frame " + std::to_string(gt.frame) + ": the trial's object is held by the gripper");
  ctx.forward(kGroundTruthOut, ctx.take(kGroundTruthIn));
  if (++frames_in_trial_ < params_.frames_per_trial) return Status::ok();
  if (++current_ == trials_.size()) {
    done_ = true;
    ctx.log(LogLevel::kInfo, "all " + std::to_string(trials_.size()) + " trials measured (" +
                                 std::to_string(stale_total_) + " frames drawn before a change were skipped)");
    return Status::end_of_stream();  // ends the run: every node drains and finishes
  }
  set_trial(ctx);
  return Status::ok();
}

Status LocalisationProtocol::end_of_stream(Context&) {
  if (done_) return Status::ok();
  return Status::error("the camera stopped after " + std::to_string(frames_seen_) + " frames, in " +
                       trial_text(current_) + " with " + std::to_string(frames_in_trial_) + " of " +
                       std::to_string(params_.frames_per_trial) +
                       " frames: let the camera run until the protocol ends the run (frames: 0)");
}

}  // namespace pipekit::experiments
