// The detector's corner order and pose on rendered boards, and the intrinsics file readers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>

#include "pipekit/calibration/board.hpp"
#include "synthetic.hpp"

namespace pipekit::calibration {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::facing_pose;
using testing::render_board;

CameraInfo pinhole_camera() {
  CameraInfo c = testing::test_camera();
  c.distortion = {};
  return c;
}

// Every rendered pose, turned any way about the optical axis, gives the corners in board order (each
// within 0.25 px of its true projection) and the board's pose within 1 mm and 0.2 deg.
TEST(FindBoardCorners, GivesTheBoardOrderAndPoseWhicheverWayTheBoardIsTurned) {
  const BoardSpec b;  // 11 x 8 squares of 30 mm
  const CameraInfo c = pinhole_camera();
  DetectOptions o;
  for (double az : {0.0, 0.5 * M_PI, M_PI, -0.5 * M_PI, 2.8}) {
    for (double ax : {-0.3, 0.35}) {
      const Eigen::Isometry3d X = facing_pose(b, ax, 0.2, az, 0.02, -0.01, 0.8);
      const cv::Mat img = render_board(b, c, X);
      const CornerResult r = find_board_corners(img, b, o);
      ASSERT_TRUE(r.found) << "az " << az << " ax " << ax << ": " << r.reason;
      EXPECT_TRUE(r.reason.empty()) << r.reason;
      const std::vector<cv::Point3f> pts = board_points(b);
      ASSERT_EQ(r.corners.size(), pts.size());
      double worst = 0;
      for (std::size_t k = 0; k < pts.size(); ++k) {
        const Eigen::Vector2d uv = project(c, X * Eigen::Vector3d(pts[k].x, pts[k].y, 0));
        worst = std::max(worst, std::hypot(uv.x() - r.corners[k].x, uv.y() - r.corners[k].y));
      }
      EXPECT_LT(worst, 0.25) << "az " << az << " ax " << ax;
      double rms = 0;
      const Eigen::Isometry3d est = solve_board_pose(r.corners, b, c, rms);
      EXPECT_LT((est.translation() - X.translation()).norm(), 1e-3) << "az " << az;
      EXPECT_LT(rotation_angle(est.rotation(), X.rotation()) * 180 / M_PI, 0.2) << "az " << az;
      EXPECT_LT(rms, 0.3);
    }
  }
}

TEST(FindBoardCorners, ReportsABoardThatIsNotThere) {
  const BoardSpec b;
  const cv::Mat empty(480, 640, CV_8UC1, cv::Scalar(128));
  const CornerResult r = find_board_corners(empty, b, DetectOptions{});
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.reason, "no 10x7 inner-corner chessboard (11x8 squares) found");
  // A board of another size is not taken for this one.
  BoardSpec other;
  other.cols = 8;
  other.rows = 6;
  const cv::Mat img = render_board(other, pinhole_camera(), facing_pose(other, 0.1, 0.1, 0.0, 0.0, 0.0, 0.7));
  EXPECT_FALSE(find_board_corners(img, b, DetectOptions{}).found);
  EXPECT_TRUE(find_board_corners(img, other, DetectOptions{}).found);
}

class IntrinsicsFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/pipekit-calib-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path f = dir_ / name;
    std::ofstream(f) << text;
    return f;
  }
  std::string error_of(const fs::path& f, const std::string& section = "color") {
    try {
      (void)load_intrinsics(f, section);
    } catch (const CalibrationInputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(IntrinsicsFiles, ReadsOpenCvsCalibrationOutput) {
  cv::FileStorage fs((dir_ / "cv.yml").string(), cv::FileStorage::WRITE);
  cv::Mat K = (cv::Mat_<double>(3, 3) << 535.9, 0, 342.3, 0, 536.1, 235.6, 0, 0, 1);
  cv::Mat D = (cv::Mat_<double>(5, 1) << -0.26, -0.04, 0.0018, -0.0003, 0.24);
  fs << "image_width" << 640 << "image_height" << 480 << "camera_matrix" << K << "distortion_coefficients" << D;
  fs.release();
  const CameraInfo c = load_intrinsics(dir_ / "cv.yml");
  EXPECT_DOUBLE_EQ(c.fx, 535.9);
  EXPECT_DOUBLE_EQ(c.fy, 536.1);
  EXPECT_DOUBLE_EQ(c.cx, 342.3);
  EXPECT_DOUBLE_EQ(c.cy, 235.6);
  EXPECT_DOUBLE_EQ(c.distortion[4], 0.24);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
}

TEST_F(IntrinsicsFiles, ReadsTheSectionOfAPipekitCameraFile) {
  const CameraInfo c = load_intrinsics(fs::path(PIPEKIT_SOURCE_DIR) / "configs/cameras/kinect_v2_sim.yaml", "color");
  EXPECT_DOUBLE_EQ(c.fx, 1059.4);
  EXPECT_DOUBLE_EQ(c.cy, 523.77);
  EXPECT_EQ(c.width, 1920);
  const CameraInfo d = load_intrinsics(fs::path(PIPEKIT_SOURCE_DIR) / "configs/cameras/kinect_v2_sim.yaml", "depth");
  EXPECT_DOUBLE_EQ(d.fx, 365.5);
  EXPECT_DOUBLE_EQ(d.distortion[0], 0.0905);
}

TEST_F(IntrinsicsFiles, BadFilesAreClearErrors) {
  EXPECT_EQ(error_of(dir_ / "nope.yaml"), (dir_ / "nope.yaml").string() + ": cannot open the intrinsics file");
  const fs::path none = write("none.yaml", "fx: 3\n");
  EXPECT_EQ(error_of(none), none.string() +
                                ": no intrinsics: expected camera_matrix (an OpenCV or intrinsics_calibrator file) or a "
                                "'color' section (a pipekit camera file)");
  const fs::path nodist = write("nodist.yaml", "camera_matrix: [[500, 0, 320], [0, 500, 240], [0, 0, 1]]\n");
  EXPECT_EQ(error_of(nodist), nodist.string() + ": missing distortion (5 numbers: k1, k2, p1, p2, k3)");
  const fs::path word = write("word.yaml", "color: {width: 640, height: 480, fx: big, fy: 500, cx: 320, cy: 240}\n");
  EXPECT_EQ(error_of(word), word.string() + ":1:38: color.fx must be a number");
  const fs::path neg =
      write("neg.yaml", "camera_matrix: [[-500, 0, 320], [0, 500, 240], [0, 0, 1]]\ndistortion: [0, 0, 0, 0, 0]\n");
  EXPECT_THAT(error_of(neg), HasSubstr("the focal lengths must be positive (fx -500"));
  const fs::path nofy = write("nofy.yaml", "color: {width: 640, height: 480, fx: 500, cx: 320, cy: 240}\n");
  EXPECT_EQ(error_of(nofy), nofy.string() + ": missing color.fy");
}

}  // namespace
}  // namespace pipekit::calibration
