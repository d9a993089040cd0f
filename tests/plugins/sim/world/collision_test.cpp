// The exact contact test behind knocking over (GJK on support functions), against independent
// references: the separating-axis theorem for two boxes, and dense point samples for a box and a
// frustum, over seeded random configurations.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "collision.hpp"

namespace pipekit::sim::detail {
namespace {

using Eigen::Vector3d;

Eigen::Isometry3d random_pose(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
  X.translation() = Vector3d(u(rng), u(rng), u(rng)) * spread;
  return X;
}

// Separating-axis test for two boxes: 15 axes.
bool sat_boxes(const Convex& a, const Convex& b) {
  const Eigen::Matrix3d Ra = a.X.linear();
  const Eigen::Matrix3d Rb = b.X.linear();
  const Vector3d t = b.X.translation() - a.X.translation();
  std::vector<Vector3d> axes;
  for (int i = 0; i < 3; ++i) {
    axes.push_back(Ra.col(i));
    axes.push_back(Rb.col(i));
    for (int j = 0; j < 3; ++j) axes.push_back(Ra.col(i).cross(Rb.col(j)));
  }
  for (const Vector3d& axis : axes) {
    if (axis.norm() < 1e-9) continue;
    const Vector3d n = axis.normalized();
    double ra = 0;
    double rb = 0;
    for (int i = 0; i < 3; ++i) {
      ra += a.half[i] * std::abs(Ra.col(i).dot(n));
      rb += b.half[i] * std::abs(Rb.col(i).dot(n));
    }
    if (std::abs(t.dot(n)) > ra + rb) return false;
  }
  return true;
}

TEST(Collision, BoxesAgreeWithTheSeparatingAxisTest) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> size(0.005, 0.1);
  int hits = 0;
  for (int i = 0; i < 5000; ++i) {
    const Convex a = box_shape(random_pose(rng, 0.08), Vector3d(size(rng), size(rng), size(rng)));
    const Convex b = box_shape(random_pose(rng, 0.08), Vector3d(size(rng), size(rng), size(rng)));
    const bool expected = sat_boxes(a, b);
    ASSERT_EQ(intersects(a, b), expected) << "case " << i;
    ASSERT_EQ(intersects(b, a), expected) << "case " << i;
    hits += expected ? 1 : 0;
  }
  EXPECT_GT(hits, 500);
  EXPECT_LT(hits, 4500);
}

double point_box_distance(const Convex& box, const Vector3d& p) {
  const Vector3d local = box.X.inverse() * p;
  const Vector3d q = (local.cwiseAbs() - box.half).cwiseMax(0.0);
  return q.norm();
}

TEST(Collision, BoxAndFrustumAgreeWithDenseSamples) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> size(0.005, 0.1);
  std::uniform_real_distribution<double> radius(0.0, 0.05);
  int decided = 0;
  for (int i = 0; i < 200; ++i) {  // 200 random pairs, 2.2 million point tests (600 took a minute in the sanitizer build)
    const Convex box = box_shape(random_pose(rng, 0.08), Vector3d(size(rng), size(rng), size(rng)));
    Convex f;
    f.kind = Convex::Kind::kFrustum;
    f.X = random_pose(rng, 0.08);
    f.radius_bottom = radius(rng);
    f.radius_top = radius(rng) + 0.002;
    f.height = size(rng);
    // Sample the frustum's volume: rings at 31 heights and 5 radii, 72 points each.
    double nearest = 1e9;
    for (int k = 0; k <= 30; ++k) {
      const double z = f.height * k / 30;
      const double r_max = f.radius_bottom + (f.radius_top - f.radius_bottom) * k / 30;
      for (int s = 0; s <= 4; ++s) {
        const double r = r_max * s / 4;
        for (int j = 0; j < 72; ++j) {
          const double a = 2 * M_PI * j / 72;
          nearest = std::min(nearest, point_box_distance(box, f.X * Vector3d(r * std::cos(a), r * std::sin(a), z)));
        }
      }
    }
    const bool got = intersects(box, f);
    // Clear-cut cases only: a sample inside the box, or every sample well clear of it (no point of the
    // frustum is more than ~3.5 mm from a sample).
    if (nearest == 0.0) {
      ASSERT_TRUE(got) << "case " << i;
      ++decided;
    } else if (nearest > 0.006) {
      ASSERT_FALSE(got) << "case " << i;
      ++decided;
    }
  }
  EXPECT_GT(decided, 150);
}

TEST(Collision, SweptBoxHitsWhatItPassesThrough) {
  Convex wall = box_shape(Eigen::Isometry3d::Identity(), Vector3d(0.01, 0.2, 0.2));
  Convex finger;
  finger.kind = Convex::Kind::kSweptBox;
  finger.half = Vector3d(0.004, 0.01, 0.05);
  finger.X = Eigen::Isometry3d(Eigen::Translation3d(-0.02, 0, 0));
  finger.X_end = Eigen::Isometry3d(Eigen::Translation3d(0.02, 0, 0));
  EXPECT_TRUE(intersects(finger, wall)) << "neither end touches, the step between them does";
  finger.kind = Convex::Kind::kBox;
  EXPECT_FALSE(intersects(finger, wall));
}

}  // namespace
}  // namespace pipekit::sim::detail
