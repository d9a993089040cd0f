// Eye-to-hand calibration on synthetic poses with known answers: every solver, the refinement, the
// refusals, the depth offset, and the calibration file read back by the localiser's loader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <random>

#include "calibration.hpp"  // the localiser's loader (plugins/localiser)
#include "pipekit/calibration/board.hpp"
#include "pipekit/calibration/hand_eye.hpp"
#include "pipekit/types/eigen.hpp"
#include "synthetic.hpp"

namespace pipekit::calibration {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::facing_pose;
using testing::pose;

constexpr double kDeg = M_PI / 180;

// The simulated cell's camera (configs/cameras/kinect_v2_sim.yaml) and board (configs/scenes/paper.yaml).
Eigen::Isometry3d true_X_BC() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 0.0, 0.413803, -0.910366, 1.0, 0.0, 0.0, 0.0, -0.910366, -0.413803;
  X.linear() = Eigen::Quaterniond(X.rotation()).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(1.75, 0.45, 0.55);
  return X;
}
Eigen::Isometry3d true_X_F_board() { return pose(0.02, -0.03, 0.05, -0.135, -0.090, 0.012); }

CameraInfo kinect_color() {
  CameraInfo c;
  c.frame_id = "color";
  c.width = 1920;
  c.height = 1080;
  c.fx = 1059.4;
  c.fy = 1068.3;
  c.cx = 965.24;
  c.cy = 523.77;
  return c;
}

struct Set {
  std::vector<HandEyePose> poses;
};

/// n poses of the board in front of the camera, 0.9 ... 1.3 m away, tilted up to ~35 deg about varied
/// axes; the flange poses follow from the truth. Board poses in the camera get rotation noise rot_rad
/// and translation noise trans_m (per axis, Gaussian); with corner_px > 0 they are instead solved from
/// the corners' projections with that much pixel noise.
Set make_set(int n, double rot_rad, double trans_m, double corner_px, unsigned seed = 3) {
  const BoardSpec b;
  const CameraInfo c = kinect_color();
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Set s;
  for (int k = 0; k < n; ++k) {
    const double ax = 0.55 * std::sin(1.7 * k + 0.3), ay = 0.55 * std::cos(1.1 * k), az = 0.6 * std::sin(0.8 * k);
    const Eigen::Isometry3d X_C_board = facing_pose(b, ax, ay, az, 0.15 * std::sin(2.3 * k), 0.1 * std::cos(1.9 * k),
                                                    1.1 + 0.2 * std::sin(1.3 * k));
    HandEyePose p;
    p.label = "pose " + std::to_string(k + 1);
    p.X_BF = true_X_BC() * X_C_board * true_X_F_board().inverse();
    if (corner_px > 0) {
      const ChessboardView v = testing::project_view(b, c, X_C_board, corner_px, rng, p.label);
      for (const auto& q : v.corners_px) p.corners.emplace_back(q[0], q[1]);
      double rms = 0;
      p.X_C_board = solve_board_pose(p.corners, b, c, rms);
    } else {
      const Eigen::Vector3d w(g(rng), g(rng), g(rng));
      Eigen::Isometry3d noise = Eigen::Isometry3d::Identity();
      if (rot_rad > 0) noise.linear() = Eigen::AngleAxisd(w.norm() * rot_rad, w.normalized()).toRotationMatrix();
      noise.translation() = trans_m * Eigen::Vector3d(g(rng), g(rng), g(rng));
      p.X_C_board = X_C_board * noise;
    }
    s.poses.push_back(p);
  }
  return s;
}

double mm_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() * 1e3;
}
double deg_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return rotation_angle(a.rotation(), b.rotation()) / kDeg;
}

const HandEyeMethod kMethods[] = {HandEyeMethod::kPark, HandEyeMethod::kHoraud, HandEyeMethod::kDaniilidis,
                                  HandEyeMethod::kShah, HandEyeMethod::kLi};

TEST(HandEye, EveryMethodRecoversTheTruthFromExactPoses) {
  const Set s = make_set(15, 0, 0, 0);
  ASSERT_GT(rotation_spread_deg(s.poses), 30.0);
  for (HandEyeMethod m : kMethods) {
    const HandEyeSolution r = solve_hand_eye(s.poses, m, BoardSpec{}, kinect_color());
    EXPECT_LT(mm_error(r.X_BC, true_X_BC()), 0.01) << to_string(m);
    EXPECT_LT(deg_error(r.X_BC, true_X_BC()), 1e-3) << to_string(m);
    EXPECT_LT(mm_error(r.X_F_board, true_X_F_board()), 0.01) << to_string(m);
    EXPECT_LT(r.max_mm, 0.01) << to_string(m);
    EXPECT_EQ(r.residuals.size(), 15U);
  }
}

// 20 poses with 2 mrad / 1 mm of noise on each board pose: every method lands within a few mm and
// tenths of a degree, and the residuals show the noise.
TEST(HandEye, EveryMethodRecoversTheTruthFromNoisyPoses) {
  const Set s = make_set(20, 2e-3, 1e-3, 0);
  for (HandEyeMethod m : kMethods) {
    const HandEyeSolution r = solve_hand_eye(s.poses, m, BoardSpec{}, kinect_color());
    EXPECT_LT(mm_error(r.X_BC, true_X_BC()), 5.0) << to_string(m);
    EXPECT_LT(deg_error(r.X_BC, true_X_BC()), 0.4) << to_string(m);
    EXPECT_GT(r.median_mm, 0.5) << to_string(m);
    EXPECT_LT(r.median_mm, 6.0) << to_string(m);
  }
}

// From corners with 0.2 px noise, the reprojection refinement reaches the accuracy the cell needs
// (<= 1 mm, <= 0.1 deg from 20 poses) and is no worse than the closed form it starts from.
TEST(HandEye, TheReprojectionRefinementReachesTheCellsAccuracy) {
  const Set s = make_set(20, 0, 0, 0.2);
  const HandEyeSolution park = solve_hand_eye(s.poses, HandEyeMethod::kPark, BoardSpec{}, kinect_color());
  const HandEyeSolution r = refine_hand_eye(s.poses, BoardSpec{}, kinect_color(), park);
  EXPECT_EQ(r.method, "park + reprojection refinement");
  EXPECT_LT(mm_error(r.X_BC, true_X_BC()), 1.0);
  EXPECT_LT(deg_error(r.X_BC, true_X_BC()), 0.1);
  EXPECT_LE(mm_error(r.X_BC, true_X_BC()), mm_error(park.X_BC, true_X_BC()) + 0.05);
  EXPECT_LE(r.reprojection_rms_px, park.reprojection_rms_px + 1e-9);
  EXPECT_NEAR(r.reprojection_rms_px, 0.2 * std::sqrt(2.0), 0.06);
}

TEST(HandEye, TsaiAndUnknownMethodsAreRefusedWithTheReason) {
  try {
    (void)parse_hand_eye_method("tsai");
    FAIL();
  } catch (const CalibrationInputError& e) {
    EXPECT_STREQ(e.what(),
                 "method 'tsai' is not offered: OpenCV 4.6's CALIB_HAND_EYE_TSAI gives wrong results for a fixed "
                 "camera and a board on the flange (opencv issues #20974, #24871); use park, horaud, daniilidis, shah "
                 "or li");
  }
  try {
    (void)parse_hand_eye_method("parc");
    FAIL();
  } catch (const CalibrationInputError& e) {
    EXPECT_STREQ(e.what(), "unknown hand-eye method 'parc' (known: park, horaud, daniilidis, shah, li)");
  }
  for (HandEyeMethod m : kMethods) EXPECT_EQ(parse_hand_eye_method(to_string(m)), m);
}

TEST(HandEye, TooFewPosesOrTooLittleRotationIsRefused) {
  const Set s = make_set(6, 0, 0, 0);
  try {
    check_pose_set(s.poses, 15, 30);
    FAIL();
  } catch (const CalibrationInputError& e) {
    EXPECT_STREQ(e.what(), "only 6 robot poses with the board seen; at least 15 are needed");
  }
  std::vector<HandEyePose> flat = s.poses;
  for (HandEyePose& p : flat) p.X_BF.linear() = s.poses[0].X_BF.rotation();
  try {
    check_pose_set(flat, 3, 30);
    FAIL();
  } catch (const CalibrationInputError& e) {
    EXPECT_STREQ(e.what(),
                 "the flange orientations span only 0.0 deg; at least 30.0 deg are needed (rotate the board about "
                 "different axes between poses)");
  }
  EXPECT_NO_THROW(check_pose_set(s.poses, 6, 30));
  try {
    (void)solve_hand_eye({s.poses[0], s.poses[1]}, HandEyeMethod::kPark, BoardSpec{}, kinect_color());
    FAIL();
  } catch (const CalibrationInputError& e) {
    EXPECT_STREQ(e.what(), "hand-eye calibration needs at least 3 poses, got 2");
  }
}

// A depth image of the board's plane reading 4 mm long (rounded to whole millimetres, as the camera
// gives it): the offset found is -4 mm, from the board's pixels only.
TEST(HandEye, TheDepthOffsetIsTheMedianDifferenceFromTheBoardsPlane) {
  const BoardSpec b;
  RgbdCameraInfo info;
  info.depth.frame_id = "depth";
  info.depth.width = 512;
  info.depth.height = 424;
  info.depth.fx = info.depth.fy = 365.5;
  info.depth.cx = 254.9;
  info.depth.cy = 205.4;
  info.depth.distortion = {0.0905, -0.268, 0.0, 0.0, 0.0951};
  info.X_CD = to_pose(pose(0.001, 0.002, 0.0, -0.052, 0.0002, 0.0006));
  std::vector<DepthFrame> frames;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Isometry3d X_C_board = facing_pose(b, 0.3 * k - 0.3, 0.2, 0.1 * k, 0.05 * k, -0.03, 1.0 + 0.1 * k);
    const Eigen::Isometry3d X_D_board = to_eigen(info.X_CD).inverse() * X_C_board;
    const Eigen::Vector3d n = X_D_board.rotation().col(2), o = X_D_board.translation();
    Image depth = Image::allocate(512, 424, PixelFormat::kGray16, "depth");
    std::vector<cv::Point2f> px, norm;
    for (int v = 0; v < 424; ++v)
      for (int u = 0; u < 512; ++u) px.emplace_back(static_cast<float>(u), static_cast<float>(v));
    cv::undistortPoints(px, norm, camera_matrix(info.depth), distortion_vector(info.depth));
    for (std::size_t i = 0; i < px.size(); ++i) {
      const Eigen::Vector3d ray(norm[i].x, norm[i].y, 1.0);
      const double z = n.dot(o) / n.dot(ray);
      const Eigen::Vector3d q = X_D_board.inverse() * (z * ray);
      // The board (with its margin) reads 4 mm long; a wall 0.5 m behind it reads true.
      const bool on = q.x() > -0.045 && q.x() < 0.315 && q.y() > -0.045 && q.y() < 0.225;
      const double mm = on ? z * 1e3 + 4.0 : z * 1e3 + 500.0;
      reinterpret_cast<std::uint16_t*>(depth.mutable_row(static_cast<int>(px[i].y)))[static_cast<int>(px[i].x)] =
          static_cast<std::uint16_t>(std::lround(mm));
    }
    frames.push_back({depth, info, X_C_board});
  }
  const DepthBias bias = estimate_depth_bias(frames, b, 0.015);
  EXPECT_EQ(bias.frames, 3U);
  EXPECT_GT(bias.samples, 3000U);
  EXPECT_NEAR(bias.median_mm, 4.0, 0.1);
  EXPECT_NEAR(bias.depth_offset_mm, -4.0, 0.1);
  EXPECT_LT(bias.mad_mm, 0.4);
  // No depth on the board: an error, not a number.
  Image blank = Image::allocate(512, 424, PixelFormat::kGray16, "depth");
  try {
    (void)estimate_depth_bias({{blank, info, frames[0].X_C_board}}, b, 0.015);
    FAIL();
  } catch (const CalibrationInputError& e) {
    EXPECT_STREQ(e.what(), "no depth pixel falls on the board in any depth frame: cannot estimate the depth offset");
  }
}

class CalibrationFile : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/pipekit-calib-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string load_error(const fs::path& f) {
    try {
      (void)localiser::load_camera_calibration(f);
    } catch (const localiser::CalibrationError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(CalibrationFile, TheWrittenFileLoadsWithTheLocalisersLoader) {
  const Set s = make_set(15, 1e-3, 0.5e-3, 0);
  const HandEyeSolution r = solve_hand_eye(s.poses, HandEyeMethod::kShah, BoardSpec{}, kinect_color());
  const fs::path f = dir_ / "calib" / "cell.yaml";
  write_camera_calibration(f, "color", "hand-eye \"test\"", r.X_BC, -4.25, {"a comment", "another"});
  const localiser::CameraCalibration c = localiser::load_camera_calibration(f);
  EXPECT_EQ(c.camera, "color");
  EXPECT_EQ(c.source, "hand-eye \"test\"");
  EXPECT_LT((c.X_BC.translation() - r.X_BC.translation()).norm(), 1e-9);
  EXPECT_LT((c.X_BC.rotation() - r.X_BC.rotation()).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_DOUBLE_EQ(c.depth_offset_m, -4.25e-3);
}

// Bad calibration files are clear errors of the loader pixel_to_base uses (its messages, pinned here
// against files of this plugin's format).
TEST_F(CalibrationFile, MissingFieldsAndABadRotationAreClearErrors) {
  write_camera_calibration(dir_ / "good.yaml", "color", "test", true_X_BC(), 0.0, {});
  std::ifstream in(dir_ / "good.yaml");
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string t = good;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    std::ofstream(dir_ / name) << t;
    return dir_ / name;
  };
  const fs::path skew = variant("skew.yaml", "    - [0.000000000000", "    - [0.100000000000");
  EXPECT_THAT(load_error(skew), HasSubstr("X_BC.rotation is not orthonormal"));
  const fs::path nopos = variant("nopos.yaml", "  position_m:", "  place_m:");
  EXPECT_THAT(load_error(nopos), HasSubstr("unknown key 'place_m' in X_BC"));
  std::ofstream(dir_ / "nopose.yaml") << "camera: color\ndepth_offset_mm: 1\n";
  EXPECT_EQ(load_error(dir_ / "nopose.yaml"),
            (dir_ / "nopose.yaml").string() + ": missing X_BC (the camera's pose in the robot base)");
}

}  // namespace
}  // namespace pipekit::calibration
