#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pipekit/calibration/board.hpp"
#include "pipekit/calibration/view.hpp"
#include "pipekit/node.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"

#include <opencv2/core.hpp>

namespace pipekit::calibration {

/// chessboard_detector: finds a chessboard's inner corners in each image (OpenCV findChessboardCorners,
/// then cornerSubPix), puts them in the board's own order (origin square black, frame right-handed with
/// z towards the camera) and, when it knows the camera's intrinsics, solves the board's pose (solvePnP,
/// IPPE then Levenberg-Marquardt). An image without the board still gives a view, found = false, with the
/// reason: the calibrators report it.
///
/// Intrinsics, first that applies: the `intrinsics` file; the latest `info` (the camera named by
/// `camera`); none (corners only, no pose).
///
/// Inputs:
///   image      pipekit/Image           gray8, bgr8, rgb8 or bgra8 frames
///   name       pipekit/String          optional: each image's name (calibration_images.name), paired by
///                                      timestamp; without it a view is named "frame N" (its sequence)
///   info       pipekit/RgbdCameraInfo  optional, latched: the camera's published intrinsics
/// Outputs:
///   view       calibration/ChessboardView  one per image
/// Params:
///   squares                [int]   [11, 8]  squares along x (columns) and y (rows): the paper's board
///   square_mm              float   30 [mm]  side of one square
///   subpix_half_window_px  int     5 [px]   cornerSubPix's half window (5: 11 x 11); 0 = no refinement
///   fast_check             bool    true     give up quickly on images without a board
///   intrinsics             path    not set  intrinsics file (OpenCV's, intrinsics_calibrator's report, or
///                                           a pipekit camera file's `intrinsics_section`)
///   intrinsics_section     string  "color"  the section of a pipekit camera file
///   camera                 string  "color"  which camera of `info`: color | depth
///   max_pose_rms_px        float   2 [px]   a pose whose corners reproject worse is not given
///   adaptive_threshold     bool    true     CALIB_CB_ADAPTIVE_THRESH (slow on large noisy frames)
///   sector_based_fallback  bool    true     findChessboardCornersSB when the classic detector fails
///   track                  bool    true     search around the last board found first (a moving board
///                                           in a video); the whole image when it is not there
/// Example:
///   detector:
///     type: chessboard_detector
///     params: {squares: [11, 8], square_mm: 30}
///     inputs: {image: camera.color, info: camera.info}
class ChessboardDetector final : public Node {
 public:
  struct Params {
    std::vector<std::int64_t> squares{11, 8};
    double square_mm = 30.0;
    int subpix_half_window_px = 5;
    bool fast_check = true;
    Path intrinsics;
    std::string intrinsics_section = "color";
    std::string camera = "color";
    double max_pose_rms_px = 2.0;
    bool adaptive_threshold = true;
    bool track = true;
    bool sector_based_fallback = true;
    void visit(ParamVisitor& v) {
      v.field("squares", squares, "squares along x (columns) and y (rows), each at least 3");
      v.field("square_mm", square_mm, "side of one square").unit("mm").min(0.1);
      v.field("subpix_half_window_px", subpix_half_window_px, "cornerSubPix half window (5: 11 x 11); 0 = none")
          .unit("px")
          .range(0, 50);
      v.field("fast_check", fast_check, "give up quickly on images without a board (CALIB_CB_FAST_CHECK)");
      v.field("intrinsics", intrinsics,
              "intrinsics file (OpenCV calibration output, an intrinsics_calibrator report, or a pipekit camera "
              "file); not set: the info input's");
      v.field("intrinsics_section", intrinsics_section, "section of a pipekit camera file").choices({"color", "depth"});
      v.field("camera", camera, "which camera of the info input").choices({"color", "depth"});
      v.field("max_pose_rms_px", max_pose_rms_px, "no pose when the corners reproject worse than this")
          .unit("px")
          .min(0.01);
      v.field("adaptive_threshold", adaptive_threshold,
              "CALIB_CB_ADAPTIVE_THRESH: more robust to uneven light, but can take seconds on a large noisy frame");
      v.field("sector_based_fallback", sector_based_fallback,
              "when the classic detector finds nothing, try findChessboardCornersSB (dim, low-contrast boards)");
      v.field("track", track,
              "search the neighbourhood of the last board found first (then the whole image): fast on video");
    }
  };
  static constexpr auto kImage = Input<Image>{"image", "frames to search"};
  static constexpr auto kName = Input<std::string>{"name", "the images' names"}.optional();
  static constexpr auto kInfo = Input<RgbdCameraInfo>{"info", "the camera's intrinsics"}.optional().latched();
  static constexpr auto kView = Output<ChessboardView>{"view", "corners (and pose) of the board in each image"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Finds a chessboard's corners (sub-pixel) and, given intrinsics, its pose")
        .input(kImage)
        .input(kName)
        .input(kInfo)
        .output(kView);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

  /// The whole detection on one image (what process() does), for tests and tools.
  /// `roi`: search this rectangle first (empty: the whole image); `box` gets the found corners' box.
  [[nodiscard]] static ChessboardView detect(const Image& image, const BoardSpec& board, const DetectOptions& options,
                                             const CameraInfo* intrinsics, double max_pose_rms_px,
                                             const cv::Rect& roi = {}, cv::Rect* box = nullptr);

 private:
  Params params_;
  BoardSpec board_;
  DetectOptions options_;
  std::optional<CameraInfo> file_intrinsics_;
  cv::Rect last_box_;
};

}  // namespace pipekit::calibration
