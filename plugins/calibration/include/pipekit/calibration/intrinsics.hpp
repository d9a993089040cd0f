#pragma once
// Zhang's method (OpenCV calibrateCamera) on a set of chessboard views, and its YAML report.

#include <filesystem>
#include <string>
#include <vector>

#include "pipekit/calibration/view.hpp"
#include "pipekit/types/camera.hpp"

namespace pipekit::calibration {

struct IntrinsicsFlags {
  bool fix_aspect_ratio = false;     ///< CALIB_FIX_ASPECT_RATIO (fx / fy kept at the initial 1)
  bool fix_principal_point = false;  ///< CALIB_FIX_PRINCIPAL_POINT (the image centre)
  bool zero_tangent_dist = false;    ///< CALIB_ZERO_TANGENT_DIST (p1 = p2 = 0)
  bool fix_k3 = false;               ///< CALIB_FIX_K3
};

struct ViewError {
  std::string source;
  double rms_px = 0;
};

struct SkippedView {
  std::string source;
  std::string reason;
};

struct IntrinsicsResult {
  CameraInfo camera;                 ///< fx, fy, cx, cy, distortion, image size
  std::array<double, 9> std_dev{};   ///< standard deviations of fx, fy, cx, cy, k1, k2, p1, p2, k3
  double rms_px = 0;                 ///< overall reprojection RMS
  std::vector<ViewError> views;      ///< the views used, each with its RMS
  std::vector<SkippedView> skipped;  ///< views without the board, of another size or board
};

/// Calibrates from the views that found the board (the others are listed in `skipped` with their
/// reason). Every used view must have the first used view's image size and board. Throws
/// CalibrationInputError when fewer than `min_views` views are usable (naming how many and why the
/// others were skipped) or the optimisation fails.
[[nodiscard]] IntrinsicsResult calibrate_intrinsics(const std::vector<ChessboardView>& views, const IntrinsicsFlags& flags,
                                                    int min_views);

/// Relative differences against a reference camera [%]: fx, fy, cx, cy.
struct IntrinsicsComparison {
  std::string reference;  ///< where the reference came from
  double fx_pct = 0, fy_pct = 0, cx_pct = 0, cy_pct = 0;
  [[nodiscard]] double worst_pct() const;
};
[[nodiscard]] IntrinsicsComparison compare_intrinsics(const CameraInfo& estimate, const CameraInfo& reference,
                                                      std::string reference_name);

/// Writes the report: camera_matrix (3 rows), distortion, image_size, rms_px, std_dev, views, skipped,
/// the board, flags, comparison (when given). Throws CalibrationInputError when the file cannot be
/// written. load_intrinsics() reads it back.
void write_intrinsics_report(const std::filesystem::path& file, const IntrinsicsResult& r, const BoardSpec& board,
                             const IntrinsicsFlags& flags, const std::vector<IntrinsicsComparison>& comparisons);

}  // namespace pipekit::calibration
