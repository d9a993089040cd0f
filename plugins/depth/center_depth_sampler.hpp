#pragma once

#include <cstdint>

#include "pipekit/node.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::depth {

/// center_depth_sampler: the paper's method. Each detection's grasp point is its box centre at the
/// depth found there, in the colour camera's frame: p_C = z * undistort(K^-1 [u v 1]). The depth is
/// the median of the valid pixels (not 0, inside [min_depth_mm, max_depth_mm]) of a small window
/// around the centre of the registered depth image, which is robust to a single missing or flying
/// pixel but not to a box centre that falls off the object (a concave or thin object): the PCL
/// sampler is the one that uses the object's own points.
///
/// Inputs (paired by timestamp):
///   detections  pipekit/Detections      boxes in the colour image
///   depth       pipekit/Image           depth registered to the colour camera (gray16, depth unit of info)
///   info        pipekit/RgbdCameraInfo  the colour camera's intrinsics and distortion, the depth unit
/// Outputs:
///   samples     pipekit/ObjectSamples   one per detection, in the detections' order; top_height_m is NaN
///                                       (a single depth cannot tell the top of an object)
/// Params:
///   window_px     int    5        side of the square window around the box centre (odd)
///   min_valid     int    5        fewer valid pixels than this: quality "few points" (0: "no depth")
///   min_depth_mm  float  500      nearer returns are ignored (the Kinect v2's near limit)
///   max_depth_mm  float  4500     farther returns are ignored
/// Example:
///   sampler:
///     type: center_depth_sampler
///     inputs: {detections: detector.detections, depth: register.registered, info: camera.info}
class CenterDepthSampler final : public Node {
 public:
  struct Params {
    std::int64_t window_px = 5;
    std::int64_t min_valid = 5;
    double min_depth_mm = 500.0;
    double max_depth_mm = 4500.0;
    void visit(ParamVisitor& v) {
      v.field("window_px", window_px, "side of the window around the box centre; odd").unit("px").range(1, 101);
      v.field("min_valid", min_valid, "fewer valid pixels than this: quality 'few points'").min(1);
      v.field("min_depth_mm", min_depth_mm, "nearer returns are ignored").unit("mm").min(0);
      v.field("max_depth_mm", max_depth_mm, "farther returns are ignored").unit("mm").min(1);
    }
  };
  static constexpr auto kDetections = Input<Detections>{"detections", "boxes in the colour image"};
  static constexpr auto kDepth = Input<Image>{"depth", "depth registered to the colour camera (gray16)"};
  static constexpr auto kInfo = Input<RgbdCameraInfo>{"info", "the colour camera's model and the depth unit"};
  static constexpr auto kSamples = Output<ObjectSamples>{"samples", "one grasp point per detection, camera frame"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("The paper's depth sampler: the median depth at each box centre")
        .input(kDetections)
        .input(kDepth)
        .input(kInfo)
        .output(kSamples);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

 private:
  Params params_;
};

/// center_depth_sampler's method for one frame (the node's process() without the ports; for
/// bench/depth): throws std::invalid_argument with the node's error messages.
ObjectSamples sample_box_centres(const Detections& detections, const Image& registered_depth,
                                 const RgbdCameraInfo& info, const CenterDepthSampler::Params& params);

/// The normalised, undistorted ray (x/z, y/z) of pixel (u, v) of a Brown-Conrady camera, by fixed-point
/// iteration of the forward model (converges to ~1e-12 for Kinect-like distortion within the image).
void undistort_pixel(const CameraInfo& cam, double u, double v, double& x, double& y);

}  // namespace pipekit::depth
