// The renderer's geometry: points land where the published camera models say, ground-truth boxes and
// visible fractions agree with the rendered pixels, the chessboard is detectable, frames repeat.

#include "pipekit/sim/kinect/renderer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "pipekit/types/eigen.hpp"
#include "scenes.hpp"

namespace pipekit::sim {
namespace {

using testing::box_object;
using testing::can_object;
using testing::paper_camera;
using testing::pose;
using testing::table_scene;

ColorSwitches flat_color() { return {false, 0.0, 0.0}; }

/// Centroid of the pixels where `pred(x, y)` holds; count in n.
template <class Pred>
Eigen::Vector2d centroid(int w, int h, Pred pred, int& n) {
  Eigen::Vector2d sum(0, 0);
  n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (pred(x, y)) {
        sum += Eigen::Vector2d(x, y);
        ++n;
      }
  return n > 0 ? Eigen::Vector2d(sum / n) : sum;
}

std::uint16_t at16(const Image& im, int x, int y) {
  std::uint16_t v = 0;
  std::memcpy(&v, im.row(y) + 2 * x, 2);
  return v;
}

/// Pinhole + Brown-Conrady, written out here from CameraInfo's documented model.
Eigen::Vector2d pinhole(const CameraInfo& c, const Eigen::Vector3d& p) {
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double r2 = x * x + y * y;
  const auto& d = c.distortion;
  const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
  return {c.fx * xd + c.cx, c.fy * yd + c.cy};
}

TEST(KinectRenderer, AKnownPointProjectsWhereBothPublishedCameraModelsSay) {
  KinectRenderer& r = testing::paper_renderer();
  const RgbdCameraInfo& info = r.config().info;
  const Eigen::Isometry3d X_BC = to_eigen(r.config().X_BC);
  const Eigen::Isometry3d X_BD = X_BC * to_eigen(info.X_CD);
  // Small thin plates floating above the table, facing the colour camera (so that only their front
  // face shows), away from the image centre too (where the depth camera's distortion matters). The
  // front face's centre is the known point.
  for (const Eigen::Vector3d& c_B :
       {Eigen::Vector3d(0.65, 0.45, 0.12), Eigen::Vector3d(0.5, 0.2, 0.2), Eigen::Vector3d(0.82, 0.72, 0.1)}) {
    WorldSnapshot w = table_scene();
    Eigen::Isometry3d X_BO = X_BC;
    X_BO.translation() = c_B;
    w.objects.push_back(box_object(7, pose(X_BO), 0.05, 0.05, 0.002));
    RenderedFrame f;
    r.render_color(w, 1, 0, flat_color(), f);
    r.render_depth(w, 1, 0, DepthNoiseSwitches::none(), f);

    const Eigen::Vector2d uv_C = pinhole(info.color, X_BC.inverse() * c_B);
    int n = 0;
    const Eigen::Vector2d m_C = centroid(
        f.labels.width, f.labels.height, [&](int x, int y) { return at16(f.labels, x, y) == 7; }, n);
    ASSERT_GT(n, 100);
    EXPECT_NEAR(m_C.x(), uv_C.x(), 0.3) << c_B.transpose();
    EXPECT_NEAR(m_C.y(), uv_C.y(), 0.3) << c_B.transpose();

    // In depth: the plate is the pixels well in front of the table.
    const Eigen::Vector3d c_D = X_BD.inverse() * c_B;
    const Eigen::Vector2d uv_D = pinhole(info.depth, c_D);
    const Eigen::Vector3d below_D = X_BD.inverse() * Eigen::Vector3d(c_B.x(), c_B.y(), 0.0);
    const double threshold_mm = 500.0 * (c_D.z() + below_D.z());
    const Eigen::Vector2d m_D = centroid(
        f.depth.width, f.depth.height,
        [&](int x, int y) {
          const std::uint16_t d = at16(f.depth, x, y);
          return d > 0 && d < threshold_mm && std::hypot(x - uv_D.x(), y - uv_D.y()) < 14;
        },
        n);
    ASSERT_GT(n, 20);
    EXPECT_NEAR(m_D.x(), uv_D.x(), 0.5) << c_B.transpose();
    EXPECT_NEAR(m_D.y(), uv_D.y(), 0.5) << c_B.transpose();
    // And the plate's mean depth is its centre's z in the depth camera (depth is linear across the
    // face).
    double sum_mm = 0;
    int k = 0;
    for (int y = 0; y < f.depth.height; ++y)
      for (int x = 0; x < f.depth.width; ++x) {
        const std::uint16_t d = at16(f.depth, x, y);
        if (d > 0 && d < threshold_mm && std::hypot(x - uv_D.x(), y - uv_D.y()) < 14) sum_mm += d, ++k;
      }
    EXPECT_NEAR(sum_mm / k, 1000.0 * c_D.z(), 0.5) << c_B.transpose();
  }
}

TEST(KinectRenderer, GroundTruthBoxesAndVisibleFractionsMatchTheRenderedMasks) {
  KinectRenderer& r = testing::paper_renderer();
  WorldSnapshot w = table_scene();
  // A can behind a box (seen from the camera at x = 1.75), a lone can, and one on the far side of the table.
  w.objects.push_back(can_object(11, pose(0.55, 0.45, 0.0), 0.033, 0.12));
  w.objects.push_back(box_object(12, pose(0.70, 0.44, 0.0), 0.06, 0.05, 0.08, {40, 200, 60}));
  w.objects.push_back(can_object(13, pose(0.6, 0.2, 0.0), 0.035, 0.2, {230, 30, 30}));
  RenderedFrame all;
  r.render_color(w, 3, 0, flat_color(), all);
  ASSERT_EQ(all.ground_truth.objects.size(), 3U);
  for (std::size_t k = 0; k < w.objects.size(); ++k) {
    const int id = w.objects[k].id;
    // The box of the labelled pixels.
    int x1 = 1 << 30, y1 = 1 << 30, x2 = -1, y2 = -1;
    std::int64_t visible = 0;
    for (int y = 0; y < all.labels.height; ++y)
      for (int x = 0; x < all.labels.width; ++x)
        if (at16(all.labels, x, y) == id) {
          x1 = std::min(x1, x), y1 = std::min(y1, y), x2 = std::max(x2, x + 1), y2 = std::max(y2, y + 1);
          ++visible;
        }
    const GroundTruthObject& g = all.ground_truth.objects[k];
    EXPECT_EQ(g.id, id);
    EXPECT_EQ(g.box.x1, x1);
    EXPECT_EQ(g.box.y1, y1);
    EXPECT_EQ(g.box.x2, x2);
    EXPECT_EQ(g.box.y2, y2);
    // Unoccluded: the same object alone on the table.
    WorldSnapshot alone = table_scene();
    alone.objects.push_back(w.objects[k]);
    RenderedFrame one;
    r.render_color(alone, 3, 0, flat_color(), one);
    std::int64_t alone_px = 0;
    for (int y = 0; y < one.labels.height; ++y)
      for (int x = 0; x < one.labels.width; ++x) alone_px += at16(one.labels, x, y) == id;
    EXPECT_NEAR(g.visible_fraction, static_cast<double>(visible) / static_cast<double>(alone_px), 1e-12);
    EXPECT_DOUBLE_EQ(one.ground_truth.objects[0].visible_fraction, 1.0);

    // Independently of the label buffer: the pixels that change when the object is taken away.
    WorldSnapshot without = w;
    without.objects.erase(without.objects.begin() + static_cast<std::ptrdiff_t>(k));
    RenderedFrame rest;
    r.render_color(without, 3, 0, flat_color(), rest);
    int dx1 = 1 << 30, dy1 = 1 << 30, dx2 = -1, dy2 = -1;
    for (int y = 0; y < all.color.height; ++y)
      for (int x = 0; x < all.color.width; ++x)
        if (std::memcmp(all.color.row(y) + 3 * x, rest.color.row(y) + 3 * x, 3) != 0)
          dx1 = std::min(dx1, x), dy1 = std::min(dy1, y), dx2 = std::max(dx2, x + 1), dy2 = std::max(dy2, y + 1);
    EXPECT_EQ(g.box.x1, dx1);
    EXPECT_EQ(g.box.y1, dy1);
    EXPECT_EQ(g.box.x2, dx2);
    EXPECT_EQ(g.box.y2, dy2);
  }
  // The can at x = 0.55 stands behind the box: partly hidden; the others are not.
  EXPECT_GT(all.ground_truth.objects[0].visible_fraction, 0.2);
  EXPECT_LT(all.ground_truth.objects[0].visible_fraction, 0.9);
  EXPECT_DOUBLE_EQ(all.ground_truth.objects[1].visible_fraction, 1.0);
  EXPECT_DOUBLE_EQ(all.ground_truth.objects[2].visible_fraction, 1.0);
}

TEST(KinectRenderer, AnObjectOutOfViewHasNoBoxAndZeroVisibility) {
  KinectRenderer r(paper_camera(), 1);
  WorldSnapshot w = table_scene();
  w.objects.push_back(can_object(5, pose(3.0, 0.45, 0.0), 0.03, 0.1));  // behind the camera
  RenderedFrame f;
  r.render_color(w, 0, 4, flat_color(), f);
  ASSERT_EQ(f.ground_truth.objects.size(), 1U);
  EXPECT_EQ(f.ground_truth.frame, 4U);
  EXPECT_EQ(f.ground_truth.objects[0].visible_fraction, 0.0);
  EXPECT_EQ(f.ground_truth.objects[0].box.width(), 0.0F);
}

TEST(KinectRenderer, OpenCvFindsTheChessboardCornersWhereTheyAre) {
  KinectRenderer& r = testing::paper_renderer();
  WorldSnapshot w = table_scene();
  Chessboard cb;  // the paper's: 11 x 8 squares of 30 mm
  // Facing the camera, about a metre in front of it, tilted a little.
  const Eigen::Isometry3d X_BC = to_eigen(r.config().X_BC);
  Eigen::Isometry3d X_C_board = Eigen::Isometry3d::Identity();
  X_C_board.linear() =
      (Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  X_C_board.translation() = Eigen::Vector3d(-0.15, -0.1, 1.0);
  cb.X_B_board = to_pose(X_BC * X_C_board);
  w.chessboard = cb;
  RenderedFrame f;
  r.render_color(w, 9, 0, ColorSwitches{}, f);  // lit, with sensor noise
  cv::Mat bgr(f.color.height, f.color.width, CV_8UC3, f.color.mutable_data(), f.color.stride);
  std::vector<cv::Point2f> corners;
  ASSERT_TRUE(cv::findChessboardCorners(bgr, cv::Size(cb.cols - 1, cb.rows - 1), corners));
  ASSERT_EQ(corners.size(), 70U);
  // Each found corner lies on one of the true corners' projections.
  const CameraInfo& c = r.config().info.color;
  for (const cv::Point2f& p : corners) {
    double best = 1e9;
    for (int j = 0; j < cb.rows - 1; ++j)
      for (int i = 0; i < cb.cols - 1; ++i) {
        const Eigen::Vector2d uv = pinhole(c, X_C_board * Eigen::Vector3d(i * cb.square_m, j * cb.square_m, 0));
        best = std::min(best, std::hypot(uv.x() - p.x, uv.y() - p.y));
      }
    EXPECT_LT(best, 1.0);
  }
}

TEST(KinectRenderer, TheSameSeedRepeatsAFrameBitForBitAndAnotherSeedDoesNot) {
  WorldSnapshot w = table_scene();
  w.objects.push_back(can_object(1, pose(0.6, 0.4, 0.0), 0.033, 0.12));
  w.objects.push_back(testing::waisted_object(2, pose(0.7, 0.6, 0.0)));
  KinectRenderer& two = testing::paper_renderer();
  KinectRenderer one(paper_camera(), 1);
  RenderedFrame a, b, c;
  ColorSwitches blurred;
  blurred.blur_sigma_px = 0.8;
  two.render_color(w, 42, 5, blurred, a);
  two.render_depth(w, 42, 5, {}, a);
  one.render_color(w, 42, 5, blurred, b);
  one.render_depth(w, 42, 5, {}, b);
  two.render_color(w, 43, 5, blurred, c);
  two.render_depth(w, 43, 5, {}, c);
  auto same = [](const Image& x, const Image& y) {
    return x.size_bytes() == y.size_bytes() && std::memcmp(x.data(), y.data(), x.size_bytes()) == 0;
  };
  EXPECT_TRUE(same(a.color, b.color));
  EXPECT_TRUE(same(a.depth, b.depth));
  EXPECT_FALSE(same(a.color, c.color));
  EXPECT_FALSE(same(a.depth, c.depth));
  // Another frame of the same seed differs too.
  RenderedFrame d;
  two.render_depth(w, 42, 6, {}, d);
  EXPECT_FALSE(same(a.depth, d.depth));
}

}  // namespace
}  // namespace pipekit::sim
