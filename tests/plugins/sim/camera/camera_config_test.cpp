// The camera file: the shipped one loads and is self-consistent; every kind of bad input is an error
// naming the file, the line and the column.

#include "pipekit/sim/kinect/camera_config.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <string>

#include "pipekit/types/eigen.hpp"
#include "scenes.hpp"

namespace pipekit::sim {
namespace {

// Line numbers matter: the tests below point at them.
const char* const kValid =
    "color:\n"                                    // 1
    "  width: 640\n"                              // 2
    "  height: 480\n"                             // 3
    "  fx: 500.0\n"                               // 4
    "  fy: 500.0\n"                               // 5
    "  cx: 320\n"                                 // 6
    "  cy: 240\n"                                 // 7
    "depth:\n"                                    // 8
    "  width: 512\n"                              // 9
    "  height: 424\n"                             // 10
    "  fx: 365.5\n"                               // 11
    "  fy: 365.5\n"                               // 12
    "  cx: 254.9\n"                               // 13
    "  cy: 205.4\n"                               // 14
    "  distortion: [0.09, -0.27, 0, 0, 0.095]\n"  // 15
    "X_CD:\n"                                     // 16
    "  position_m: [-0.052, 0, 0]\n"              // 17
    "  quaternion_wxyz: [1, 0, 0, 0]\n"           // 18
    "X_BC:\n"                                     // 19
    "  position_m: [1.75, 0.45, 0.55]\n"          // 20
    "  rotation:\n"                               // 21
    "    - [0, 0.413803, -0.910366]\n"            // 22
    "    - [1, 0, 0]\n"                           // 23
    "    - [0, -0.910366, -0.413803]\n";          // 24

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    parse_kinect_config(text, "cam.yaml");
  } catch (const CameraConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CameraConfig, LoadsTheShippedCameraFile) {
  const KinectConfig k = testing::paper_camera();
  EXPECT_EQ(k.info.color.width, 1920);
  EXPECT_EQ(k.info.color.height, 1080);
  EXPECT_DOUBLE_EQ(k.info.color.fx, 1059.4);
  EXPECT_DOUBLE_EQ(k.info.color.fy, 1068.3);
  EXPECT_DOUBLE_EQ(k.info.color.cx, 965.24);
  EXPECT_DOUBLE_EQ(k.info.color.cy, 523.77);
  EXPECT_EQ(k.info.depth.width, 512);
  EXPECT_EQ(k.info.depth.height, 424);
  EXPECT_EQ(k.info.color.frame_id, "color");
  EXPECT_EQ(k.info.depth.frame_id, "depth");
  EXPECT_NEAR(to_eigen(k.info.X_CD.position_m).norm(), 0.052, 0.001);
  EXPECT_DOUBLE_EQ(k.info.depth_unit_m, 0.001);
}

TEST(CameraConfig, ShippedPoseSeesThePickAreaFromNinetyCentimetresToOnePointFourMetres) {
  const KinectConfig k = testing::paper_camera();
  const Eigen::Isometry3d X_CB = to_eigen(k.X_BC).inverse();
  const Eigen::Isometry3d X_DB = to_eigen(k.info.X_CD).inverse() * X_CB;
  for (double x : {0.45, 0.85})
    for (double y : {0.15, 0.75})
      for (double z : {0.0, 0.2355}) {
        const Eigen::Vector3d p_C = X_CB * Eigen::Vector3d(x, y, z);
        EXPECT_GT(p_C.z(), 0.9);
        EXPECT_LT(p_C.z(), 1.45);
        const double u = k.info.color.fx * p_C.x() / p_C.z() + k.info.color.cx;
        const double v = k.info.color.fy * p_C.y() / p_C.z() + k.info.color.cy;
        EXPECT_GT(u, 0);
        EXPECT_LT(u, 1920);
        EXPECT_GT(v, 0);
        EXPECT_LT(v, 1080);
        const Eigen::Vector3d p_D = X_DB * Eigen::Vector3d(x, y, z);
        EXPECT_LT(std::abs(p_D.x() / p_D.z()), 254.9 / 365.5);
        EXPECT_LT(std::abs(p_D.y() / p_D.z()), 205.4 / 365.5);
      }
}

TEST(CameraConfig, ParsesAMinimalFileWithDefaultNoiseModel) {
  const KinectConfig k = parse_kinect_config(kValid, "cam.yaml");
  EXPECT_EQ(k.info.color.width, 640);
  EXPECT_DOUBLE_EQ(k.info.depth.distortion[1], -0.27);
  EXPECT_DOUBLE_EQ(k.depth_noise.axial_a0_mm, 1.5);
  EXPECT_NEAR(k.X_BC.orientation.w * k.X_BC.orientation.w + k.X_BC.orientation.x * k.X_BC.orientation.x +
                  k.X_BC.orientation.y * k.X_BC.orientation.y + k.X_BC.orientation.z * k.X_BC.orientation.z,
              1.0, 1e-12);
}

TEST(CameraConfig, RejectsNonPositiveFocalLength) {
  EXPECT_EQ(error_of(replace(kValid, "  fx: 500.0", "  fx: 0")), "cam.yaml:4:7: color.fx must be > 0");
  EXPECT_EQ(error_of(replace(kValid, "  fy: 365.5", "  fy: -3")), "cam.yaml:12:7: depth.fy must be > 0");
}

TEST(CameraConfig, RejectsBadSizes) {
  EXPECT_EQ(error_of(replace(kValid, "  width: 640", "  width: 0")),
            "cam.yaml:2:10: color.width = 0 is out of range [1, 8192]");
  EXPECT_EQ(error_of(replace(kValid, "  height: 424", "  height: tall")),
            "cam.yaml:10:11: depth.height must be an integer, not 'tall'");
  EXPECT_EQ(error_of(replace(kValid, "  cx: 320", "  cx: 900")),
            "cam.yaml:6:7: color.cx must lie in the image (0 ... width)");
}

TEST(CameraConfig, RejectsANonRotationMatrix) {
  const std::string e = error_of(replace(kValid, "    - [1, 0, 0]", "    - [2, 0, 0]"));
  EXPECT_EQ(e.rfind("cam.yaml:22:5: X_BC.rotation is not a rotation matrix (|R^T R - I| = 3", 0), 0U) << e;
  // A reflection is orthonormal but not a rotation.
  const std::string r = error_of(replace(kValid, "    - [1, 0, 0]", "    - [-1, 0, 0]"));
  EXPECT_NE(r.find("cam.yaml:22:5: X_BC.rotation is not a rotation matrix"), std::string::npos) << r;
  EXPECT_NE(r.find("det = -0.99"), std::string::npos) << r;
  EXPECT_EQ(error_of(replace(kValid, "[1, 0, 0, 0]", "[1, 0.5, 0, 0]")),
            "cam.yaml:18:20: X_CD.quaternion_wxyz is not a unit quaternion");
}

TEST(CameraConfig, RejectsUnknownKeys) {
  EXPECT_EQ(error_of(replace(kValid, "  cy: 240\n", "  cy: 240\n  fz: 3\n")),
            "cam.yaml:8:3: unknown key 'fz' in color (expected one of: width, height, fx, fy, cx, cy, distortion)");
  EXPECT_EQ(error_of(std::string(kValid) + "colour_model: {}\n")
                .rfind("cam.yaml:25:1: unknown key 'colour_model' in the "
                       "camera file",
                       0),
            0U);
  const std::string e = error_of(std::string(kValid) + "depth_noise: {axial_a0: 1}\n");
  EXPECT_EQ(e.rfind("cam.yaml:25:15: unknown key 'axial_a0' in depth_noise (expected one of: axial_a0_mm, ", 0), 0U)
      << e;
}

TEST(CameraConfig, RejectsMissingAndMalformedParts) {
  EXPECT_EQ(error_of(replace(kValid, "  fy: 500.0\n", "")), "cam.yaml:2:3: color.fy is missing");
  EXPECT_EQ(error_of(replace(kValid, "[-0.052, 0, 0]", "[-0.052, 0]")),
            "cam.yaml:17:15: X_CD.position_m must be a list of 3 numbers");
  EXPECT_EQ(error_of(replace(kValid, "[0.09, -0.27, 0, 0, 0.095]", "[0.09, x, 0, 0, 0.095]")),
            "cam.yaml:15:22: depth.distortion (k1, k2, p1, p2, k3)[1] must be a number, not 'x'");
  EXPECT_EQ(error_of(std::string(kValid) + "depth_noise: {lateral_sigma_px: 9}\n"),
            "cam.yaml:25:33: depth_noise.lateral_sigma_px = 9 is out of range [0, 5]");
  EXPECT_EQ(error_of("color: [1, 2\n"), "cam.yaml:2:1: malformed YAML: end of sequence flow not found");
  EXPECT_EQ(error_of("- 1\n- 2\n"), "cam.yaml:1:1: a camera file must be a map");
  EXPECT_EQ(error_of("color: {}\n").rfind("cam.yaml:1:8: color.width is missing", 0), 0U);
  const std::string no_depth = error_of(std::string(kValid).substr(0, std::string(kValid).find("depth:")));
  EXPECT_EQ(no_depth, "cam.yaml:1:1: 'depth' camera is missing");
}

TEST(CameraConfig, NamesAFileThatCannotBeOpened) {
  try {
    load_kinect_config("/nonexistent/cam.yaml");
    FAIL();
  } catch (const CameraConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/cam.yaml: cannot open the camera file");
  }
}

}  // namespace
}  // namespace pipekit::sim
