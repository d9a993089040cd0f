#pragma once
// What the chessboard detector tells the calibrators about one image.

#include <array>
#include <string>
#include <vector>

#include "pipekit/type.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/geometry.hpp"

namespace pipekit::calibration {

/// A chessboard of cols x rows squares of square_m. Its frame: origin at the first inner corner, x along
/// the columns, y along the rows, z out of the printed face; inner corner (i, j) is at
/// (i * square_m, j * square_m, 0), i < cols - 1, j < rows - 1. The square diagonally outside corner
/// (0, 0) (board coordinates (-s/2, -s/2)) is black.
struct BoardSpec {
  int cols = 11;           ///< squares along x
  int rows = 8;            ///< squares along y
  double square_m = 0.030;
  [[nodiscard]] int corners_x() const { return cols - 1; }
  [[nodiscard]] int corners_y() const { return rows - 1; }
  [[nodiscard]] int corner_count() const { return corners_x() * corners_y(); }
};

/// One image searched for the board.
struct ChessboardView {
  std::string source;      ///< the image's file name, or "frame N" (its sequence number)
  std::string frame_id;    ///< the camera frame of the image
  int image_width = 0;     ///< [px]
  int image_height = 0;    ///< [px]
  BoardSpec board;
  bool found = false;
  std::string reason;      ///< why the board was not found (or no pose); empty when found
  /// Sub-pixel inner corners in board order: index j * corners_x + i is the corner (i, j).
  std::vector<std::array<float, 2>> corners_px;
  /// The board's pose, when the detector knew the camera's intrinsics.
  bool has_pose = false;
  CameraInfo intrinsics;   ///< the intrinsics the pose was solved with
  Pose X_C_board;          ///< the board in the camera's optical frame [m]
  double pose_rms_px = 0;  ///< reprojection RMS of the corners at that pose
};

}  // namespace pipekit::calibration

PIPEKIT_PAYLOAD_TYPE(pipekit::calibration::ChessboardView, "calibration/ChessboardView")
