#include "pipekit/sim/scene_world.hpp"

#include "pipekit/data.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "collision.hpp"
#include "pipekit/types/eigen.hpp"
#include "shape_util.hpp"
#include "yaml_reader.hpp"

namespace pipekit::sim {
namespace {

using detail::num;
using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;
// Steps of the arm up to these sizes are swept (the convex hull of the boxes at both ends); a longer
// jump is taken as a teleport and only its end pose is checked.
constexpr double kSweepMaxStepM = 0.03;
constexpr double kSweepMaxTurnRad = 10.0 * kDeg;
// The jaws' closing direction may be this far off the object's horizontal plane.
constexpr double kMaxJawTiltRad = 15.0 * kDeg;
// An object released with its axis this far from vertical lands on its side.
constexpr double kUprightTiltRad = 20.0 * kDeg;

std::string who(const ObjectState& o) { return "object " + std::to_string(o.id) + " (" + o.label + ")"; }

Quat yaw_quat(double yaw_rad) { return {std::cos(yaw_rad / 2), 0.0, 0.0, std::sin(yaw_rad / 2)}; }

// The heading of a frame's x axis about the vertical (for a frame tipped over, of its projection).
double heading(const Eigen::Matrix3d& R) {
  const Vector3d x = R.col(0);
  if (std::hypot(x.x(), x.y()) < 1e-9) {
    const Vector3d y = R.col(1);
    return std::atan2(y.y(), y.x()) - std::numbers::pi / 2;
  }
  return std::atan2(x.y(), x.x());
}

// Inside the table top (its frame may be turned about z), for a point in B.
bool over_rect(const Pose& X_BF, double hx, double hy, double x, double y) {
  const double yaw = 2.0 * std::atan2(X_BF.orientation.z, X_BF.orientation.w);
  const double dx = x - X_BF.position_m.x;
  const double dy = y - X_BF.position_m.y;
  const double lx = std::cos(yaw) * dx + std::sin(yaw) * dy;
  const double ly = -std::sin(yaw) * dx + std::cos(yaw) * dy;
  return std::abs(lx) <= hx && std::abs(ly) <= hy;
}

}  // namespace

void SceneWorld::configure(Config& cfg) {
  const SceneWorldParams params = cfg.params<SceneWorldParams>();
  const std::vector<WorldLoadError> errors = load(params);
  if (errors.empty()) return;
  std::string message;
  for (const WorldLoadError& e : errors) {
    if (!message.empty()) message += "\n";
    message += e.message;
  }
  cfg.fail(errors.front().param, message);
}

std::vector<WorldLoadError> SceneWorld::load(const SceneWorldParams& params) {
  std::vector<WorldLoadError> errors;
  GripperGeometry gripper;
  gripper.finger_length_m = params.finger_length_m;
  gripper.finger_width_m = params.finger_width_m;
  gripper.finger_thickness_m = params.finger_thickness_m;
  gripper.palm_width_m = params.palm_width_m;
  gripper.palm_depth_m = params.palm_depth_m;
  gripper.palm_height_m = params.palm_height_m;
  for (const auto& [name, value] : {std::pair{"finger_length_m", gripper.finger_length_m},
                                    {"finger_width_m", gripper.finger_width_m},
                                    {"finger_thickness_m", gripper.finger_thickness_m},
                                    {"palm_width_m", gripper.palm_width_m},
                                    {"palm_depth_m", gripper.palm_depth_m},
                                    {"palm_height_m", gripper.palm_height_m}}) {
    if (!(value > 0) || !std::isfinite(value)) {
      errors.push_back({name, "must be positive, got " + num(value)});
    }
  }
  std::filesystem::path scene_file = params.scene.value;
  if (scene_file.empty()) {
    scene_file = find_data_file("configs/scenes/paper.yaml");
    if (scene_file.empty())
      errors.push_back({"scene", "no scene file given, and the shipped configs/scenes/paper.yaml is not in " + data_dirs_text()});
  }
  if (!errors.empty()) return errors;

  SceneLoad loaded = load_scene(scene_file, params.objects.value);
  if (!loaded.scene) {
    // Blame `objects` when the problem is in the catalogue it names.
    const bool in_catalogue = !params.objects.value.empty() && !loaded.errors.empty() &&
                              loaded.errors.front().file == params.objects.value.string();
    errors.push_back({in_catalogue ? "objects" : "scene", error_text(loaded.errors)});
    return errors;
  }
  Scene scene = std::move(*loaded.scene);

  // The scatter rules, with the parameters' overrides.
  ScatterSpec scatter = scene.scatter;
  if (!params.classes.empty()) {
    scatter.classes.clear();
    for (const std::int64_t id : params.classes) {
      if (scene.catalogue.find(static_cast<int>(id)) == nullptr) {
        errors.push_back({"classes", "object " + std::to_string(id) + " is not in the catalogue " +
                                         scene.catalogue.file});
      } else if (std::find(scatter.classes.begin(), scatter.classes.end(), id) != scatter.classes.end()) {
        errors.push_back({"classes", "class " + std::to_string(id) + " is listed twice"});
      } else {
        scatter.classes.push_back(static_cast<int>(id));
      }
    }
    if (params.count.empty()) {
      scatter.count_max = std::min(scatter.count_max, static_cast<int>(scatter.classes.size()));
      scatter.count_min = std::min(scatter.count_min, scatter.count_max);
    }
  }
  if (!params.count.empty()) {
    if (params.count.size() > 2) {
      errors.push_back({"count", "expected [n] or [min, max], got " + std::to_string(params.count.size()) +
                                     " numbers"});
    } else {
      const std::int64_t lo = params.count.front();
      const std::int64_t hi = params.count.back();
      if (lo < 0 || hi < lo) {
        errors.push_back({"count", "expected 0 <= min <= max, got [" + std::to_string(lo) + ", " +
                                       std::to_string(hi) + "]"});
      } else if (hi > static_cast<std::int64_t>(scatter.classes.size())) {
        errors.push_back({"count", "at most " + std::to_string(scatter.classes.size()) +
                                       " objects (each class once), got " + std::to_string(hi)});
      } else {
        scatter.count_min = static_cast<int>(lo);
        scatter.count_max = static_cast<int>(hi);
      }
    }
  }
  if (params.min_gap_m >= 0) scatter.min_gap_m = params.min_gap_m;
  if (params.area == "pick_area") scatter.area = scene.pick_area;

  // The initial placement.
  PlacementSpec placement = scene.placement;
  const std::string& mode = params.placement;
  if (mode == "none") {
    placement = PlacementSpec{};
    placement.mode = PlacementMode::kNone;
  } else if (mode == "paper_position" || mode == "grasp_region") {
    placement = PlacementSpec{};
    placement.mode = mode == "paper_position" ? PlacementMode::kPaperPosition : PlacementMode::kGraspRegion;
    placement.seed = scene.placement.seed;
    placement.object = params.object;
    placement.position = params.position;
    placement.region = params.region;
    placement.yaw_rad = params.yaw_deg * kDeg;
    if (params.object == 0) {
      errors.push_back({"object", "placement " + mode + " needs `object`, the class to place (" +
                                      std::to_string(scene.catalogue.classes.front().class_id) + " ... " +
                                      std::to_string(scene.catalogue.classes.back().class_id) + ")"});
    } else if (scene.catalogue.find(params.object) == nullptr) {
      errors.push_back({"object", "class " + std::to_string(params.object) + " is not in the catalogue " +
                                      scene.catalogue.file});
    }
    if (mode == "paper_position" &&
        (params.position < 1 || params.position > static_cast<int>(scene.paper_positions.size()))) {
      errors.push_back({"position", "placement paper_position needs `position` 1 ... " +
                                        std::to_string(scene.paper_positions.size()) + ", got " +
                                        std::to_string(params.position)});
    }
    if (mode == "grasp_region" &&
        (params.region < 1 || params.region > static_cast<int>(scene.grasp_regions.size()))) {
      errors.push_back({"region", "placement grasp_region needs `region` 1 ... " +
                                      std::to_string(scene.grasp_regions.size()) + ", got " +
                                      std::to_string(params.region)});
    }
  } else if (mode == "random") {
    const std::uint64_t seed = scene.placement.seed;
    placement = PlacementSpec{};
    placement.mode = PlacementMode::kRandom;
    placement.seed = seed;
  } else if (mode != "scene" && !mode.empty()) {
    errors.push_back({"placement", "unknown mode '" + mode +
                                       "' (known: scene, none, paper_position, grasp_region, random)"});
  }
  if (params.seed >= 0) placement.seed = static_cast<std::uint64_t>(params.seed);
  if (!errors.empty()) return errors;

  const PlaceResult placed = place(scene, placement, scatter);
  if (!placed.ok()) {
    errors.push_back({mode == "scene" ? "scene" : "placement",
                      scene.file + ": placement " + placement_mode_name(placement.mode) + ": " + placed.error});
    return errors;
  }

  std::lock_guard lock(mutex_);
  scene_ = std::move(scene);
  gripper_ = gripper;
  scatter_ = scatter;
  const std::uint64_t version = state_.version;
  state_ = WorldSnapshot{};
  state_.version = version;
  state_.scene_file = scene_.file;
  state_.table = scene_.table;
  state_.bin = scene_.bin;
  if (params.chessboard || scene_.chessboard.present) {
    Chessboard board = scene_.chessboard.board;
    board.attached_to_flange = true;
    state_.chessboard = board;
  }
  held_id_ = -1;
  put_objects_locked(placed.objects);
  publish_locked();
  return errors;
}

void SceneWorld::put_objects_locked(const std::vector<Placed>& placed) {
  state_.objects.clear();
  held_id_ = -1;
  int id = 0;
  for (const Placed& p : placed) {
    const ObjectClass* cls = scene_.catalogue.find(p.class_id);
    if (cls == nullptr) continue;  // place() checked every class
    ObjectState o;
    o.id = ++id;
    o.class_id = cls->class_id;
    o.label = cls->label;
    o.X_BO.position_m = {p.x_m, p.y_m, scene_.table_top_z_m()};
    o.X_BO.orientation = yaw_quat(p.yaw_rad);
    o.height_m = cls->height_m;
    o.grip_width_m = cls->grip_width_m;
    o.parts = cls->parts;
    state_.objects.push_back(std::move(o));
  }
}

void SceneWorld::publish_locked() {
  ++state_.version;
  published_ = std::make_shared<const WorldSnapshot>(state_);
}

std::shared_ptr<const WorldSnapshot> SceneWorld::snapshot() const {
  std::lock_guard lock(mutex_);
  return published_;
}

void SceneWorld::update_chessboard_locked() {
  if (!state_.chessboard || !state_.chessboard->attached_to_flange || !state_.arm.valid) return;
  state_.chessboard->X_B_board = to_pose(to_eigen(state_.arm.X_B_flange) * to_eigen(state_.chessboard->X_F_board));
}

namespace {

bool finite_pose(const Pose& X) {
  const Vec3& p = X.position_m;
  const Quat& q = X.orientation;
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(q.w) && std::isfinite(q.x) &&
         std::isfinite(q.y) && std::isfinite(q.z) && (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z) > 1e-12;
}

}  // namespace

void SceneWorld::set_arm(const ArmState& given) {
  std::lock_guard lock(mutex_);
  const ArmState previous = state_.arm;
  ArmState arm = given;
  // A pose that is not a pose (NaN, a zero quaternion) says nothing about where the arm is.
  if (arm.valid && !(finite_pose(arm.X_BT) && finite_pose(arm.X_B_flange))) arm.valid = false;
  state_.arm = arm;
  if (arm.valid && held_id_ >= 0) {
    for (ObjectState& o : state_.objects) {
      if (o.id == held_id_) o.X_BO = to_pose(to_eigen(arm.X_BT) * X_TO_held_);
    }
  }
  update_chessboard_locked();
  if (arm.valid) check_contacts_locked(previous.valid ? &previous : nullptr);
  publish_locked();
}

void SceneWorld::set_jaws(const JawState& jaws) {
  std::lock_guard lock(mutex_);
  state_.jaws = jaws;
  // Fingers opening wider can hit what stands beside them.
  if (state_.arm.valid) check_contacts_locked(nullptr);
  publish_locked();
}

void SceneWorld::check_contacts_locked(const ArmState* previous) {
  const double opening = state_.jaws.valid ? std::max(0.0, state_.jaws.opening_m) : 0.0;
  const GripperGeometry& g = gripper_;
  // The gripper's boxes in the tool frame: +z points away from the flange, so the fingers reach -z.
  struct Box {
    Vector3d centre_T;
    Vector3d size;
  };
  const double finger_y = opening / 2 + g.finger_thickness_m / 2;
  const Box boxes[3] = {
      {{0, finger_y, -g.finger_length_m / 2}, {g.finger_width_m, g.finger_thickness_m, g.finger_length_m}},
      {{0, -finger_y, -g.finger_length_m / 2}, {g.finger_width_m, g.finger_thickness_m, g.finger_length_m}},
      {{0, 0, -g.finger_length_m - g.palm_height_m / 2}, {g.palm_depth_m, g.palm_width_m, g.palm_height_m}},
  };
  const Isometry3d X_BT = to_eigen(state_.arm.X_BT);
  bool sweep = false;
  Isometry3d X_BT_prev = X_BT;
  if (previous != nullptr) {
    X_BT_prev = to_eigen(previous->X_BT);
    const double step = (X_BT.translation() - X_BT_prev.translation()).norm();
    const double turn = Eigen::AngleAxisd(X_BT_prev.linear().transpose() * X_BT.linear()).angle();
    sweep = step <= kSweepMaxStepM && turn <= kSweepMaxTurnRad;
  }
  detail::Convex solids[3];
  for (int i = 0; i < 3; ++i) {
    Isometry3d X_TB = Isometry3d::Identity();
    X_TB.translation() = boxes[i].centre_T;
    solids[i] = detail::box_shape(X_BT * X_TB, boxes[i].size);
    if (sweep) {
      solids[i].kind = detail::Convex::Kind::kSweptBox;
      solids[i].X = X_BT_prev * X_TB;
      solids[i].X_end = X_BT * X_TB;
    }
  }
  const double floor_limit = scene_.table_top_z_m() - 0.01;
  for (ObjectState& o : state_.objects) {
    if (o.attached || o.in_bin || o.knocked_over || o.X_BO.position_m.z < floor_limit) continue;
    const Isometry3d X_BO = to_eigen(o.X_BO);
    for (const detail::Convex& solid : solids) {
      bool hit = false;
      for (const Primitive& part : o.parts) {
        if (detail::intersects(solid, detail::part_shape(part, X_BO))) {
          hit = true;
          break;
        }
      }
      if (!hit) continue;
      // Pushed away from the box that hit it; straight down onto the axis: along the motion.
      Vector3d push = X_BO.translation() - (solid.kind == detail::Convex::Kind::kSweptBox ? solid.X_end : solid.X).translation();
      push.z() = 0;
      if (push.norm() < 1e-6) push = X_BT.translation() - X_BT_prev.translation();
      push.z() = 0;
      if (push.norm() < 1e-6) push = X_BT.linear().col(1);
      push.z() = 0;
      if (push.norm() < 1e-6) push = Vector3d::UnitX();
      knock_over_locked(o, push.normalized());
      break;
    }
  }
}

void SceneWorld::settle_locked(ObjectState& object, double surface_z_m) {
  const Isometry3d X_BO = to_eigen(object.X_BO);
  double lowest = std::numeric_limits<double>::infinity();
  for (const Primitive& part : object.parts) {
    lowest = std::min(lowest, detail::support(detail::part_shape(part, X_BO), -Vector3d::UnitZ()).z());
  }
  if (std::isfinite(lowest)) object.X_BO.position_m.z += surface_z_m - lowest;
}

void SceneWorld::knock_over_locked(ObjectState& object, const Vector3d& push_B) {
  const Isometry3d X_BO = to_eigen(object.X_BO);
  // It tips about the bottom edge on the far side from the push: a quarter turn about the horizontal
  // axis z x push, so that its axis ends up along the push.
  const Vector3d u = push_B.normalized();
  const Vector3d axis = Vector3d::UnitZ().cross(u).normalized();
  const Vector3d u_O = X_BO.linear().transpose() * u;
  const double edge = detail::extent_along(object.parts, u_O.x(), u_O.y(), 0.0, 0.001).hi;
  const Vector3d pivot = X_BO.translation() + u * std::max(edge, 0.0);
  const Eigen::AngleAxisd tip(std::numbers::pi / 2, axis);
  Isometry3d X_new = Isometry3d::Identity();
  X_new.linear() = tip.toRotationMatrix() * X_BO.linear();
  X_new.translation() = pivot + tip * (X_BO.translation() - pivot);
  object.X_BO = to_pose(X_new);
  object.knocked_over = true;
  // It comes to rest on the table, unless its middle ends up beyond the edge: then on the floor.
  const Vector3d middle = X_new * Vector3d(0, 0, object.height_m / 2);
  const bool on_table =
      over_rect(scene_.table.X_BF, scene_.table.size_m.x / 2, scene_.table.size_m.y / 2, middle.x(), middle.y());
  settle_locked(object, on_table ? scene_.table_top_z_m() : scene_.floor_z_m());
}

GraspOutcome SceneWorld::grasp(double opening_m) {
  std::lock_guard lock(mutex_);
  GraspOutcome out;
  if (held_id_ >= 0) {
    out.object_id = held_id_;
    return out;
  }
  const auto fail = [&](std::string reason) {
    out.reason = std::move(reason);
    state_.jaws.opening_m = 0.0;  // closed on nothing
    state_.jaws.valid = true;
    publish_locked();
    return out;
  };
  if (!state_.arm.valid) return fail("the arm's pose is not known (no set_arm yet): nothing to grasp");
  if (!(opening_m > 0)) {
    return fail("the jaws were closed (opening " + num(opening_m) + " m): nothing can come between them");
  }
  const GripperGeometry& g = gripper_;
  const Isometry3d X_BT = to_eigen(state_.arm.X_BT);
  const Vector3d p_B = X_BT.translation();

  // Candidates: objects whose axis segment passes within reach of the tool point, nearest first.
  struct Candidate {
    ObjectState* object;
    double distance;
  };
  std::vector<Candidate> near;
  const ObjectState* nearest_any = nullptr;
  double nearest_any_distance = std::numeric_limits<double>::infinity();
  const double floor_limit = scene_.table_top_z_m() - 0.01;
  for (ObjectState& o : state_.objects) {
    if (o.attached || o.in_bin || o.X_BO.position_m.z < floor_limit) continue;
    const Isometry3d X_BO = to_eigen(o.X_BO);
    const Vector3d p = X_BO.inverse() * p_B;
    const double dz = p.z() < 0 ? -p.z() : (p.z() > o.height_m ? p.z() - o.height_m : 0.0);
    const double distance = std::hypot(std::hypot(p.x(), p.y()), dz);
    if (distance < nearest_any_distance) {
      nearest_any_distance = distance;
      nearest_any = &o;
    }
    const ObjectClass* cls = scene_.catalogue.find(o.class_id);
    const double radius = cls != nullptr ? cls->radius_m : 0.05;
    if (distance <= radius + opening_m / 2) near.push_back({&o, distance});
  }
  if (near.empty()) {
    std::string reason = "no object between the jaws";
    if (nearest_any != nullptr) {
      reason += " (the nearest, " + who(*nearest_any) + ", is " + num(nearest_any_distance) +
                " m from the tool point)";
    }
    return fail(reason);
  }
  std::stable_sort(near.begin(), near.end(), [](const Candidate& a, const Candidate& b) { return a.distance < b.distance; });

  std::string first_reason;
  for (const Candidate& c : near) {
    ObjectState& o = *c.object;
    std::string reason;
    const Isometry3d X_BO = to_eigen(o.X_BO);
    const Eigen::Matrix3d R_OT = X_BO.linear().transpose() * X_BT.linear();
    const Vector3d p = X_BO.inverse() * p_B;
    const Vector3d close_O = R_OT.col(1);  // the closing direction
    const Vector3d along_O = -R_OT.col(2);  // from the fingertips up the fingers
    const Vector3d across_O = R_OT.col(0);
    const double tilt = std::asin(std::min(1.0, std::abs(close_O.z())));
    const double fraction = p.z() / o.height_m;
    if (o.knocked_over) {
      reason = who(o) + " is knocked over: put it back upright before grasping it";
    } else if (tilt > kMaxJawTiltRad) {
      reason = "the jaws close " + num(tilt / kDeg) + " deg off the horizontal of " + who(o) +
               " (at most " + num(kMaxJawTiltRad / kDeg) + " deg): the fingers would slide along it";
    } else if (fraction < g.grasp_min_fraction || fraction > g.grasp_max_fraction) {
      reason = "the tool point is at " + num(std::round(fraction * 1000) / 10) + " % of the height of " + who(o) +
               " (" + num(p.z()) + " of " + num(o.height_m) + " m); a grasp needs " +
               num(g.grasp_min_fraction * 100) + " ... " + num(g.grasp_max_fraction * 100) + " %";
    } else {
      const double cx = close_O.x();
      const double cy = close_O.y();
      const double n = std::hypot(cx, cy);
      const double ux = cx / n;
      const double uy = cy / n;
      // The fingers' contact band along the object's axis.
      const double mid = p.z() + along_O.z() * g.finger_length_m / 2;
      const double half = std::abs(along_O.z()) * g.finger_length_m / 2 + std::abs(across_O.z()) * g.finger_width_m / 2;
      const double z_lo = std::max(0.0, mid - half);
      const double z_hi = std::min(o.height_m, mid + half);
      const detail::Interval e = detail::extent_along(o.parts, ux, uy, z_lo, z_hi);
      const double offset_close = p.x() * ux + p.y() * uy;    // tool point from the axis, along the closing direction
      const double offset_across = -p.x() * uy + p.y() * ux;  // and across it
      const double centre = (e.lo + e.hi) / 2 - offset_close;  // the object's middle from the tool point
      const double allowed = (opening_m - e.width()) / 2;
      if (e.empty) {
        reason = "no part of " + who(o) + " lies between the fingers";
      } else if (e.width() > opening_m) {
        reason = who(o) + " is " + num(e.width()) + " m wide across the jaws, they open to " + num(opening_m) + " m";
      } else if (std::abs(centre) > allowed) {
        reason = who(o) + " is " + num(std::abs(centre)) + " m off the jaws' centre along the closing direction; " +
                 "the fingers centre it only within " + num(allowed) + " m";
      } else if (std::abs(offset_across) > g.finger_width_m / 2) {
        reason = "the axis of " + who(o) + " is " + num(std::abs(offset_across)) +
                 " m beside the fingers, across the closing direction (at most " + num(g.finger_width_m / 2) + " m)";
      } else {
        // The closing fingers centre it: it slides by `centre` towards the tool point.
        Isometry3d X_new = X_BO;
        X_new.translation() -= X_BO.linear() * Vector3d(ux, uy, 0) * centre;
        o.X_BO = to_pose(X_new);
        o.attached = true;
        held_id_ = o.id;
        X_TO_held_ = X_BT.inverse() * X_new;
        held_width_m_ = e.width();
        state_.jaws.opening_m = e.width();
        state_.jaws.valid = true;
        publish_locked();
        out.object_id = o.id;
        return out;
      }
    }
    if (first_reason.empty()) first_reason = reason;
  }
  return fail(first_reason);
}

int SceneWorld::release() {
  std::lock_guard lock(mutex_);
  if (held_id_ < 0) return -1;
  const int id = held_id_;
  held_id_ = -1;
  // The jaws opened: at least clear of the object they held, so that it is not touched on the way out.
  constexpr double kReleaseClearanceM = 0.004;
  state_.jaws.valid = true;
  state_.jaws.opening_m = std::max(state_.jaws.opening_m, held_width_m_ + kReleaseClearanceM);
  for (ObjectState& o : state_.objects) {
    if (o.id != id) continue;
    o.attached = false;
    const Isometry3d X_BO = to_eigen(o.X_BO);
    const double tilt = std::acos(std::clamp(X_BO.linear().col(2).z(), -1.0, 1.0));
    const double x = X_BO.translation().x();
    const double y = X_BO.translation().y();
    const double yaw = heading(X_BO.linear());
    const auto upright_at = [&](double z) {
      o.X_BO.position_m = {x, y, z};
      o.X_BO.orientation = yaw_quat(yaw);
    };
    const Fixture* bin = scene_.bin ? &*scene_.bin : nullptr;
    if (bin != nullptr &&
        over_rect(bin->X_BF, bin->size_m.x / 2 - bin->wall_m, bin->size_m.y / 2 - bin->wall_m, x, y)) {
      upright_at(bin->X_BF.position_m.z);
      o.in_bin = true;
    } else if (bin != nullptr && over_rect(bin->X_BF, bin->size_m.x / 2, bin->size_m.y / 2, x, y)) {
      // On the bin's wall: it topples off, away from the bin, onto the table.
      upright_at(scene_.table_top_z_m());
      Vector3d away(x - bin->X_BF.position_m.x, y - bin->X_BF.position_m.y, 0);
      if (away.norm() < 1e-9) away = Vector3d::UnitX();
      knock_over_locked(o, away.normalized());
    } else if (over_rect(scene_.table.X_BF, scene_.table.size_m.x / 2, scene_.table.size_m.y / 2, x, y)) {
      if (tilt <= kUprightTiltRad) {
        upright_at(scene_.table_top_z_m());
      } else {
        // Held at a slant: it lands on its side, falling the way its top leans.
        Vector3d lean = X_BO.linear().col(2);
        lean.z() = 0;
        if (lean.norm() < 1e-9) lean = Vector3d::UnitX();
        upright_at(scene_.table_top_z_m());
        knock_over_locked(o, lean.normalized());
      }
    } else {
      upright_at(scene_.floor_z_m());  // off the table: out of play
    }
  }
  publish_locked();
  return id;
}

bool SceneWorld::place_object(int id, const Pose& X_BO) {
  std::lock_guard lock(mutex_);
  if (!finite_pose(X_BO)) return false;
  for (ObjectState& o : state_.objects) {
    if (o.id != id) continue;
    if (held_id_ == id) held_id_ = -1;
    o.attached = false;
    o.in_bin = false;
    o.knocked_over = false;
    const double x = X_BO.position_m.x;
    const double y = X_BO.position_m.y;
    const bool on_table =
        over_rect(scene_.table.X_BF, scene_.table.size_m.x / 2, scene_.table.size_m.y / 2, x, y);
    o.X_BO.position_m = {x, y, on_table ? scene_.table_top_z_m() : scene_.floor_z_m()};
    o.X_BO.orientation = yaw_quat(heading(to_eigen(X_BO).linear()));
    publish_locked();
    return true;
  }
  return false;
}

bool SceneWorld::scatter(std::uint64_t seed, std::string* error) {
  std::lock_guard lock(mutex_);
  PlaceResult placed = place_random(scene_, scatter_, seed);
  if (!placed.ok()) {
    if (error != nullptr) *error = placed.error;
    return false;
  }
  put_objects_locked(placed.objects);
  publish_locked();
  return true;
}

}  // namespace pipekit::sim
