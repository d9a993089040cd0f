// pcl_depth_sampler on scenes ray-cast here with known answers: a cylinder and a box standing on the
// table, seen by a Kinect v2-like depth camera from the simulated cell's pose, with axial noise, flying
// pixels, holes and a range bias; the RANSAC and calibrated tables; registered depth; every flag and
// bad-input message; and a reduced accuracy check on the simulated cell (sim_world + sim_kinect).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "pipekit/testing/harness.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/eigen.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/vision.hpp"
#include "sim_cell.hpp"

namespace pipekit::depth::test {
namespace {

using ::testing::HasSubstr;
using pipekit::testing::NodeHarness;

// The simulated cell's camera pose (configs/calib/sim_cell.yaml) and Kinect v2 cameras.
Eigen::Isometry3d X_BC() {
  Eigen::Matrix3d R;
  R << 0.000000, 0.413803, -0.910366, 1.000000, 0.000000, 0.000000, 0.000000, -0.910366, -0.413803;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = Eigen::Vector3d(1.75, 0.45, 0.55);
  return X;
}

RgbdCameraInfo kinect() {
  RgbdCameraInfo i;
  i.color = {"color", 1920, 1080, 1059.4, 1068.3, 965.24, 523.77, {0, 0, 0, 0, 0}};
  i.depth = {"depth", 512, 424, 365.5, 365.5, 254.9, 205.4, {0, 0, 0, 0, 0}};
  i.X_CD.position_m = {-0.052, 0.0002, 0.0006};
  i.X_CD.orientation = {0.9999981, 0.000873, 0.001745, 0.0};
  i.depth_unit_m = 0.001;
  return i;
}

/// An upright object on the table: a cylinder (radius_m > 0) or a box (size_x, size_y, yaw).
struct Solid {
  Eigen::Vector2d axis_B{0.65, 0.45};
  double height_m = 0.1155;
  double radius_m = 0.0;  ///< > 0: a cylinder
  double size_x_m = 0.063, size_y_m = 0.040, yaw_rad = 0.0;
};

struct Noise {
  double sigma_mm = 0.0;       ///< axial Gaussian noise
  double flying = 0.0;         ///< probability that a pixel at a depth edge reads between the two sides
  double holes = 0.0;          ///< probability of a missing return
  double bias_mm = 0.0;        ///< every reading this much too long
  std::uint32_t seed = 1;
};

/// Ray parameter of the nearest hit of ray o + t r (base frame) with the solid, or +inf.
double hit(const Solid& s, double table_z, const Eigen::Vector3d& o, const Eigen::Vector3d& r) {
  double best = std::numeric_limits<double>::infinity();
  const double top = table_z + s.height_m;
  if (s.radius_m > 0) {
    // Side: |(o + t r - c)_xy| = R.
    const Eigen::Vector2d d(o.x() - s.axis_B.x(), o.y() - s.axis_B.y());
    const Eigen::Vector2d rr(r.x(), r.y());
    const double a = rr.squaredNorm(), b = 2 * d.dot(rr), c = d.squaredNorm() - s.radius_m * s.radius_m;
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      const double z = o.z() + t * r.z();
      if (t > 0 && z >= table_z && z <= top) best = std::min(best, t);
    }
    const double t = (top - o.z()) / r.z();  // the top disc
    const Eigen::Vector3d p = o + t * r;
    if (t > 0 && std::hypot(p.x() - s.axis_B.x(), p.y() - s.axis_B.y()) <= s.radius_m) best = std::min(best, t);
    return best;
  }
  // Box: slabs in the box's frame.
  const Eigen::Rotation2Dd R(s.yaw_rad);
  const Eigen::Vector2d ol = R.inverse() * (Eigen::Vector2d(o.x(), o.y()) - s.axis_B);
  const Eigen::Vector2d rl = R.inverse() * Eigen::Vector2d(r.x(), r.y());
  const double lo[3] = {-s.size_x_m / 2, -s.size_y_m / 2, table_z};
  const double hi[3] = {s.size_x_m / 2, s.size_y_m / 2, top};
  const double O[3] = {ol.x(), ol.y(), o.z()};
  const double D[3] = {rl.x(), rl.y(), r.z()};
  double t0 = -1e9, t1 = 1e9;
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(D[k]) < 1e-12) {
      if (O[k] < lo[k] || O[k] > hi[k]) return best;
      continue;
    }
    double a = (lo[k] - O[k]) / D[k], b = (hi[k] - O[k]) / D[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 <= t1 && t0 > 0) best = t0;
  return best;
}

/// The depth image (depth camera, z along its axis [mm]) of the table z = table_z with the solids, and
/// the tight colour box of each solid's visible depth points.
struct Scene {
  Image depth;
  std::vector<BoxPx> boxes;
};

Scene render(const std::vector<Solid>& solids, const Noise& noise = {}, double table_z = 0.0,
             const RgbdCameraInfo& info = kinect()) {
  const Eigen::Isometry3d X_CD = to_eigen(info.X_CD);
  const Eigen::Isometry3d X_BD = X_BC() * X_CD;
  const CameraInfo& dc = info.depth;
  std::vector<double> z(static_cast<std::size_t>(dc.width * dc.height), 0.0);
  std::vector<int> owner(z.size(), -1);
  for (int v = 0; v < dc.height; ++v)
    for (int u = 0; u < dc.width; ++u) {
      const Eigen::Vector3d r_D((u - dc.cx) / dc.fx, (v - dc.cy) / dc.fy, 1.0);
      const Eigen::Vector3d o = X_BD.translation(), r = X_BD.linear() * r_D;
      double t = r.z() < 0 ? (table_z - o.z()) / r.z() : std::numeric_limits<double>::infinity();
      int who = -1;
      for (std::size_t k = 0; k < solids.size(); ++k) {
        const double tk = hit(solids[k], table_z, o, r);
        if (tk < t) {
          t = tk;
          who = static_cast<int>(k);
        }
      }
      const std::size_t i = static_cast<std::size_t>(v) * dc.width + u;
      z[i] = std::isfinite(t) ? t * 1000.0 : 0.0;  // r_D has z = 1: t is the depth
      owner[i] = who;
    }
  std::mt19937 rng(noise.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  Scene s;
  s.depth = Image::allocate(dc.width, dc.height, PixelFormat::kGray16, "depth");
  std::vector<float> umin(solids.size(), 1e9F), umax(solids.size(), -1e9F), vmin(solids.size(), 1e9F),
      vmax(solids.size(), -1e9F);
  for (int v = 0; v < dc.height; ++v) {
    auto* row = reinterpret_cast<std::uint16_t*>(s.depth.mutable_row(v));
    for (int u = 0; u < dc.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * dc.width + u;
      double d = z[i];
      if (d <= 0) {
        row[u] = 0;
        continue;
      }
      if (owner[i] >= 0) {  // the object's colour box, from its ideal points
        const Eigen::Vector3d p_C = X_CD * (Eigen::Vector3d((u - dc.cx) / dc.fx, (v - dc.cy) / dc.fy, 1.0) * d * 1e-3);
        const float cu = static_cast<float>(info.color.fx * p_C.x() / p_C.z() + info.color.cx);
        const float cv = static_cast<float>(info.color.fy * p_C.y() / p_C.z() + info.color.cy);
        const auto k = static_cast<std::size_t>(owner[i]);
        umin[k] = std::min(umin[k], cu);
        umax[k] = std::max(umax[k], cu);
        vmin[k] = std::min(vmin[k], cv);
        vmax[k] = std::max(vmax[k], cv);
      }
      double lo = d, hi = d;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int uu = std::clamp(u + du, 0, dc.width - 1), vv = std::clamp(v + dv, 0, dc.height - 1);
          const double n = z[static_cast<std::size_t>(vv) * dc.width + uu];
          if (n > 0) {
            lo = std::min(lo, n);
            hi = std::max(hi, n);
          }
        }
      if (hi - lo > 40.0 && uni(rng) < noise.flying) d = lo + uni(rng) * (hi - lo);
      d += noise.bias_mm + noise.sigma_mm * gauss(rng);
      row[u] = uni(rng) < noise.holes ? 0 : static_cast<std::uint16_t>(std::lround(d));
    }
  }
  for (std::size_t k = 0; k < solids.size(); ++k)  // pixel centres at integers: box edges half a pixel out
    s.boxes.push_back({std::floor(umin[k] + 0.5F) - 1.0F, std::floor(vmin[k] + 0.5F) - 1.0F,
                       std::floor(umax[k] + 0.5F) + 2.0F, std::floor(vmax[k] + 0.5F) + 2.0F});
  return s;
}

Detections detections(const std::vector<BoxPx>& boxes) {
  Detections d;
  d.frame_id = "color";
  d.image_width = 1920;
  d.image_height = 1080;
  for (const BoxPx& b : boxes) {
    Detection x;
    x.class_id = 1;
    x.label = "object";
    x.score = 0.9F;
    x.box = b;
    d.items.push_back(x);
  }
  return d;
}

std::string calib() { return source_file("configs/calib/sim_cell.yaml"); }

struct Outcome {
  Status status;
  ObjectSamples samples;
};

Outcome run(const Detections& dets, const Image& depth, const std::string& params = "{}",
        const RgbdCameraInfo& info = kinect()) {
  NodeHarness h("pcl_depth_sampler", params);
  const Timestamp ts(1000);
  h.push("detections", dets, ts);
  h.push("depth", depth, ts);
  h.push("info", info, ts);
  Outcome r;
  r.status = h.run();
  if (r.status.is_ok()) r.samples = h.values<ObjectSamples>("samples").at(0);
  return r;
}

/// The sample's axis point in the base, and its error against the solid [mm].
Eigen::Vector3d in_base(const ObjectSample& s) { return X_BC() * to_eigen(s.p_C); }

/// tol_x_mm: along the view (base x). A box's axis along the view comes from its top face's far rim,
/// which the depth camera resolves to a row of pixels (docs/depth.md, "Known limits"): looser there.
void expect_on_axis(const ObjectSample& s, const Solid& solid, double tol_mm, double table_z = 0.0,
                    double tol_x_mm = -1.0) {
  ASSERT_TRUE(has_position(s.quality)) << s.reason;
  const Eigen::Vector3d p = in_base(s);
  EXPECT_NEAR(p.x(), solid.axis_B.x(), (tol_x_mm > 0 ? tol_x_mm : tol_mm) * 1e-3);
  EXPECT_NEAR(p.y(), solid.axis_B.y(), tol_mm * 1e-3);
  EXPECT_NEAR(s.top_height_m, solid.height_m, tol_mm * 1e-3);
  // The grasp point is half-way up the axis.
  EXPECT_NEAR(p.z(), table_z + 0.5 * s.top_height_m, 1e-4);
}

Solid can() {
  Solid s;
  s.radius_m = 0.033;
  s.height_m = 0.1155;
  s.axis_B = {0.62, 0.40};
  return s;
}

Solid tea_box() {
  Solid s;
  s.size_x_m = 0.080;
  s.size_y_m = 0.050;
  s.height_m = 0.180;
  s.yaw_rad = 0.0;  // square to the table's edges, as the paper's protocol places it
  s.axis_B = {0.75, 0.60};
  return s;
}

const Noise kKinectNoise{1.4, 0.5, 0.03, 0.0, 7};

// ---- geometry with known answers ----

TEST(PclDepthSampler, CylinderAxisAndTopWithoutNoise) {
  const Scene sc = render({can()});
  const Outcome r = run(detections(sc.boxes), sc.depth, "{calibration: " + calib() + "}");
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  ASSERT_EQ(r.samples.items.size(), 1U);
  EXPECT_EQ(r.samples.frame_id, "color");
  EXPECT_EQ(r.samples.items[0].quality, SampleQuality::kGood) << r.samples.items[0].reason;
  expect_on_axis(r.samples.items[0], can(), 1.0);
}

TEST(PclDepthSampler, CylinderAndBoxWithNoiseFlyingPixelsHolesAndRangeBias) {
  // Not the axis-facing surface: the visible side is up to a radius nearer the camera than the axis.
  Noise noise = kKinectNoise;
  noise.bias_mm = 4.2;  // the Kinect's range offset at 1.2 m
  const Scene sc = render({can(), tea_box()}, noise);
  const Outcome r = run(detections(sc.boxes), sc.depth, "{calibration: " + calib() + "}");
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  ASSERT_EQ(r.samples.items.size(), 2U);
  for (const ObjectSample& s : r.samples.items) EXPECT_EQ(s.quality, SampleQuality::kGood) << s.reason;
  expect_on_axis(r.samples.items[0], can(), 1.0);
  // The box's centre across the view is the middle of its top face's extent, which the flying pixels
  // at its edges fray: 2.5 mm. (The noisy simulated cell's figure, over many frames: docs/accuracy.md.)
  expect_on_axis(r.samples.items[1], tea_box(), 2.5, 0.0, 15.0);
  EXPECT_GT(r.samples.items[0].points, 100);
}

TEST(PclDepthSampler, WithoutRangeCorrectionTheBiasMovesThePointAlongTheRay) {
  Noise noise;
  noise.bias_mm = 5.0;
  const Scene sc = render({can()}, noise);
  const Outcome off = run(detections(sc.boxes), sc.depth, "{calibration: " + calib() + ", range_correction: false}");
  const Outcome on = run(detections(sc.boxes), sc.depth, "{calibration: " + calib() + "}");
  ASSERT_TRUE(off.status.is_ok() && on.status.is_ok());
  // The ray runs down and along -x: a long reading lands further along -x and lower.
  const Eigen::Vector3d p_off = in_base(off.samples.items[0]);
  EXPECT_LT(p_off.x() - can().axis_B.x(), -0.003);
  EXPECT_LT(off.samples.items[0].top_height_m - can().height_m, -0.001);
  expect_on_axis(on.samples.items[0], can(), 1.0);
}

TEST(PclDepthSampler, RansacTableGivesTheSameAxisAndHeight) {
  const double table_z = 0.02;  // a table top 20 mm above the calibrated one: RANSAC does not care
  const Scene sc = render({can(), tea_box()}, kKinectNoise, table_z);
  const Outcome r = run(detections(sc.boxes), sc.depth, "{table: ransac, calibration: " + calib() + "}");
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  for (const ObjectSample& s : r.samples.items) EXPECT_EQ(s.quality, SampleQuality::kGood) << s.reason;
  expect_on_axis(r.samples.items[0], can(), 1.0, table_z);
  expect_on_axis(r.samples.items[1], tea_box(), 1.0, table_z, 15.0);
}

TEST(PclDepthSampler, CalibratedTableAtItsConfiguredHeight) {
  const double table_z = 0.02;
  const Scene sc = render({can()}, kKinectNoise, table_z);
  const Outcome wrong = run(detections(sc.boxes), sc.depth, "{calibration: " + calib() + ", range_correction: false}");
  const Outcome right = run(detections(sc.boxes), sc.depth,
                        "{calibration: " + calib() + ", table_z_m: 0.02, range_correction: false}");
  ASSERT_TRUE(wrong.status.is_ok() && right.status.is_ok());
  EXPECT_NEAR(wrong.samples.items[0].top_height_m, can().height_m + table_z, 0.0015);
  expect_on_axis(right.samples.items[0], can(), 1.0, table_z);
}

TEST(PclDepthSampler, RegisteredDepthInputGivesTheSameAnswer) {
  const Scene sc = render({can(), tea_box()}, kKinectNoise);
  NodeHarness reg("depth_to_color", "{}");
  const Timestamp ts(1000);
  reg.push("depth", sc.depth, ts);
  reg.push("info", kinect(), ts);
  ASSERT_EQ(reg.run(), Status::ok());
  const Image registered = reg.values<Image>("registered").at(0);
  const Outcome r = run(detections(sc.boxes), registered, "{calibration: " + calib() + "}");
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  expect_on_axis(r.samples.items[0], can(), 1.5);
  expect_on_axis(r.samples.items[1], tea_box(), 1.5, 0.0, 15.0);
}

// ---- flags: no position, with the reason ----

TEST(PclDepthSampler, FlagsBoxesItCannotMeasure) {
  const Scene sc = render({can()});
  // No return anywhere: the box has no valid depth.
  const Image holes = Image::allocate(sc.depth.width, sc.depth.height, PixelFormat::kGray16, "depth");
  std::vector<BoxPx> boxes = {sc.boxes[0], {-5, 100, 50, 200}, {1900, 100, 1930, 200}, {300, 300, 300, 400},
                              {NAN, 0, 10, 10}, {100, 900, 180, 980}};
  const Outcome r = run(detections(boxes), sc.depth, "{calibration: " + calib() + "}");
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  ASSERT_EQ(r.samples.items.size(), 6U);
  EXPECT_EQ(r.samples.items[0].quality, SampleQuality::kGood) << r.samples.items[0].reason;
  for (int k : {1, 2, 3, 4}) {
    EXPECT_EQ(r.samples.items[k].quality, SampleQuality::kOutsideImage);
    EXPECT_TRUE(std::isnan(r.samples.items[k].p_C.x));
  }
  EXPECT_EQ(r.samples.items[1].reason, "the box [-5, 100, 50, 200] is not inside the 1920x1080 image");
  EXPECT_EQ(r.samples.items[3].reason, "the box [300, 300, 300, 400] is not inside the 1920x1080 image");
  // A box with nothing but table in it (bottom left of the image: table or nothing).
  const ObjectSample& bare = r.samples.items[5];
  EXPECT_EQ(bare.quality, SampleQuality::kNoDepth);
  EXPECT_TRUE(std::isnan(bare.p_C.x));
  EXPECT_TRUE(std::isnan(bare.top_height_m));

  const Outcome none = run(detections({sc.boxes[0]}), holes, "{calibration: " + calib() + "}");
  ASSERT_EQ(none.status, pipekit::Status::ok());
  EXPECT_EQ(none.samples.items[0].quality, SampleQuality::kNoDepth);
  EXPECT_EQ(none.samples.items[0].reason, "no valid depth in the box");
  EXPECT_TRUE(std::isnan(none.samples.items[0].p_C.z));
}

TEST(PclDepthSampler, TableOnlyAndTooSmallClusters) {
  const Scene empty = render({});
  // A box on the bare table, in the middle of the pick area.
  const BoxPx table_box{900, 500, 1000, 600};
  const Outcome r = run(detections({table_box}), empty.depth, "{calibration: " + calib() + "}");
  ASSERT_EQ(r.status, pipekit::Status::ok());
  EXPECT_EQ(r.samples.items[0].quality, SampleQuality::kNoDepth);
  EXPECT_THAT(r.samples.items[0].reason, ::testing::MatchesRegex("all [0-9]+ depth points in the box lie on the table"));
  // A 12 mm object: a handful of points, below min_cluster_points.
  Solid tiny;
  tiny.radius_m = 0.006;
  tiny.height_m = 0.03;
  const Scene sc = render({tiny});
  const Outcome t = run(detections(sc.boxes), sc.depth, "{calibration: " + calib() + ", min_cluster_points: 40}");
  ASSERT_EQ(t.status, pipekit::Status::ok());
  EXPECT_EQ(t.samples.items[0].quality, SampleQuality::kNoDepth);
  EXPECT_THAT(t.samples.items[0].reason,
              ::testing::MatchesRegex("the object's cluster has [0-9]+ points, fewer than 40 \\([0-9]+ depth points in "
                                      "the box, [0-9]+ on the table\\)"));
  EXPECT_TRUE(std::isnan(t.samples.items[0].p_C.x));
  // The same object with fewer required points: measured, its top face too small: "few points".
  const Outcome f = run(detections(sc.boxes), sc.depth,
                    "{calibration: " + calib() + ", min_cluster_points: 3, min_top_points: 200}");
  ASSERT_EQ(f.status, pipekit::Status::ok());
  EXPECT_EQ(f.samples.items[0].quality, SampleQuality::kFewPoints);
  EXPECT_THAT(f.samples.items[0].reason, ::testing::MatchesRegex("[0-9]+ points on the object's top face, fewer than 200"));
  EXPECT_FALSE(std::isnan(f.samples.items[0].p_C.x));
}

TEST(PclDepthSampler, RansacWithoutTableAroundTheBoxesGivesNoPositions) {
  const Scene sc = render({can()});
  Image only_box = Image::allocate(sc.depth.width, sc.depth.height, PixelFormat::kGray16, "depth");  // all 0
  const Outcome r = run(detections(sc.boxes), only_box, "{table: ransac, calibration: " + calib() + "}");
  ASSERT_EQ(r.status, pipekit::Status::ok());
  EXPECT_EQ(r.samples.items[0].quality, SampleQuality::kNoDepth);
  EXPECT_EQ(r.samples.items[0].reason, "no valid depth in the box");
  // Too few points around the boxes to fit the table to.
  const Image& inside = sc.depth;
  const Outcome ok = run(detections(sc.boxes), sc.depth, "{table: ransac, calibration: " + calib() + ", ring_px: 4}");
  ASSERT_EQ(ok.status, pipekit::Status::ok());
  const Outcome no_ring =
      run(detections(sc.boxes), inside, "{table: ransac, calibration: " + calib() + ", ring_px: 4, min_table_points: 100000}");
  ASSERT_EQ(no_ring.status, pipekit::Status::ok());
  EXPECT_EQ(no_ring.samples.items[0].quality, SampleQuality::kNoDepth);
  EXPECT_THAT(no_ring.samples.items[0].reason,
              ::testing::MatchesRegex("only [0-9]+ depth points around the boxes to fit the table to \\(100000 needed\\)"));
}

TEST(PclDepthSampler, ZeroDepthNeverBecomesAPoint) {
  // Holes everywhere but a sparse grid: the points used are only the valid ones.
  Noise n;
  n.holes = 0.3;
  const Scene sc = render({can()}, n);
  const Outcome r = run(detections(sc.boxes), sc.depth, "{calibration: " + calib() + "}");
  ASSERT_EQ(r.status, pipekit::Status::ok());
  const ObjectSample& s = r.samples.items[0];
  ASSERT_TRUE(has_position(s.quality)) << s.reason;
  EXPECT_TRUE(std::isfinite(s.p_C.x) && std::isfinite(s.p_C.y) && std::isfinite(s.p_C.z));
  expect_on_axis(s, can(), 2.0);
}

// ---- bad input: errors naming the problem ----

TEST(PclDepthSampler, BadInputIsAnError) {
  const Scene sc = render({can()});
  const Detections d = detections(sc.boxes);
  const std::string p = "{calibration: " + calib() + "}";
  Image gray8 = Image::allocate(512, 424, PixelFormat::kGray8, "depth");
  EXPECT_THAT(run(d, gray8, p).status.message(), HasSubstr("depth image is gray8, expected gray16"));
  Image odd = Image::allocate(640, 480, PixelFormat::kGray16, "depth");
  EXPECT_THAT(run(d, odd, p).status.message(),
              HasSubstr("depth image is 640x480: neither the depth camera's 512x424 (raw depth) nor the colour "
                        "camera's 1920x1080 (depth registered to colour)"));
  Detections small = d;
  small.image_width = 960;
  small.image_height = 540;
  EXPECT_THAT(run(small, sc.depth, p).status.message(),
              HasSubstr("the detections are for a 960x540 image, the colour camera is 1920x1080"));
  RgbdCameraInfo bad = kinect();
  bad.depth.fx = 0;
  EXPECT_THAT(run(d, sc.depth, p, bad).status.message(), HasSubstr("info.depth.fx is 0: must be > 0"));
  bad = kinect();
  bad.depth_unit_m = 0;
  EXPECT_THAT(run(d, sc.depth, p, bad).status.message(), HasSubstr("info.depth_unit_m is 0: must be > 0"));
}

TEST(PclDepthSampler, BadParametersAndCalibrationFilesAreConfigurationErrors) {
  auto error = [](const std::string& params) {
    try {
      NodeHarness h("pcl_depth_sampler", params);
      const Status st = h.run();
      return st.is_ok() ? std::string("no error") : st.message();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
  };
  EXPECT_THAT(error("{table: plane}"), HasSubstr("table"));
  EXPECT_THAT(error("{calibration: /nonexistent/cell.yaml}"),
              HasSubstr("/nonexistent/cell.yaml: cannot open the calibration file"));
  const std::string file = ::testing::TempDir() + "/pcl_bad_calib_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(file) << "X_BC:\n  position_m: [1, 2]\n  rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n";
  EXPECT_THAT(error("{calibration: " + file + "}"), HasSubstr(file + ":2:15: X_BC.position_m must be a list of 3 numbers [m]"));
  std::ofstream(file) << "camera: depth\nX_BC:\n  position_m: [1, 2, 3]\n  rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n";
  EXPECT_THAT(error("{calibration: " + file + "}"),
              HasSubstr("the calibration is of camera 'depth', the sampler's points are in the colour camera's frame 'color'"));
  EXPECT_THAT(error("{min_depth_mm: 900, max_depth_mm: 800}"), HasSubstr("must be above min_depth_mm"));
  EXPECT_THAT(error("{extent_percentile: 0.6}"), HasSubstr("extent_percentile"));
}

// ---- the simulated cell: a few objects of the paper's protocol, every depth error on ----

TEST(PclDepthSampler, SimulatedCellAccuracyOnAFewObjects) {
  // Round objects (a can, a bottle, the concave cup) at three of the four positions, and a box: the full
  // 20 x 4 sweep is tests/plugins/depth/sampler_accuracy (docs/depth.md).
  struct Case {
    int object, position;
    double tol_x_mm;  ///< boxes: the top face's far rim limits x (docs/depth.md, "Known limits")
  };
  const Case cases[] = {{1, 1, 3.0}, {6, 2, 3.0}, {13, 4, 3.0}, {11, 2, 6.0}};
  double ex = 0, ey = 0, eh = 0;
  for (const Case& c : cases) {
    const CellFrame f = render_cell(c.object, c.position, 3);
    const SampleError e = sample_error(f, "pcl_depth_sampler", "{calibration: " + calib() + "}");
    SCOPED_TRACE("object " + std::to_string(c.object) + " position " + std::to_string(c.position));
    ASSERT_TRUE(e.has_position) << e.reason;
    EXPECT_LT(std::fabs(e.dx_mm), c.tol_x_mm);
    EXPECT_LT(std::fabs(e.dy_mm), 2.0);
    EXPECT_LT(std::fabs(e.dh_mm), 2.0);
    if (c.tol_x_mm > 3.0) continue;
    ex += std::fabs(e.dx_mm) / 3;
    ey += std::fabs(e.dy_mm) / 3;
    eh += std::fabs(e.dh_mm) / 3;
  }
  EXPECT_LT(ex, 1.5);
  EXPECT_LT(ey, 1.0);
  EXPECT_LT(eh, 1.5);
  // The paper's sampler on the same frame: the visible surface, a radius in front of the axis.
  const SampleError centre = sample_error(render_cell(1, 1, 3), "center_depth_sampler", "{}");
  ASSERT_TRUE(centre.has_position);
  EXPECT_GT(centre.dx_mm, 15.0);
}

// The boxes of the grasping experiment, where it grasps them (grasp regions 3, nearest the robot and
// farthest from the camera, and 6): their axis along the view comes from the top face's far rim, found
// across holes and ragged rows (docs/depth.md). Before, the rim search stopped at the first hole: mean
// |x| 7.0 mm, worst 16 mm on these eight frames.
std::string known_boxes() {
  return "{calibration: " + calib() + ", box_labels: [juice_box, milk_box, tea_box, biscuit_box]}";
}

TEST(PclDepthSampler, BoxesInTheGraspRegionsAreCentredAlongTheView) {
  double sum_x = 0, worst_x = 0;
  int n = 0;
  for (int object : {10, 11, 12, 19})
    for (int region : {3, 6}) {
      const int seed = 1000 * object + 100 * region + 1;
      const SampleError e = sample_error(render_cell_in_region(object, region, seed, seed), "pcl_depth_sampler", known_boxes());
      SCOPED_TRACE("object " + std::to_string(object) + " region " + std::to_string(region));
      ASSERT_TRUE(e.has_position) << e.reason;
      EXPECT_LT(std::fabs(e.dy_mm), 5.0);
      EXPECT_LT(std::fabs(e.dh_mm), 3.0);
      sum_x += std::fabs(e.dx_mm);
      worst_x = std::max(worst_x, std::fabs(e.dx_mm));
      ++n;
    }
  EXPECT_LT(sum_x / n, 3.5);
  EXPECT_LT(worst_x, 6.0);
}

// A small box seen corner-on fits a circle about as well as a corner; the circle's centre is then off
// the box's axis. box_labels says which classes are boxes.
TEST(PclDepthSampler, BoxLabelsKeepAKnownBoxFromTheCircleFit) {
  for (const auto& [object, region, seed] : {std::tuple{10, 6, 10605}, std::tuple{19, 4, 19404}}) {
    const CellFrame f = render_cell_in_region(object, region, seed, seed);
    const SampleError by_points = sample_error(f, "pcl_depth_sampler", "{calibration: " + calib() + "}");
    const SampleError known = sample_error(f, "pcl_depth_sampler", known_boxes());
    SCOPED_TRACE("object " + std::to_string(object));
    ASSERT_TRUE(by_points.has_position && known.has_position);
    EXPECT_LT(std::fabs(known.dx_mm), 2.0);
    EXPECT_GT(std::fabs(by_points.dx_mm), std::fabs(known.dx_mm) + 3.0) << "the circle fit took it for round";
  }
}

}  // namespace
}  // namespace pipekit::depth::test

namespace pipekit::depth::test {
namespace {

// The closing direction of a box: across its narrower side, whatever its yaw; none for a can.
TEST(PclDepthSampler, ABoxGivesTheClosingDirectionAcrossItsNarrowerSide) {
  double worst_deg = 0.0;
  for (int yaw_deg = -180; yaw_deg < 180; yaw_deg += 15) {
    Solid box = tea_box();
    box.axis_B = {0.52, 0.30};
    box.yaw_rad = yaw_deg * M_PI / 180.0;
    const Scene sc = render({box, can()}, kKinectNoise);
    const Outcome r = run(detections(sc.boxes), sc.depth, "{calibration: " + calib() + "}");
    ASSERT_TRUE(r.status.is_ok()) << r.status.message();
    const ObjectSample& s = r.samples.items.at(0);
    ASSERT_TRUE(std::isfinite(s.grasp_axis_C.x)) << "yaw " << yaw_deg;
    const Eigen::Vector3d a_B = X_BC().linear() * to_eigen(s.grasp_axis_C);
    EXPECT_NEAR(a_B.z(), 0.0, 1e-6) << "horizontal";
    // The box's narrow side is along its own y axis.
    const Eigen::Vector2d across(-std::sin(box.yaw_rad), std::cos(box.yaw_rad));
    const double off_deg = std::acos(std::min(1.0, std::abs(across.dot(a_B.head<2>().normalized())))) * 180.0 / M_PI;
    EXPECT_LT(off_deg, 6.0) << "yaw " << yaw_deg;
    worst_deg = std::max(worst_deg, off_deg);
    EXPECT_FALSE(std::isfinite(r.samples.items.at(1).grasp_axis_C.x)) << "a can has no preferred direction";
  }
  EXPECT_LT(worst_deg, 6.0);
}

}  // namespace
}  // namespace pipekit::depth::test
