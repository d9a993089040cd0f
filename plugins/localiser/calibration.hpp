#pragma once
// The camera's calibration as the localiser reads it from configs/calib/*.yaml: the colour camera's
// pose in the robot base and the depth correction found with it.

#include <Eigen/Geometry>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace pipekit::localiser {

struct CameraCalibration {
  std::string camera = "color";  ///< the camera frame the pose belongs to
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  /// Added to every measured range along its ray [m]: the systematic bias of a time-of-flight camera
  /// (measured - true = -depth_offset_m).
  double depth_offset_m = 0.0;
  std::string source;  ///< how it was obtained, for reports
};

/// A calibration file problem; what() is "file:line:col: message".
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and checks a calibration file: X_BC.position_m (3 finite numbers), X_BC.rotation (3 rows of 3,
/// orthonormal with determinant +1 to 1e-6), optional camera, depth_offset_mm, source. Unknown keys are
/// errors. Throws CalibrationError.
[[nodiscard]] CameraCalibration load_camera_calibration(const std::filesystem::path& file);

}  // namespace pipekit::localiser
