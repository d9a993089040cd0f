#include "pipekit/plugin.hpp"

#include "calibration_images.hpp"
#include "chessboard_detector.hpp"
#include "hand_eye_calibrator.hpp"
#include "intrinsics_calibrator.hpp"

PIPEKIT_PLUGIN("calibration", "Camera intrinsics (Zhang) and eye-to-hand calibration with a chessboard") {
  using namespace pipekit::calibration;
  registrar.add_node<CalibrationImages>("calibration_images");
  registrar.add_node<ChessboardDetector>("chessboard_detector");
  registrar.add_node<IntrinsicsCalibrator>("intrinsics_calibrator");
  registrar.add_node<HandEyeCalibrator>("hand_eye_calibrator");
}
