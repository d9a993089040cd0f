#include "collision.hpp"

#include <array>
#include <cmath>

#include "pipekit/types/eigen.hpp"

namespace pipekit::sim::detail {
namespace {

using Eigen::Vector3d;

Vector3d box_support(const Eigen::Isometry3d& X, const Vector3d& half, const Vector3d& d) {
  const Vector3d local = X.linear().transpose() * d;
  const Vector3d corner(local.x() >= 0 ? half.x() : -half.x(), local.y() >= 0 ? half.y() : -half.y(),
                        local.z() >= 0 ? half.z() : -half.z());
  return X * corner;
}

// The support of A - B (the Minkowski difference), whose containing the origin means A and B meet.
Vector3d minkowski(const Convex& a, const Convex& b, const Vector3d& d) { return support(a, d) - support(b, -d); }

Vector3d triple(const Vector3d& a, const Vector3d& b, const Vector3d& c) { return a.cross(b).cross(c); }

constexpr double kTiny = 1e-18;

// One step of GJK: reduces the simplex to the feature nearest the origin and sets the next search
// direction. `pts` holds the simplex with the newest point last. True when the origin is enclosed.
bool do_simplex(std::array<Vector3d, 4>& pts, int& n, Vector3d& d) {
  const auto line = [&](const Vector3d a, const Vector3d b) -> bool {  // by value: pts is rewritten
    const Vector3d ab = b - a;
    const Vector3d ao = -a;
    if (ab.dot(ao) > 0) {
      pts[0] = b;
      pts[1] = a;
      n = 2;
      d = triple(ab, ao, ab);
      if (d.squaredNorm() < kTiny) return true;  // the origin is on the segment
    } else {
      pts[0] = a;
      n = 1;
      d = ao;
    }
    return false;
  };
  const auto triangle = [&](const Vector3d a, const Vector3d b, const Vector3d c) -> bool {
    const Vector3d ab = b - a;
    const Vector3d ac = c - a;
    const Vector3d ao = -a;
    const Vector3d abc = ab.cross(ac);
    if (abc.cross(ac).dot(ao) > 0) {
      if (ac.dot(ao) > 0) {
        pts[0] = c;
        pts[1] = a;
        n = 2;
        d = triple(ac, ao, ac);
        return d.squaredNorm() < kTiny;
      }
      return line(a, b);
    }
    if (ab.cross(abc).dot(ao) > 0) return line(a, b);
    const double side = abc.dot(ao);
    if (std::abs(side) < kTiny) return true;  // the origin is in the triangle's plane, inside it
    if (side > 0) {
      pts[0] = c;
      pts[1] = b;
      pts[2] = a;
      d = abc;
    } else {
      pts[0] = b;
      pts[1] = c;
      pts[2] = a;
      d = -abc;
    }
    n = 3;
    return false;
  };

  if (n == 2) return line(pts[1], pts[0]);
  if (n == 3) return triangle(pts[2], pts[1], pts[0]);
  // Tetrahedron, a newest: the origin is on a's side of the old triangle; look at the three faces
  // through a, each with its normal turned away from the vertex it does not hold.
  const Vector3d a = pts[3];
  const Vector3d b = pts[2];
  const Vector3d c = pts[1];
  const Vector3d e = pts[0];
  const auto outside = [&](const Vector3d& p, const Vector3d& q, const Vector3d& r, const Vector3d& s) {
    Vector3d normal = (q - p).cross(r - p);
    if (normal.dot(s - p) > 0) normal = -normal;
    return normal.dot(-p) > 0;
  };
  if (outside(a, b, c, e)) return triangle(a, b, c);
  if (outside(a, c, e, b)) return triangle(a, c, e);
  if (outside(a, e, b, c)) return triangle(a, e, b);
  return true;
}

}  // namespace

Vector3d support(const Convex& shape, const Vector3d& d) {
  switch (shape.kind) {
    case Convex::Kind::kBox:
      return box_support(shape.X, shape.half, d);
    case Convex::Kind::kSweptBox: {
      const Vector3d p = box_support(shape.X, shape.half, d);
      const Vector3d q = box_support(shape.X_end, shape.half, d);
      return p.dot(d) >= q.dot(d) ? p : q;
    }
    case Convex::Kind::kFrustum: {
      const Vector3d local = shape.X.linear().transpose() * d;
      const double radial = std::hypot(local.x(), local.y());
      Vector3d bottom = Vector3d::Zero();
      Vector3d top(0, 0, shape.height);
      if (radial > 1e-12) {
        const double ux = local.x() / radial;
        const double uy = local.y() / radial;
        bottom = Vector3d(shape.radius_bottom * ux, shape.radius_bottom * uy, 0.0);
        top = Vector3d(shape.radius_top * ux, shape.radius_top * uy, shape.height);
      }
      return shape.X * (bottom.dot(local) >= top.dot(local) ? bottom : top);
    }
  }
  return shape.X.translation();
}

Vector3d centre(const Convex& shape) {
  switch (shape.kind) {
    case Convex::Kind::kFrustum:
      return shape.X * Vector3d(0, 0, shape.height / 2);
    case Convex::Kind::kSweptBox:
      return (shape.X.translation() + shape.X_end.translation()) / 2;
    case Convex::Kind::kBox:
      break;
  }
  return shape.X.translation();
}

double bounding_radius(const Convex& shape) {
  switch (shape.kind) {
    case Convex::Kind::kFrustum: {
      const double r = std::max(shape.radius_bottom, shape.radius_top);
      return std::hypot(r, shape.height / 2);
    }
    case Convex::Kind::kSweptBox:
      return shape.half.norm() + (shape.X_end.translation() - shape.X.translation()).norm() / 2;
    case Convex::Kind::kBox:
      break;
  }
  return shape.half.norm();
}

bool intersects(const Convex& a, const Convex& b) {
  const Vector3d ca = centre(a);
  const Vector3d cb = centre(b);
  if ((ca - cb).norm() > bounding_radius(a) + bounding_radius(b)) return false;

  Vector3d d = cb - ca;
  if (d.squaredNorm() < kTiny) d = Vector3d::UnitX();
  std::array<Vector3d, 4> pts;
  pts[0] = minkowski(a, b, d);
  int n = 1;
  d = -pts[0];
  if (d.squaredNorm() < kTiny) return true;
  for (int iteration = 0; iteration < 64; ++iteration) {
    const Vector3d p = minkowski(a, b, d);
    if (p.dot(d) < 0) return false;  // the origin lies beyond the farthest point: separated
    pts[static_cast<std::size_t>(n)] = p;
    ++n;
    if (do_simplex(pts, n, d)) return true;
    if (d.squaredNorm() < kTiny) return true;
  }
  return true;  // no separating direction found: they touch within round-off
}

Convex part_shape(const Primitive& part, const Eigen::Isometry3d& X_BO) {
  Convex c;
  c.X = X_BO * to_eigen(part.X_OP);
  if (part.kind == ShapeKind::kBox) {
    c.kind = Convex::Kind::kBox;
    c.half = to_eigen(part.size_m) / 2;
  } else {
    c.kind = Convex::Kind::kFrustum;
    c.radius_bottom = part.radius_bottom_m;
    c.radius_top = part.radius_top_m;
    c.height = part.height_m;
  }
  return c;
}

Convex box_shape(const Eigen::Isometry3d& X, const Vector3d& size) {
  Convex c;
  c.kind = Convex::Kind::kBox;
  c.X = X;
  c.half = size / 2;
  return c;
}

}  // namespace pipekit::sim::detail
