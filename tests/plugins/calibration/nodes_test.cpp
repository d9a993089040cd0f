// The plugin's nodes through the SDK harness: what they emit and how they refuse bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "harness_util.hpp"
#include "pipekit/calibration/view.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/eigen.hpp"
#include "pipekit/types/robot.hpp"
#include "synthetic.hpp"

namespace pipekit::calibration {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using pipekit::test_support::configure_error;
using pipekit::test_support::ran_ok;
using pipekit::testing::HarnessOptions;
using pipekit::testing::NodeHarness;

class Nodes : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/pipekit-calib-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

CameraInfo pinhole() {
  CameraInfo c = testing::test_camera();
  c.distortion = {};
  return c;
}

TEST_F(Nodes, TheDetectorGivesCornersAndPoseWithTheCamerasInfoAndSaysWhyWithout) {
  const BoardSpec b;
  const Eigen::Isometry3d X = testing::facing_pose(b, 0.2, -0.3, 0.4, 0.0, 0.0, 0.9);
  HarnessOptions o;
  o.latched_inputs = {"info"};
  NodeHarness h("chessboard_detector", "{squares: [11, 8], square_mm: 30}", o);
  RgbdCameraInfo info;
  info.color = pinhole();
  h.push("info", info, Timestamp(0));
  h.push("image", testing::to_image(testing::render_board(b, pinhole(), X)), Timestamp(10));
  h.push("image", testing::to_image(cv::Mat(960, 1280, CV_8UC1, cv::Scalar(90))), Timestamp(20));
  ASSERT_TRUE(ran_ok(h.run()));
  const auto views = h.values<ChessboardView>("view");
  ASSERT_EQ(views.size(), 2U);
  EXPECT_TRUE(views[0].found);
  EXPECT_TRUE(views[0].has_pose) << views[0].reason;
  EXPECT_EQ(views[0].source, "frame 0");
  EXPECT_EQ(views[0].corners_px.size(), 70U);
  EXPECT_LT((to_eigen(views[0].X_C_board).translation() - X.translation()).norm(), 1e-3);
  EXPECT_LT(views[0].pose_rms_px, 0.3);
  EXPECT_FALSE(views[1].found);
  EXPECT_EQ(views[1].source, "frame 1");
  EXPECT_EQ(views[1].reason, "no 10x7 inner-corner chessboard (11x8 squares) found");
}

TEST_F(Nodes, TheDetectorWithoutIntrinsicsGivesCornersOnly) {
  const BoardSpec b;
  NodeHarness h("chessboard_detector", "{}");
  h.push("image", testing::to_image(testing::render_board(b, pinhole(), testing::facing_pose(b, 0, 0.2, 0, 0, 0, 0.9))),
         Timestamp(10));
  ASSERT_TRUE(ran_ok(h.run()));
  const auto views = h.values<ChessboardView>("view");
  ASSERT_EQ(views.size(), 1U);
  EXPECT_TRUE(views[0].found);
  EXPECT_FALSE(views[0].has_pose);
  EXPECT_EQ(views[0].reason, "no intrinsics: corners only");
}

TEST_F(Nodes, BadDetectorParametersAreClearErrors) {
  EXPECT_THAT(configure_error("chessboard_detector", "{squares: [11]}"),
              HasSubstr("parameter 'squares': give two numbers: [squares along x, squares along y]"));
  EXPECT_THAT(configure_error("chessboard_detector", "{squares: [2, 8]}"),
              HasSubstr("parameter 'squares': each count must be 3 ... 100 squares, got [2, 8]"));
  EXPECT_THAT(configure_error("chessboard_detector", "{intrinsics: " + (dir_ / "none.yml").string() + "}"),
              HasSubstr("parameter 'intrinsics': " + (dir_ / "none.yml").string() + ": cannot open the intrinsics file"));
}

TEST_F(Nodes, TheImageFolderReadsMatchingFilesInNameOrderAndRefusesEmptyOnes) {
  const BoardSpec b;
  cv::imwrite((dir_ / "b.png").string(), testing::render_board(b, pinhole(), testing::facing_pose(b, 0, 0.2, 0, 0, 0, 0.9)));
  cv::imwrite((dir_ / "a.png").string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
  std::ofstream(dir_ / "notes.txt") << "x";
  HarnessOptions o;
  NodeHarness h("calibration_images", "{folder: " + dir_.string() + ", pattern: \"*.png\"}", o);
  ASSERT_TRUE(ran_ok(h.run()));
  EXPECT_EQ(h.values<std::string>("name"), (std::vector<std::string>{"a.png", "b.png"}));
  const auto images = h.values<Image>("image");
  ASSERT_EQ(images.size(), 2U);
  EXPECT_EQ(images[0].format, PixelFormat::kBgr8);
  EXPECT_EQ(images[1].format, PixelFormat::kGray8);
  EXPECT_EQ(images[1].width, 1280);
  const auto ts = pipekit::test_support::timestamps_ns(h.outputs("image"));
  EXPECT_LT(ts[0], ts[1]);
  EXPECT_THAT(configure_error("calibration_images", "{folder: " + dir_.string() + ", pattern: \"*.jpg\"}"),
              HasSubstr("parameter 'pattern': no file in '" + dir_.string() + "' matches '*.jpg'"));
  EXPECT_THAT(configure_error("calibration_images", "{folder: " + (dir_ / "nope").string() + "}"),
              HasSubstr("parameter 'folder': '" + (dir_ / "nope").string() + "' is not a folder"));
  std::ofstream(dir_ / "c.png") << "not a png";
  NodeHarness bad("calibration_images", "{folder: " + dir_.string() + "}");
  const Status s = bad.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("cannot read the image '" + (dir_ / "c.png").string() + "'"));
}

TEST_F(Nodes, TheIntrinsicsCalibratorRefusesTooFewViewsAtTheEnd) {
  NodeHarness h("intrinsics_calibrator", "{output: " + (dir_ / "i.yaml").string() + ", min_views: 3}");
  ChessboardView v;
  v.source = "left01.jpg";
  v.reason = "no board";
  h.push("view", v, Timestamp(1));
  v.source = "left02.jpg";
  h.push("view", v, Timestamp(2));
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("cannot calibrate: only 0 of 2 views show the board; at least 3 are needed "
                                     "(skipped: left01.jpg: no board; left02.jpg: no board)"));
  EXPECT_FALSE(fs::exists(dir_ / "i.yaml"));
}

TEST_F(Nodes, TheIntrinsicsCalibratorWritesItsReportAndComparesWithTheCamerasInfo) {
  const BoardSpec b;
  const CameraInfo truth = testing::test_camera();
  std::mt19937 rng(1);
  HarnessOptions o;
  o.latched_inputs = {"info"};
  NodeHarness h("intrinsics_calibrator", "{output: " + (dir_ / "i.yaml").string() + ", min_views: 5}", o);
  RgbdCameraInfo info;
  info.color = truth;
  h.push("info", info, Timestamp(0));
  for (int k = 0; k < 8; ++k)
    h.push("view",
           testing::project_view(b, truth, testing::facing_pose(b, 0.4 * std::sin(k), 0.4 * std::cos(k), 0.3 * k,
                                                                0.1 * std::sin(2 * k), 0.05, 0.8),
                                 0.05, rng, "v" + std::to_string(k)),
           Timestamp(10 + k));
  ASSERT_TRUE(ran_ok(h.run()));
  const auto cams = h.values<CameraInfo>("camera");
  ASSERT_EQ(cams.size(), 1U);
  EXPECT_NEAR(cams[0].fx, truth.fx, 0.01 * truth.fx);
  std::ifstream f(dir_ / "i.yaml");
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("reference: the camera's published color intrinsics"));
}

TEST_F(Nodes, BadHandEyeParametersAreClearErrors) {
  const std::string out = "output: " + (dir_ / "c.yaml").string();
  EXPECT_THAT(configure_error("hand_eye_calibrator", "{" + out + ", method: tsai}"),
              HasSubstr("parameter 'method': method 'tsai' is not offered: OpenCV 4.6's CALIB_HAND_EYE_TSAI gives "
                        "wrong results"));
  EXPECT_THAT(configure_error("hand_eye_calibrator", "{" + out + ", methods: [park, tsai]}"),
              HasSubstr("parameter 'methods': method 'tsai' is not offered"));
  EXPECT_THAT(configure_error("hand_eye_calibrator", "{" + out + ", tool_xyz_m: [0, 0]}"),
              HasSubstr("parameter 'tool_xyz_m': give 3 numbers [x, y, z] in metres"));
}

TEST_F(Nodes, TheHandEyeCalibratorNeedsTheRobotsState) {
  HarnessOptions o;
  o.latched_inputs = {"state"};
  NodeHarness h("hand_eye_calibrator", "{output: " + (dir_ / "c.yaml").string() + "}", o);
  ChessboardView v;
  h.push("view", v, Timestamp(1));
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("no robot state arrived: 1 views could not be paired with a robot pose"));
}

TEST_F(Nodes, TheHandEyeCalibratorRefusesTooFewPoses) {
  HarnessOptions o;
  o.latched_inputs = {"state"};
  NodeHarness h("hand_eye_calibrator", "{output: " + (dir_ / "c.yaml").string() + ", min_poses: 15}", o);
  ChessboardView v;
  v.source = "frame 0";
  v.reason = "no board";
  h.push("state", RobotState{}, Timestamp(0));
  h.push("view", v, Timestamp(1));
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("cannot calibrate: only 0 robot poses with the board seen; at least 15 are needed"));
  EXPECT_FALSE(fs::exists(dir_ / "c.yaml"));
}

}  // namespace
}  // namespace pipekit::calibration
