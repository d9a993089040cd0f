#pragma once
// Eye-to-hand calibration: a camera fixed in the cell, a chessboard on the robot's flange. From pairs
// (X_BF_i: the flange in the base, by the robot; X_C_board_i: the board in the camera, by solvePnP)
// with X_BF_i * X_F_board = X_BC * X_C_board_i for the two unknown constants X_BC (the camera in the
// base) and X_F_board (the board on the flange).

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "pipekit/calibration/view.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"

namespace pipekit::calibration {

/// The closed-form solvers offered. OpenCV's CALIB_HAND_EYE_TSAI is not: in OpenCV 4.6 it returns
/// wrong results in the eye-to-hand set-up (opencv issues #20974, #24871).
enum class HandEyeMethod {
  kPark,        ///< calibrateHandEye, CALIB_HAND_EYE_PARK
  kHoraud,      ///< calibrateHandEye, CALIB_HAND_EYE_HORAUD
  kDaniilidis,  ///< calibrateHandEye, CALIB_HAND_EYE_DANIILIDIS
  kShah,        ///< calibrateRobotWorldHandEye, CALIB_ROBOT_WORLD_HAND_EYE_SHAH
  kLi,          ///< calibrateRobotWorldHandEye, CALIB_ROBOT_WORLD_HAND_EYE_LI
};

/// "park", "horaud", "daniilidis", "shah", "li". Throws CalibrationInputError for anything else, with
/// the reason for "tsai" (and "andreff", not validated here).
[[nodiscard]] HandEyeMethod parse_hand_eye_method(const std::string& name);
[[nodiscard]] const char* to_string(HandEyeMethod m);

/// One robot pose with the board seen.
struct HandEyePose {
  std::string label;                ///< for reports ("pose 3 (command 7)")
  Eigen::Isometry3d X_BF;           ///< the flange in the base (robot)
  Eigen::Isometry3d X_C_board;      ///< the board in the camera (solvePnP)
  std::vector<cv::Point2f> corners; ///< the corners the pose was solved from (board order)
};

struct PoseResidual {
  double board_in_flange_mm = 0;   ///< |t| of X_F_board^-1 * (X_BF^-1 X_BC X_C_board)
  double board_in_flange_deg = 0;  ///< its rotation angle
  double reprojection_rms_px = 0;  ///< corners against the model's board pose X_BC^-1 X_BF X_F_board
};

struct HandEyeSolution {
  std::string method;  ///< "park" ... or "park + reprojection refinement"
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_F_board = Eigen::Isometry3d::Identity();
  std::vector<PoseResidual> residuals;  ///< per pose, in the input's order
  double median_mm = 0, max_mm = 0, median_deg = 0, max_deg = 0;
  double reprojection_rms_px = 0;  ///< over every corner of every pose
};

/// Largest rotation angle between any two flange orientations [deg].
[[nodiscard]] double rotation_spread_deg(const std::vector<HandEyePose>& poses);

/// Throws CalibrationInputError unless there are at least `min_poses` poses and their rotation spread
/// is at least `min_spread_deg`.
void check_pose_set(const std::vector<HandEyePose>& poses, int min_poses, double min_spread_deg);

/// The closed-form solution by `method`, with the per-pose residuals (reprojection needs `intrinsics`
/// and the corners; without corners it is 0).
[[nodiscard]] HandEyeSolution solve_hand_eye(const std::vector<HandEyePose>& poses, HandEyeMethod method,
                                             const BoardSpec& board, const CameraInfo& intrinsics);

/// Levenberg-Marquardt on the corners' reprojection error over every pose at once, for X_BC and
/// X_F_board together, from `initial`. The maximum-likelihood estimate when the robot's poses are exact
/// and the corners carry independent pixel noise.
[[nodiscard]] HandEyeSolution refine_hand_eye(const std::vector<HandEyePose>& poses, const BoardSpec& board,
                                              const CameraInfo& intrinsics, const HandEyeSolution& initial);

/// The residuals and summary figures of a solution (filled by solve and refine).
void evaluate_hand_eye(const std::vector<HandEyePose>& poses, const BoardSpec& board, const CameraInfo& intrinsics,
                       HandEyeSolution& s);

/// One depth frame of the board at a known pose.
struct DepthFrame {
  Image depth;                  ///< gray16, z [depth_unit_m] along the depth camera's axis, 0 = none
  RgbdCameraInfo info;          ///< the depth camera and X_CD
  Eigen::Isometry3d X_C_board;  ///< the board in the colour camera
};

struct DepthBias {
  std::size_t samples = 0;       ///< depth pixels on the board used
  std::size_t frames = 0;
  double median_mm = 0;          ///< median of measured - predicted z [mm]
  double mad_mm = 0;             ///< median absolute deviation about it [mm]
  double depth_offset_mm = 0;    ///< -median_mm: the correction ADDED to measured depth
};

/// Compares every depth pixel whose ray meets the board inside its inner-corner rectangle, shrunk by
/// `inset_m`, with the z the plane predicts there. Throws CalibrationInputError when no pixel qualifies.
[[nodiscard]] DepthBias estimate_depth_bias(const std::vector<DepthFrame>& frames, const BoardSpec& board,
                                            double inset_m);

/// Writes a calibration file in the format pixel_to_base reads (configs/calib/*.yaml: camera, source,
/// X_BC {position_m, rotation}, depth_offset_mm), with `comment` lines (a summary) at the top.
/// Throws CalibrationInputError when it cannot be written.
void write_camera_calibration(const std::filesystem::path& file, const std::string& camera, const std::string& source,
                              const Eigen::Isometry3d& X_BC, double depth_offset_mm,
                              const std::vector<std::string>& comment);

}  // namespace pipekit::calibration
