// The depth errors: statistics of the axial noise against Fankhauser et al.'s model, the bias, missing
// returns, flying pixels, lateral noise and multipath, each one switched on alone.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

#include "pipekit/sim/kinect/renderer.hpp"
#include "pipekit/types/eigen.hpp"
#include "scenes.hpp"

namespace pipekit::sim {
namespace {

using testing::box_object;
using testing::can_object;
using testing::paper_camera;
using testing::pose;
using testing::table_scene;

std::uint16_t at16(const Image& im, int x, int y) {
  std::uint16_t v = 0;
  std::memcpy(&v, im.row(y) + 2 * x, 2);
  return v;
}
std::uint16_t at16(const RenderedFrame& f, int x, int y) { return at16(f.depth, x, y); }

/// A 3 m x 3 m wall d_m in front of the depth camera, facing it, tilted by tilt_rad about the camera's y.
WorldSnapshot wall_in_front(const KinectRenderer& r, double d_m, double tilt_rad = 0.0, Material m = {}) {
  WorldSnapshot w = table_scene();
  w.table.X_BF.position_m.z = -20.0;  // out of the way, with the floor
  const Eigen::Isometry3d X_BD = to_eigen(r.X_BD());
  Eigen::Isometry3d X_DO = Eigen::Isometry3d::Identity();
  X_DO.translation() = Eigen::Vector3d(0, 0, d_m);
  X_DO.linear() = Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  ObjectState o = box_object(1, pose(X_BD * X_DO), 3.0, 3.0, 0.02);
  o.parts[0].X_OP = pose(0, 0, 0.01);
  o.parts[0].material = m;
  w.objects.push_back(o);
  return w;
}

DepthNoiseSwitches only(bool DepthNoiseSwitches::*which) {
  DepthNoiseSwitches s = DepthNoiseSwitches::none();
  s.*which = true;
  return s;
}

double model_sigma_mm(const DepthNoiseModel& n, double z, double theta) {
  const double ratio = theta / (M_PI / 2 - theta);
  return n.axial_a0_mm + n.axial_a1_mm_per_m * z + n.axial_a2_mm_per_m2 * z * z +
         n.axial_angle_mm * std::pow(z, 1.5) * ratio * ratio;
}

class AxialNoise : public ::testing::TestWithParam<double> {};

TEST_P(AxialNoise, MatchesTheModelsSigmaOnAPlaneFacingTheCamera) {
  const double d = GetParam();
  KinectRenderer& r = testing::paper_renderer();
  const WorldSnapshot w = wall_in_front(r, d);
  const CameraInfo& c = r.config().info.depth;
  const DepthNoiseModel& n = r.config().depth_noise;
  double sum = 0, sum2 = 0, model_var = 0;
  std::int64_t count = 0;
  for (std::uint64_t frame = 0; frame < 4; ++frame) {
    RenderedFrame f;
    r.render_depth(w, 11, frame, only(&DepthNoiseSwitches::axial), f);
    for (int y = 112; y < 312; ++y)
      for (int x = 156; x < 356; ++x) {
        const double e = at16(f.depth, x, y) - 1000.0 * d;
        sum += e;
        sum2 += e * e;
        const double theta = std::atan(std::hypot((x - c.cx) / c.fx, (y - c.cy) / c.fy));
        const double s = model_sigma_mm(n, d, theta);
        model_var += s * s;
        ++count;
      }
  }
  const double mean = sum / count;
  const double sigma = std::sqrt(sum2 / count - mean * mean);
  // Rounding to whole millimetres adds 1/12 mm^2.
  const double expected = std::sqrt(model_var / count + 1.0 / 12.0);
  EXPECT_NEAR(sigma, expected, 0.05 * expected) << "at " << d << " m";
  EXPECT_NEAR(mean, 0.0, 0.05);
  // The model itself: 1.3 mm at 1 m, 1.425 mm at 1.5 m on the optical axis.
  EXPECT_NEAR(model_sigma_mm(n, d, 0.0), d == 1.0 ? 1.3 : 1.425, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(OneAndOneAndAHalfMetres, AxialNoise, ::testing::Values(1.0, 1.5));

TEST(DepthNoise, BiasShiftsEveryPixelByTheConfiguredOffset) {
  KinectRenderer& r = testing::paper_renderer();
  RenderedFrame ideal, biased;
  const WorldSnapshot w = wall_in_front(r, 1.2);
  r.render_depth(w, 1, 0, DepthNoiseSwitches::none(), ideal);
  r.render_depth(w, 1, 0, only(&DepthNoiseSwitches::bias), biased);
  // 3 mm + 1 mm/m * 1.2 m.
  for (int y = 50; y < 374; y += 7)
    for (int x = 50; x < 462; x += 7) {
      ASSERT_EQ(at16(ideal, x, y), 1200);
      ASSERT_NEAR(at16(biased, x, y), 1204.2, 0.5);
    }
}

TEST(DepthNoise, MissingReturnsOnDarkGrazingAndGlossySurfaces) {
  KinectRenderer& r = testing::paper_renderer();
  const DepthNoiseSwitches missing = only(&DepthNoiseSwitches::missing_returns);
  auto zeros_in_centre = [&](const WorldSnapshot& w) {
    RenderedFrame f;
    r.render_depth(w, 2, 0, missing, f);
    int z = 0;
    for (int y = 180; y < 230; ++y)
      for (int x = 230; x < 280; ++x) z += at16(f.depth, x, y) == 0;
    return z;
  };
  Material matte;
  EXPECT_EQ(zeros_in_centre(wall_in_front(r, 1.2, 0.0, matte)), 0);
  Material black;
  black.ir_reflectivity = 0.0;
  EXPECT_EQ(zeros_in_centre(wall_in_front(r, 1.2, 0.0, black)), 2500);
  // Dim but not black: returns up close, none far away (the signal falls with z^2).
  Material dim;
  dim.ir_reflectivity = 0.1;
  EXPECT_EQ(zeros_in_centre(wall_in_front(r, 0.8, 0.0, dim)), 0);
  EXPECT_EQ(zeros_in_centre(wall_in_front(r, 1.6, 0.0, dim)), 2500);
  // Grazing: at 60 degrees every return comes back; at 80 (76 ... 84 across the patch) most do not.
  EXPECT_EQ(zeros_in_centre(wall_in_front(r, 1.2, 60 * M_PI / 180, matte)), 0);
  EXPECT_GT(zeros_in_centre(wall_in_front(r, 1.2, 80 * M_PI / 180, matte)), 1000);
  // Glossy, facing the camera: saturates in the middle.
  Material glossy;
  glossy.specularity = 1.0;
  EXPECT_EQ(zeros_in_centre(wall_in_front(r, 1.2, 0.0, glossy)), 2500);
}

TEST(DepthNoise, FlyingPixelsLieBetweenForegroundAndBackgroundOnlyAtEdges) {
  KinectRenderer& r = testing::paper_renderer();
  WorldSnapshot w = table_scene();
  w.objects.push_back(can_object(1, pose(0.6, 0.45, 0.0), 0.04, 0.2));
  RenderedFrame ideal, flying;
  r.render_depth(w, 5, 0, DepthNoiseSwitches::none(), ideal);
  r.render_depth(w, 5, 0, only(&DepthNoiseSwitches::flying_pixels), flying);
  int mixed = 0, changed = 0;
  const int W = ideal.depth.width, H = ideal.depth.height;
  for (int y = 1; y < H - 1; ++y)
    for (int x = 1; x < W - 1; ++x) {
      const int a = at16(ideal, x, y), b = at16(flying, x, y);
      if (a == b) continue;
      ++changed;
      int lo = 1 << 30, hi = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int v = at16(ideal, x + dx, y + dy);
          if (v == 0) continue;
          lo = std::min(lo, v), hi = std::max(hi, v);
        }
      ASSERT_GT(hi - lo, 40) << "a changed pixel away from an edge at " << x << "," << y;
      ASSERT_GE(b, lo - 1);
      ASSERT_LE(b, hi + 1);
      mixed += b > lo + 20 && b < hi - 20;
    }
  EXPECT_GT(changed, 30);
  EXPECT_GT(mixed, 10);
}

TEST(DepthNoise, LateralNoiseMovesEdgesButNotFlatSurfaces) {
  KinectRenderer& r = testing::paper_renderer();
  WorldSnapshot w = wall_in_front(r, 1.5);
  RenderedFrame flat;
  r.render_depth(w, 5, 0, only(&DepthNoiseSwitches::lateral), flat);
  for (int y = 20; y < 404; y += 3)
    for (int x = 20; x < 492; x += 3) ASSERT_EQ(at16(flat, x, y), 1500);
  w = table_scene();
  w.objects.push_back(can_object(1, pose(0.6, 0.45, 0.0), 0.04, 0.2));
  RenderedFrame ideal, lateral;
  r.render_depth(w, 5, 0, DepthNoiseSwitches::none(), ideal);
  r.render_depth(w, 5, 0, only(&DepthNoiseSwitches::lateral), lateral);
  int moved = 0;
  for (int y = 0; y < ideal.depth.height; ++y)
    for (int x = 0; x < ideal.depth.width; ++x) moved += std::abs(at16(ideal, x, y) - at16(lateral, x, y)) > 50;
  EXPECT_GT(moved, 20);  // the can's outline jitters
}

TEST(DepthNoise, MultipathMakesAConcaveWaistReadLongAndLeavesConvexPartsAlone) {
  KinectRenderer& r = testing::paper_renderer();
  WorldSnapshot w = table_scene();
  w.objects.push_back(testing::waisted_object(1, pose(0.6, 0.35, 0.0)));
  w.objects.push_back(can_object(2, pose(0.6, 0.6, 0.0), 0.035, 0.16));
  RenderedFrame ideal, mp;
  r.render_depth(w, 5, 0, DepthNoiseSwitches::none(), ideal);
  r.render_depth(w, 5, 0, only(&DepthNoiseSwitches::multipath), mp);
  int longer = 0, max_mm = 0;
  for (int y = 0; y < ideal.depth.height; ++y)
    for (int x = 0; x < ideal.depth.width; ++x) {
      const int e = at16(mp, x, y) - at16(ideal, x, y);
      ASSERT_GE(e, 0);
      ASSERT_LE(e, 41);
      longer += e >= 2;
      max_mm = std::max(max_mm, e);
    }
  EXPECT_GT(longer, 10);
  EXPECT_GE(max_mm, 3);
  // The can alone: nothing changes.
  WorldSnapshot can_only = table_scene();
  can_only.objects.push_back(w.objects[1]);
  RenderedFrame a, b;
  r.render_depth(can_only, 5, 0, DepthNoiseSwitches::none(), a);
  r.render_depth(can_only, 5, 0, only(&DepthNoiseSwitches::multipath), b);
  EXPECT_EQ(std::memcmp(a.depth.data(), b.depth.data(), a.depth.size_bytes()), 0);
}

TEST(DepthNoise, NothingIsReportedOutsideTheSensorsRange) {
  KinectRenderer& r = testing::paper_renderer();
  RenderedFrame f;
  r.render_depth(wall_in_front(r, 0.4), 1, 0, DepthNoiseSwitches::none(), f);
  for (int y = 0; y < f.depth.height; y += 5)
    for (int x = 0; x < f.depth.width; x += 5) ASSERT_EQ(at16(f.depth, x, y), 0);
}

}  // namespace
}  // namespace pipekit::sim
