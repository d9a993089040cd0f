#pragma once
// Finding the chessboard in an image, in a fixed corner order, and its pose; reading camera intrinsics
// from the files a cell has (OpenCV's calibration output, pipekit camera files, our own reports).

#include <Eigen/Geometry>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "pipekit/calibration/view.hpp"
#include "pipekit/types/camera.hpp"

namespace pipekit::calibration {

/// A calibration input problem (a file, a view set); what() names the file or the view.
class CalibrationInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DetectOptions {
  int subpix_half_window_px = 5;  ///< cornerSubPix's half window: 5 = an 11 x 11 window
  bool fast_check = true;         ///< CALIB_CB_FAST_CHECK: give up quickly on images without a board
  bool adaptive_threshold = true;
  bool normalize_image = true;
  /// When the classic detector finds nothing: findChessboardCornersSB (on the image scaled to at most
  /// 1000 px wide), corners refined at full resolution as the classic ones.
  bool sector_based_fallback = true;
};

/// The board's inner corners in board order (see BoardSpec), or found = false and the reason.
/// `gray` is 8-bit single-channel. Corner order: of the four orders OpenCV may return, the one whose
/// frame is right-handed with z towards the camera and whose origin square is black.
struct CornerResult {
  bool found = false;
  std::string reason;
  std::vector<cv::Point2f> corners;
};
[[nodiscard]] CornerResult find_board_corners(const cv::Mat& gray, const BoardSpec& board, const DetectOptions& options);

/// The board's corners in its own frame [m], board order.
[[nodiscard]] std::vector<cv::Point3f> board_points(const BoardSpec& board);

cv::Mat camera_matrix(const CameraInfo& c);
cv::Mat distortion_vector(const CameraInfo& c);

/// solvePnP (iterative, from the planar homography) of the board; rms_px the corners' reprojection RMS.
[[nodiscard]] Eigen::Isometry3d solve_board_pose(const std::vector<cv::Point2f>& corners, const BoardSpec& board,
                                                 const CameraInfo& intrinsics, double& rms_px);

/// Projects p_C (camera frame, z > 0) through the pinhole + Brown-Conrady model.
[[nodiscard]] Eigen::Vector2d project(const CameraInfo& c, const Eigen::Vector3d& p_C);

/// Reads intrinsics from: an OpenCV FileStorage file (camera_matrix, distortion_coefficients,
/// image_width, image_height: what OpenCV's calibration sample writes), an intrinsics report of
/// intrinsics_calibrator (camera_matrix, distortion, image_size), or a pipekit camera file
/// (configs/cameras/*.yaml: the section named `section`, "color" or "depth"). Throws
/// CalibrationInputError naming the file and what is missing.
[[nodiscard]] CameraInfo load_intrinsics(const std::filesystem::path& file, const std::string& section = "color");

/// The rotation angle between two rotations [rad].
[[nodiscard]] double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace pipekit::calibration
