// Placements: footprints on the table, overlap, and the seeded placement modes.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "pipekit/sim/scene.hpp"
#include "rng.hpp"
#include "yaml_reader.hpp"

namespace pipekit::sim {
namespace {

using detail::num;

// A part's outline seen from above, in B.
struct Outline {
  bool circle = true;
  double cx = 0.0;
  double cy = 0.0;
  double r = 0.0;       // circle
  double hx = 0.0;      // rectangle half extents along its axes
  double hy = 0.0;
  double yaw = 0.0;     // rectangle
};

double part_yaw(const Primitive& p) { return 2.0 * std::atan2(p.X_OP.orientation.z, p.X_OP.orientation.w); }

std::vector<Outline> outlines(const ObjectClass& cls, const Placed& at) {
  std::vector<Outline> out;
  const double c = std::cos(at.yaw_rad);
  const double s = std::sin(at.yaw_rad);
  for (const Primitive& p : cls.parts) {
    Outline o;
    const double px = p.X_OP.position_m.x;
    const double py = p.X_OP.position_m.y;
    o.cx = at.x_m + c * px - s * py;
    o.cy = at.y_m + s * px + c * py;
    if (p.kind == ShapeKind::kFrustum) {
      o.circle = true;
      o.r = std::max(p.radius_bottom_m, p.radius_top_m);
    } else {
      o.circle = false;
      o.hx = p.size_m.x / 2;
      o.hy = p.size_m.y / 2;
      o.yaw = at.yaw_rad + part_yaw(p);
    }
    out.push_back(o);
  }
  return out;
}

// Separation of two intervals' projections on axis (ax, ay): > 0 when apart.
double rect_extent(const Outline& o, double ax, double ay) {
  if (o.circle) return o.r;
  const double ex = std::cos(o.yaw);
  const double ey = std::sin(o.yaw);
  return std::abs(ax * ex + ay * ey) * o.hx + std::abs(-ax * ey + ay * ex) * o.hy;
}

double clearance(const Outline& a, const Outline& b) {
  const double dx = b.cx - a.cx;
  const double dy = b.cy - a.cy;
  if (a.circle && b.circle) return std::hypot(dx, dy) - a.r - b.r;
  if (!a.circle && !b.circle) {
    // Separating axes: the edge normals of both rectangles; the best gap bounds the distance from below.
    double best = -std::numeric_limits<double>::infinity();
    for (const double yaw : {a.yaw, a.yaw + std::numbers::pi / 2, b.yaw, b.yaw + std::numbers::pi / 2}) {
      const double ax = std::cos(yaw);
      const double ay = std::sin(yaw);
      best = std::max(best, std::abs(dx * ax + dy * ay) - rect_extent(a, ax, ay) - rect_extent(b, ax, ay));
    }
    return best;
  }
  const Outline& rect = a.circle ? b : a;
  const Outline& circ = a.circle ? a : b;
  // The circle's centre in the rectangle's frame, and its distance to the rectangle.
  const double ex = std::cos(rect.yaw);
  const double ey = std::sin(rect.yaw);
  const double lx = (circ.cx - rect.cx) * ex + (circ.cy - rect.cy) * ey;
  const double ly = -(circ.cx - rect.cx) * ey + (circ.cy - rect.cy) * ex;
  const double qx = std::abs(lx) - rect.hx;
  const double qy = std::abs(ly) - rect.hy;
  const double outside = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
  const double inside = std::min(std::max(qx, qy), 0.0);
  return outside + inside - circ.r;
}

// How far the outline reaches along the table's axes, in the table's frame.
Rect2 table_frame_extent(const Scene& scene, const std::vector<Outline>& outs) {
  const Pose& T = scene.table.X_BF;
  const double yaw = 2.0 * std::atan2(T.orientation.z, T.orientation.w);
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  Rect2 r{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Outline& o : outs) {
    const double dx = o.cx - T.position_m.x;
    const double dy = o.cy - T.position_m.y;
    const double lx = c * dx + s * dy;
    const double ly = -s * dx + c * dy;
    const double ex = rect_extent(o, c, s);
    const double ey = rect_extent(o, -s, c);
    r.x_min_m = std::min(r.x_min_m, lx - ex);
    r.x_max_m = std::max(r.x_max_m, lx + ex);
    r.y_min_m = std::min(r.y_min_m, ly - ey);
    r.y_max_m = std::max(r.y_max_m, ly + ey);
  }
  return r;
}

// The bin's outer outline.
Outline bin_outline(const Fixture& bin) {
  Outline o;
  o.circle = false;
  o.cx = bin.X_BF.position_m.x;
  o.cy = bin.X_BF.position_m.y;
  o.hx = bin.size_m.x / 2;
  o.hy = bin.size_m.y / 2;
  o.yaw = 2.0 * std::atan2(bin.X_BF.orientation.z, bin.X_BF.orientation.w);
  return o;
}

double clearance_to_bin(const Scene& scene, const std::vector<Outline>& outs) {
  if (!scene.bin) return std::numeric_limits<double>::infinity();
  const Outline bin = bin_outline(*scene.bin);
  double best = std::numeric_limits<double>::infinity();
  for (const Outline& o : outs) best = std::min(best, clearance(o, bin));
  return best;
}

double clearance_between(const std::vector<Outline>& a, const std::vector<Outline>& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const Outline& x : a)
    for (const Outline& y : b) best = std::min(best, clearance(x, y));
  return best;
}

// The footprint's reach in B's x and y about O at a yaw.
Rect2 footprint_box(const ObjectClass& cls, double yaw) {
  const std::vector<Outline> outs = outlines(cls, {cls.class_id, 0.0, 0.0, yaw});
  Rect2 r{0, 0, 0, 0};
  bool first = true;
  for (const Outline& o : outs) {
    const double ex = rect_extent(o, 1, 0);
    const double ey = rect_extent(o, 0, 1);
    if (first) {
      r = {o.cx - ex, o.cx + ex, o.cy - ey, o.cy + ey};
      first = false;
    } else {
      r.x_min_m = std::min(r.x_min_m, o.cx - ex);
      r.x_max_m = std::max(r.x_max_m, o.cx + ex);
      r.y_min_m = std::min(r.y_min_m, o.cy - ey);
      r.y_max_m = std::max(r.y_max_m, o.cy + ey);
    }
  }
  return r;
}

std::string describe(const ObjectClass& cls) { return "object " + std::to_string(cls.class_id) + " (" + cls.label + ")"; }

std::string rect_text(const Rect2& r) {
  return "x " + num(r.x_min_m) + " ... " + num(r.x_max_m) + " m, y " + num(r.y_min_m) + " ... " + num(r.y_max_m) + " m";
}

}  // namespace

const char* placement_mode_name(PlacementMode mode) {
  switch (mode) {
    case PlacementMode::kNone: return "none";
    case PlacementMode::kExplicit: return "explicit";
    case PlacementMode::kPaperPosition: return "paper_position";
    case PlacementMode::kGraspRegion: return "grasp_region";
    case PlacementMode::kRandom: return "random";
  }
  return "?";
}

std::string off_table_reason(const Scene& scene, const ObjectClass& cls, double x_m, double y_m, double yaw_rad) {
  const Rect2 reach = table_frame_extent(scene, outlines(cls, {cls.class_id, x_m, y_m, yaw_rad}));
  const double hx = scene.table.size_m.x / 2;
  const double hy = scene.table.size_m.y / 2;
  if (reach.x_min_m >= -hx && reach.x_max_m <= hx && reach.y_min_m >= -hy && reach.y_max_m <= hy) return "";
  const Vec3& c = scene.table.X_BF.position_m;
  return describe(cls) + " at (" + num(x_m) + ", " + num(y_m) +
         ") m is not on the table: its footprint reaches beyond the table top (" +
         rect_text({c.x - hx, c.x + hx, c.y - hy, c.y + hy}) + ")";
}

double footprint_clearance(const ObjectClass& a, const Placed& pa, const ObjectClass& b, const Placed& pb) {
  return clearance_between(outlines(a, pa), outlines(b, pb));
}

PlaceResult place_random(const Scene& scene, const ScatterSpec& scatter, std::uint64_t seed) {
  PlaceResult result;
  std::vector<const ObjectClass*> pool;
  for (const int id : scatter.classes) {
    const ObjectClass* cls = scene.catalogue.find(id);
    if (cls == nullptr) {
      result.error = "scatter: object " + std::to_string(id) + " is not in the catalogue";
      return result;
    }
    pool.push_back(cls);
  }
  if (scatter.count_min < 0 || scatter.count_max < scatter.count_min) {
    result.error = "scatter: bad count range [" + std::to_string(scatter.count_min) + ", " +
                   std::to_string(scatter.count_max) + "]";
    return result;
  }
  if (static_cast<std::size_t>(scatter.count_max) > pool.size()) {
    result.error = "scatter: cannot place " + std::to_string(scatter.count_max) + " objects from " +
                   std::to_string(pool.size()) + " classes (each class is placed at most once)";
    return result;
  }
  detail::Rng rng(seed);
  const ObjectClass* failed = nullptr;
  int tried_count = 0;
  for (int restart = 0; restart < std::max(1, scatter.restarts); ++restart) {
    const int n = scatter.count_min + static_cast<int>(rng.below(
                                          static_cast<std::uint64_t>(scatter.count_max - scatter.count_min + 1)));
    tried_count = n;
    std::vector<const ObjectClass*> chosen = pool;
    for (std::size_t i = chosen.size(); i > 1; --i) std::swap(chosen[i - 1], chosen[rng.below(i)]);
    chosen.resize(static_cast<std::size_t>(n));
    // The big ones first: they are the hard ones to fit.
    std::stable_sort(chosen.begin(), chosen.end(),
                     [](const ObjectClass* a, const ObjectClass* b) { return a->radius_m > b->radius_m; });
    std::vector<Placed> placed;
    std::vector<std::vector<Outline>> placed_outlines;
    failed = nullptr;
    for (const ObjectClass* cls : chosen) {
      bool done = false;
      for (int attempt = 0; attempt < std::max(1, scatter.attempts) && !done; ++attempt) {
        const double yaw = rng.uniform(-std::numbers::pi, std::numbers::pi);
        const Rect2 fp = footprint_box(*cls, yaw);
        const double x_lo = scatter.area.x_min_m - fp.x_min_m;
        const double x_hi = scatter.area.x_max_m - fp.x_max_m;
        const double y_lo = scatter.area.y_min_m - fp.y_min_m;
        const double y_hi = scatter.area.y_max_m - fp.y_max_m;
        const double ux = rng.uniform(0.0, 1.0);
        const double uy = rng.uniform(0.0, 1.0);
        if (x_lo > x_hi || y_lo > y_hi) continue;  // too big at this yaw
        const Placed p{cls->class_id, x_lo + (x_hi - x_lo) * ux, y_lo + (y_hi - y_lo) * uy, yaw};
        const std::vector<Outline> outs = outlines(*cls, p);
        if (!off_table_reason(scene, *cls, p.x_m, p.y_m, p.yaw_rad).empty()) continue;
        if (clearance_to_bin(scene, outs) < scatter.min_gap_m) continue;
        bool free = true;
        for (const auto& other : placed_outlines) {
          if (clearance_between(outs, other) < scatter.min_gap_m) {
            free = false;
            break;
          }
        }
        if (!free) continue;
        placed.push_back(p);
        placed_outlines.push_back(outs);
        done = true;
      }
      if (!done) {
        failed = cls;
        break;
      }
    }
    if (failed == nullptr) {
      result.objects = std::move(placed);
      return result;
    }
  }
  result.error = "cannot place " + std::to_string(tried_count) + " objects without overlap in " +
                 rect_text(scatter.area) + " with a " + num(scatter.min_gap_m) + " m gap: " + describe(*failed) +
                 " found no free spot (" + std::to_string(std::max(1, scatter.restarts)) + " scenes tried, " +
                 std::to_string(std::max(1, scatter.attempts)) + " positions per object)";
  return result;
}

PlaceResult place(const Scene& scene, const PlacementSpec& spec, const ScatterSpec& scatter) {
  PlaceResult result;
  switch (spec.mode) {
    case PlacementMode::kNone:
      return result;
    case PlacementMode::kRandom:
      return place_random(scene, scatter, spec.seed);
    case PlacementMode::kExplicit: {
      for (const ExplicitPlacement& e : spec.objects) {
        const ObjectClass* cls = scene.catalogue.find(e.class_id);
        if (cls == nullptr) {
          result.error = "object " + std::to_string(e.class_id) + " is not in the catalogue";
          return result;
        }
        if (std::string why = off_table_reason(scene, *cls, e.x_m, e.y_m, e.yaw_rad); !why.empty()) {
          result.error = why;
          return result;
        }
        result.objects.push_back({e.class_id, e.x_m, e.y_m, e.yaw_rad});
      }
      return result;
    }
    case PlacementMode::kPaperPosition: {
      const ObjectClass* cls = scene.catalogue.find(spec.object);
      if (cls == nullptr) {
        result.error = "paper_position: object " + std::to_string(spec.object) + " is not in the catalogue";
        return result;
      }
      if (spec.position < 1 || spec.position > static_cast<int>(scene.paper_positions.size())) {
        result.error = "paper_position: position " + std::to_string(spec.position) + " is not one of 1 ... " +
                       std::to_string(scene.paper_positions.size());
        return result;
      }
      const Vec3& p = scene.paper_positions[static_cast<std::size_t>(spec.position - 1)];
      if (std::string why = off_table_reason(scene, *cls, p.x, p.y, spec.yaw_rad); !why.empty()) {
        result.error = why;
        return result;
      }
      result.objects.push_back({cls->class_id, p.x, p.y, spec.yaw_rad});
      return result;
    }
    case PlacementMode::kGraspRegion: {
      const ObjectClass* cls = scene.catalogue.find(spec.object);
      if (cls == nullptr) {
        result.error = "grasp_region: object " + std::to_string(spec.object) + " is not in the catalogue";
        return result;
      }
      if (spec.region < 1 || spec.region > static_cast<int>(scene.grasp_regions.size())) {
        result.error = "grasp_region: region " + std::to_string(spec.region) + " is not one of 1 ... " +
                       std::to_string(scene.grasp_regions.size());
        return result;
      }
      const Rect2& area = scene.grasp_regions[static_cast<std::size_t>(spec.region - 1)];
      detail::Rng rng(spec.seed);
      for (int attempt = 0; attempt < 100; ++attempt) {
        const double yaw = rng.uniform(-std::numbers::pi, std::numbers::pi);
        const Rect2 fp = footprint_box(*cls, yaw);
        const double ux = rng.uniform(0.0, 1.0);
        const double uy = rng.uniform(0.0, 1.0);
        const double x_lo = area.x_min_m - fp.x_min_m;
        const double x_hi = area.x_max_m - fp.x_max_m;
        const double y_lo = area.y_min_m - fp.y_min_m;
        const double y_hi = area.y_max_m - fp.y_max_m;
        if (x_lo > x_hi || y_lo > y_hi) continue;
        const Placed p{cls->class_id, x_lo + (x_hi - x_lo) * ux, y_lo + (y_hi - y_lo) * uy, yaw};
        if (!off_table_reason(scene, *cls, p.x_m, p.y_m, p.yaw_rad).empty()) continue;
        result.objects.push_back(p);
        return result;
      }
      result.error = "grasp_region: " + describe(*cls) + " does not fit in region " + std::to_string(spec.region) +
                     " (" + rect_text(area) + ") on the table";
      return result;
    }
  }
  return result;
}

}  // namespace pipekit::sim
