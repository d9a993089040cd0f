#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pipekit/calibration/intrinsics.hpp"
#include "pipekit/calibration/view.hpp"
#include "pipekit/node.hpp"
#include "pipekit/types/camera.hpp"

namespace pipekit::calibration {

/// intrinsics_calibrator: collects chessboard views and, at the end of the stream, calibrates the
/// camera by Zhang's method (OpenCV calibrateCamera): camera matrix, distortion (k1, k2, p1, p2, k3),
/// RMS and per-view reprojection error, the standard deviations, and the views skipped with their
/// reasons, written as a YAML report (chessboard_detector's `intrinsics` reads it back). With a
/// reference (a file, or the camera's published `info`) the report gives the differences in %. Fewer
/// usable views than `min_views` is a node error listing why the others were skipped.
///
/// Inputs:
///   view     calibration/ChessboardView  the detector's views
///   info     pipekit/RgbdCameraInfo      optional, latched: the camera's published intrinsics (a
///                                        simulator's truth), compared in the report
/// Outputs:
///   camera   pipekit/CameraInfo          the calibrated camera, once, at the end of the stream
/// Params:
///   output               path    required  the report to write
///   min_views            int     8         fewest views with the board
///   fix_aspect_ratio     bool    false     CALIB_FIX_ASPECT_RATIO
///   fix_principal_point  bool    false     CALIB_FIX_PRINCIPAL_POINT
///   zero_tangent_dist    bool    false     CALIB_ZERO_TANGENT_DIST
///   fix_k3               bool    false     CALIB_FIX_K3
///   reference            path    not set   intrinsics to compare with (any file load_intrinsics reads)
///   reference_section    string  "color"   section of a pipekit camera file used as reference
///   info_camera          string  "color"   which camera of `info` is compared: color | depth
///   max_error_pct        float   0 [%]     > 0: fail when fx, fy, cx or cy differ more from a reference
/// Example:
///   intrinsics:
///     type: intrinsics_calibrator
///     params: {output: ../build/calib/intrinsics.yaml, min_views: 10}
///     inputs: {view: detector.view}
class IntrinsicsCalibrator final : public Node {
 public:
  struct Params {
    Path output;
    int min_views = 8;
    bool fix_aspect_ratio = false;
    bool fix_principal_point = false;
    bool zero_tangent_dist = false;
    bool fix_k3 = false;
    Path reference;
    std::string reference_section = "color";
    std::string info_camera = "color";
    double max_error_pct = 0.0;
    void visit(ParamVisitor& v) {
      v.field("output", output, "the YAML report to write").required();
      v.field("min_views", min_views, "fewest views with the board to calibrate from").range(3, 100000);
      v.field("fix_aspect_ratio", fix_aspect_ratio, "keep fx / fy = 1 (CALIB_FIX_ASPECT_RATIO)");
      v.field("fix_principal_point", fix_principal_point, "keep cx, cy at the image centre");
      v.field("zero_tangent_dist", zero_tangent_dist, "p1 = p2 = 0");
      v.field("fix_k3", fix_k3, "k3 = 0");
      v.field("reference", reference, "intrinsics file to compare with; not set: none");
      v.field("reference_section", reference_section, "section of a pipekit camera file").choices({"color", "depth"});
      v.field("info_camera", info_camera, "which camera of the info input is compared").choices({"color", "depth"});
      v.field("max_error_pct", max_error_pct, "> 0: fail when fx, fy, cx or cy differ more from a reference")
          .unit("%")
          .min(0);
    }
  };
  static constexpr auto kView = Input<ChessboardView>{"view", "chessboard views"};
  static constexpr auto kInfo = Input<RgbdCameraInfo>{"info", "the camera's published intrinsics"}.optional().latched();
  static constexpr auto kCamera = Output<CameraInfo>{"camera", "the calibrated camera, at the end of the stream"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Camera intrinsics from chessboard views (Zhang's method), with a YAML report")
        .input(kView)
        .input(kInfo)
        .output(kCamera);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;
  Status end_of_stream(Context& ctx) override;

 private:
  Params params_;
  IntrinsicsFlags flags_;
  std::optional<CameraInfo> reference_;
  std::optional<CameraInfo> info_;
  std::vector<ChessboardView> views_;
};

}  // namespace pipekit::calibration
