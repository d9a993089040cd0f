// Zhang's method on synthetic corner sets with known intrinsics, its refusals, its report, and on real
// photographs: OpenCV's sample chessboards against OpenCV's published calibration of them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "pipekit/calibration/board.hpp"
#include "pipekit/calibration/intrinsics.hpp"
#include "synthetic.hpp"

namespace pipekit::calibration {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::facing_pose;
using testing::project_view;

// 15 views spread over tilts, turns and positions in the image.
std::vector<ChessboardView> synthetic_views(const BoardSpec& b, const CameraInfo& c, double noise_px, int n = 15) {
  std::mt19937 rng(7);
  std::vector<ChessboardView> views;
  for (int k = 0; k < n; ++k) {
    const double ax = 0.45 * std::sin(1.3 * k), ay = 0.45 * std::cos(0.9 * k), az = 0.4 * std::sin(0.7 * k);
    const double dx = 0.12 * std::sin(2.1 * k), dy = 0.09 * std::cos(1.7 * k);
    views.push_back(project_view(b, c, facing_pose(b, ax, ay, az, dx, dy, 0.7 + 0.1 * std::sin(k)), noise_px, rng,
                                 "view" + std::to_string(k)));
  }
  return views;
}

TEST(CalibrateIntrinsics, RecoversKnownIntrinsicsAndDistortionExactlyWithoutNoise) {
  const BoardSpec b;
  const CameraInfo truth = testing::test_camera();
  const IntrinsicsResult r = calibrate_intrinsics(synthetic_views(b, truth, 0.0), IntrinsicsFlags{}, 3);
  EXPECT_NEAR(r.camera.fx, truth.fx, 1e-3);
  EXPECT_NEAR(r.camera.fy, truth.fy, 1e-3);
  EXPECT_NEAR(r.camera.cx, truth.cx, 1e-3);
  EXPECT_NEAR(r.camera.cy, truth.cy, 1e-3);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(r.camera.distortion[i], truth.distortion[i], 5e-5) << i;
  EXPECT_LT(r.rms_px, 1e-3);
  EXPECT_EQ(r.views.size(), 15U);
  EXPECT_EQ(r.camera.width, 1280);
}

TEST(CalibrateIntrinsics, WithCornerNoiseTheErrorIsWithinItsStandardDeviation) {
  const BoardSpec b;
  const CameraInfo truth = testing::test_camera();
  const IntrinsicsResult r = calibrate_intrinsics(synthetic_views(b, truth, 0.2, 20), IntrinsicsFlags{}, 3);
  // OpenCV's RMS is per point: 0.2 px in each coordinate is 0.28 px.
  EXPECT_NEAR(r.rms_px, 0.2 * std::sqrt(2.0), 0.02);
  EXPECT_LT(std::abs(r.camera.fx - truth.fx) / truth.fx, 0.004);
  EXPECT_LT(std::abs(r.camera.fy - truth.fy) / truth.fy, 0.004);
  EXPECT_LT(std::abs(r.camera.fx - truth.fx), 4 * r.std_dev[0]);
  EXPECT_LT(std::abs(r.camera.cx - truth.cx), 4 * r.std_dev[2]);
  EXPECT_LT(std::abs(r.camera.cy - truth.cy), 4 * r.std_dev[3]);
  EXPECT_GT(r.std_dev[0], 0.0);
  EXPECT_NEAR(r.camera.distortion[0], truth.distortion[0], 0.01);
}

TEST(CalibrateIntrinsics, SkipsViewsWithoutTheBoardOrOfAnotherSizeAndSaysWhy) {
  const BoardSpec b;
  std::vector<ChessboardView> views = synthetic_views(b, testing::test_camera(), 0.0, 6);
  views[1].found = false;
  views[1].corners_px.clear();
  views[1].reason = "no 10x7 inner-corner chessboard (11x8 squares) found";
  views[3].image_width = 640;
  const IntrinsicsResult r = calibrate_intrinsics(views, IntrinsicsFlags{}, 3);
  EXPECT_EQ(r.views.size(), 4U);
  ASSERT_EQ(r.skipped.size(), 2U);
  EXPECT_EQ(r.skipped[0].source, "view1");
  EXPECT_EQ(r.skipped[0].reason, "no 10x7 inner-corner chessboard (11x8 squares) found");
  EXPECT_EQ(r.skipped[1].source, "view3");
  EXPECT_EQ(r.skipped[1].reason, "image size 640x960 differs from 1280x960 of view0");
}

TEST(CalibrateIntrinsics, RefusesTooFewViewsNamingTheSkippedOnes) {
  const BoardSpec b;
  std::vector<ChessboardView> views = synthetic_views(b, testing::test_camera(), 0.0, 4);
  views[0].found = false;
  views[0].reason = "no board";
  views[2].found = false;
  views[2].reason = "no board";
  try {
    (void)calibrate_intrinsics(views, IntrinsicsFlags{}, 3);
    FAIL() << "calibrated from 2 views";
  } catch (const CalibrationInputError& e) {
    EXPECT_STREQ(e.what(),
                 "only 2 of 4 views show the board; at least 3 are needed (skipped: view0: no board; view2: no board)");
  }
}

TEST(CalibrateIntrinsics, TheReportReadsBackAsIntrinsics) {
  char tmpl[] = "/tmp/pipekit-calib-XXXXXX";
  const fs::path dir = ::mkdtemp(tmpl);
  const BoardSpec b;
  std::vector<ChessboardView> views = synthetic_views(b, testing::test_camera(), 0.1, 8);
  views[5].found = false;
  views[5].reason = "no board";
  const IntrinsicsResult r = calibrate_intrinsics(views, IntrinsicsFlags{}, 3);
  const IntrinsicsComparison c = compare_intrinsics(r.camera, testing::test_camera(), "truth");
  write_intrinsics_report(dir / "sub" / "intrinsics.yaml", r, b, IntrinsicsFlags{}, {c});
  const CameraInfo back = load_intrinsics(dir / "sub" / "intrinsics.yaml");
  EXPECT_NEAR(back.fx, r.camera.fx, 1e-6);
  EXPECT_NEAR(back.cy, r.camera.cy, 1e-6);
  EXPECT_NEAR(back.distortion[1], r.camera.distortion[1], 1e-9);
  EXPECT_EQ(back.width, 1280);
  std::ifstream f(dir / "sub" / "intrinsics.yaml");
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("{source: view5, reason: no board}"));
  EXPECT_THAT(text, HasSubstr("{source: view7, rms_px: "));
  EXPECT_THAT(text, HasSubstr("reference: truth"));
  fs::remove_all(dir);
}

// OpenCV's sample photographs (Debian's opencv-doc): 9 x 6 inner corners, 25 mm squares; OpenCV's own
// calibration of them is left_intrinsics.yml beside them.
TEST(CalibrateIntrinsics, OpenCvSampleChessboardsAgreeWithOpenCvsPublishedCalibration) {
  const fs::path data = "/usr/share/doc/opencv-doc/examples/data";
  if (!fs::exists(data / "left_intrinsics.yml") || !fs::exists(data / "left01.jpg"))
    GTEST_SKIP() << "opencv-doc's sample images are not installed";
  BoardSpec b;
  b.cols = 10;
  b.rows = 7;
  b.square_m = 0.025;
  std::vector<ChessboardView> views;
  for (int k = 1; k <= 14; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "left%02d.jpg", k);
    if (!fs::exists(data / name)) continue;  // the set has no left10
    const cv::Mat img = cv::imread((data / name).string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(img.empty()) << name;
    DetectOptions o;
    o.fast_check = false;
    o.subpix_half_window_px = 11;  // OpenCV's calibration sample's cornerSubPix window (23 x 23)
    const CornerResult c = find_board_corners(img, b, o);
    ChessboardView v;
    v.source = name;
    v.image_width = img.cols;
    v.image_height = img.rows;
    v.board = b;
    v.found = c.found;
    v.reason = c.reason;
    for (const cv::Point2f& p : c.corners) v.corners_px.push_back({p.x, p.y});
    views.push_back(v);
  }
  ASSERT_EQ(views.size(), 13U);
  const IntrinsicsResult r = calibrate_intrinsics(views, IntrinsicsFlags{}, 10);
  EXPECT_EQ(r.views.size(), 13U) << (r.skipped.empty() ? "" : r.skipped[0].reason);
  const CameraInfo ref = load_intrinsics(data / "left_intrinsics.yml");
  EXPECT_NEAR(ref.fx, 535.916, 0.01);  // the file read right
  const IntrinsicsComparison cmp = compare_intrinsics(r.camera, ref, "left_intrinsics.yml");
  EXPECT_LT(cmp.worst_pct(), 0.5) << "fx " << r.camera.fx << " fy " << r.camera.fy << " cx " << r.camera.cx << " cy "
                                  << r.camera.cy;
  EXPECT_NEAR(r.rms_px, 0.409, 0.01);
}

}  // namespace
}  // namespace pipekit::calibration
