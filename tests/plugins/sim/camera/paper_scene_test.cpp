// The camera against the real sim_world resource and the paper scene (configs/scenes/paper.yaml): the
// camera file's pose sees every object of the scene, from the distances the paper measured.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstring>

#include "pipekit/testing/harness.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/eigen.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"
#include "scenes.hpp"

namespace pipekit::sim {
namespace {

using pipekit::testing::HarnessOptions;
using pipekit::testing::NodeHarness;

HarnessOptions paper_world(const std::string& extra = "") {
  HarnessOptions o;
  o.resources_yaml = "{world: {type: sim_world, params: {scene: " + std::string(PIPEKIT_SOURCE_DIR) +
                     "/configs/scenes/paper.yaml" + (extra.empty() ? "" : ", " + extra) + "}}}";
  return o;
}

/// The nearest return within 3 px of where the point p_B (base frame) lands in the depth image.
int nearest_depth_mm(const Image& depth, const RgbdCameraInfo& info, const Pose& X_BC, const Eigen::Vector3d& p_B,
                     double* z_D) {
  const Eigen::Vector3d p_D = (to_eigen(X_BC) * to_eigen(info.X_CD)).inverse() * p_B;
  *z_D = p_D.z();
  const int u = static_cast<int>(std::lround(info.depth.fx * p_D.x() / p_D.z() + info.depth.cx));
  const int v = static_cast<int>(std::lround(info.depth.fy * p_D.y() / p_D.z() + info.depth.cy));
  int nearest = 1 << 30;
  for (int y = std::max(v - 3, 0); y <= std::min(v + 3, depth.height - 1); ++y)
    for (int x = std::max(u - 3, 0); x <= std::min(u + 3, depth.width - 1); ++x) {
      std::uint16_t d = 0;
      std::memcpy(&d, depth.row(y) + 2 * x, 2);
      if (d > 0) nearest = std::min<int>(nearest, d);
    }
  return nearest;
}

// The default scene: 20 objects on a 4 x 5 grid. The camera looks along -x, as the paper's does, so
// each object hides part of those behind it in its row; the row's front object is in full view.
TEST(PaperScene, TheDefaultSceneIsInViewAndTheFrontRowIsUnoccluded) {
  NodeHarness h("sim_kinect", "{camera: " + testing::camera_file() + ", frames: 1}", paper_world());
  const Status s = h.run();
  ASSERT_TRUE(s.is_ok()) << s.message();
  const GroundTruth gt = h.values<GroundTruth>("ground_truth").at(0);
  const Image depth = h.values<Image>("depth").at(0);
  const RgbdCameraInfo info = h.values<RgbdCameraInfo>("info").at(0);
  ASSERT_EQ(gt.objects.size(), 20U);
  const Eigen::Isometry3d X_CB = to_eigen(gt.X_BC).inverse();
  int front = 0, visible = 0;
  for (const GroundTruthObject& o : gt.objects) {
    SCOPED_TRACE(o.label);
    const Eigen::Vector3d mid_B = to_eigen(o.X_BO) * Eigen::Vector3d(0, 0, 0.5 * o.height_m);
    const Eigen::Vector3d mid_C = X_CB * mid_B;
    EXPECT_GT(mid_C.z(), 0.9);
    EXPECT_LT(mid_C.z(), 1.45);
    visible += o.visible_fraction > 0.0;
    EXPECT_GE(o.box.x1, 0.0F);
    EXPECT_LE(o.box.x2, 1920.0F);
    EXPECT_GE(o.box.y1, 0.0F);
    EXPECT_LE(o.box.y2, 1080.0F);
    bool in_front = true;
    for (const GroundTruthObject& other : gt.objects)
      if (std::abs(other.X_BO.position_m.y - o.X_BO.position_m.y) < 0.05 &&
          other.X_BO.position_m.x > o.X_BO.position_m.x)
        in_front = false;
    if (!in_front) continue;
    ++front;
    EXPECT_GT(o.visible_fraction, 0.99);
    EXPECT_GT(o.box.width(), 40.0F);
    EXPECT_GT(o.box.height(), 90.0F);
    // The depth camera measures the object's surface, in front of its axis.
    double z_D = 0;
    const int d = nearest_depth_mm(depth, info, gt.X_BC, mid_B, &z_D);
    EXPECT_LT(d, 1000.0 * z_D + 10.0);
    EXPECT_GT(d, 1000.0 * z_D - 80.0);
  }
  EXPECT_EQ(front, 5);
  EXPECT_GE(visible, 15);
}

// One object alone at each of the paper's four localisation positions: in full view, about 1.2 m away
// (rendered small: the camera's pose is what matters here).
TEST(PaperScene, AnObjectAtEachPaperPositionIsInFullView) {
  for (int position = 1; position <= 4; ++position) {
    SCOPED_TRACE(position);
    NodeHarness h("sim_kinect", "{camera: " + testing::small_camera() + ", frames: 1, color_noise_sigma: 0}",
                  paper_world("placement: paper_position, object: 1, position: " + std::to_string(position)));
    const Status s = h.run();
    ASSERT_TRUE(s.is_ok()) << s.message();
    const GroundTruth gt = h.values<GroundTruth>("ground_truth").at(0);
    ASSERT_EQ(gt.objects.size(), 1U);
    EXPECT_DOUBLE_EQ(gt.objects[0].visible_fraction, 1.0);
    const Eigen::Vector3d mid_B = to_eigen(gt.objects[0].X_BO) * Eigen::Vector3d(0, 0, 0.5 * gt.objects[0].height_m);
    double z_D = 0;
    const int d =
        nearest_depth_mm(h.values<Image>("depth").at(0), h.values<RgbdCameraInfo>("info").at(0), gt.X_BC, mid_B, &z_D);
    EXPECT_GT(z_D, 0.95);
    EXPECT_LT(z_D, 1.40);
    EXPECT_LT(d, 1000.0 * z_D + 10.0);
    EXPECT_GT(d, 1000.0 * z_D - 80.0);
  }
}

TEST(PaperScene, ScatteringEveryFrameGivesANewSceneEachFrame) {
  NodeHarness h("sim_kinect", "{camera: " + testing::camera_file() + ", frames: 2, seed: 4, scatter_every: 1}",
                paper_world());
  const Status s = h.run();
  ASSERT_TRUE(s.is_ok()) << s.message();
  const auto gt = h.values<GroundTruth>("ground_truth");
  ASSERT_EQ(gt.size(), 2U);
  ASSERT_FALSE(gt[0].objects.empty());
  bool moved = false;
  for (const GroundTruthObject& a : gt[0].objects)
    for (const GroundTruthObject& b : gt[1].objects)
      if (a.id == b.id && (a.X_BO.position_m.x != b.X_BO.position_m.x || a.X_BO.position_m.y != b.X_BO.position_m.y))
        moved = true;
  EXPECT_TRUE(moved || gt[0].objects.size() != gt[1].objects.size());
}

}  // namespace
}  // namespace pipekit::sim
