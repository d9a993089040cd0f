#pragma once
// Convex solids and an exact boolean intersection test between them (GJK on support functions): the
// gripper's finger and palm boxes, swept along one step of the arm, against the objects' boxes and
// frusta.

#include <Eigen/Geometry>

#include "pipekit/sim/world.hpp"

namespace pipekit::sim::detail {

struct Convex {
  enum class Kind : unsigned char { kBox, kFrustum, kSweptBox };
  Kind kind = Kind::kBox;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();      ///< the solid's frame in B
  Eigen::Isometry3d X_end = Eigen::Isometry3d::Identity();  ///< kSweptBox: the frame at the end of the step
  Eigen::Vector3d half = Eigen::Vector3d::Zero();           ///< kBox, kSweptBox: half extents
  double radius_bottom = 0.0;                               ///< kFrustum
  double radius_top = 0.0;
  double height = 0.0;
};

/// The point of the solid farthest along d.
[[nodiscard]] Eigen::Vector3d support(const Convex& shape, const Eigen::Vector3d& d);
/// A point inside the solid (its centre).
[[nodiscard]] Eigen::Vector3d centre(const Convex& shape);
/// Radius of a sphere about centre() holding the solid.
[[nodiscard]] double bounding_radius(const Convex& shape);
/// True when the two solids share a point (touching counts).
[[nodiscard]] bool intersects(const Convex& a, const Convex& b);

/// A part of an object at the object's pose.
[[nodiscard]] Convex part_shape(const Primitive& part, const Eigen::Isometry3d& X_BO);
/// A box of full extents `size` centred at X.
[[nodiscard]] Convex box_shape(const Eigen::Isometry3d& X, const Eigen::Vector3d& size);

}  // namespace pipekit::sim::detail
