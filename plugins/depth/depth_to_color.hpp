#pragma once

#include <cstdint>
#include <string>

#include "pipekit/node.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "registration.hpp"

namespace pipekit::depth {

/// depth_to_color: registers a depth image to the colour camera, so that colour pixel (u, v) can be
/// given its depth. Every valid depth pixel is back-projected through the depth camera's undistorted
/// ray, moved into the colour camera's frame by info.X_CD, projected with the colour camera's
/// distortion and drawn into a colour-sized image with a z-buffer (the nearer surface wins).
/// Neighbouring depth pixels on one surface are joined by triangles, so the result has no grid of
/// holes; pixels whose depths differ by more than max_depth_jump_mm are never joined, so occlusion
/// shadows and missing returns stay 0. The undistorted rays are computed once and again only when
/// the cameras change. docs/depth.md describes the method.
///
/// Inputs (both triggering, paired by equal timestamps):
///   depth       pipekit/Image           gray16, counts of info.depth_unit_m, 0 = no return, info.depth's size
///   info        pipekit/RgbdCameraInfo  the two cameras and X_CD
/// Outputs:
///   registered  pipekit/Image           gray16, info.color's size, frame_id "color": depth along the colour
///                                       camera's optical axis [mm], 0 = unknown
/// Params:
///   max_depth_jump_mm  float   30 [mm]    neighbours further apart (along the colour axis) are not joined
///   min_depth_mm       float   500 [mm]   nearer readings are ignored (Kinect v2: 0.5 m)
///   max_depth_mm       float   4500 [mm]  further readings are ignored (Kinect v2: 4.5 m)
///   fill               string  "footprint"  footprint: fill each pixel's footprint (dense); point: one colour pixel per
///                                         depth pixel (sparse)
///   threads            int     1          threads filling footprints, 1 ... 8 (same result for any value)
/// Errors: a depth image that is not gray16 or not info.depth's size; cameras with fx/fy <= 0, a bad
/// image size, non-finite X_CD or distortion, depth_unit_m <= 0.
/// Example:
///   registered:
///     type: depth_to_color
///     inputs: {depth: camera.depth, info: camera.info}
///     params: {max_depth_jump_mm: 30}
class DepthToColor final : public Node {
 public:
  struct Params {
    double max_depth_jump_mm = 30.0;
    double min_depth_mm = 500.0;
    double max_depth_mm = 4500.0;
    std::string fill = "footprint";
    std::int64_t threads = 1;
    void visit(ParamVisitor& v) {
      v.field("max_depth_jump_mm", max_depth_jump_mm,
              "neighbouring depth pixels further apart along the colour axis are not joined (depth edges)")
          .unit("mm")
          .min(0);
      v.field("min_depth_mm", min_depth_mm, "depth readings nearer than this are ignored").unit("mm").min(0);
      v.field("max_depth_mm", max_depth_mm, "depth readings further than this are ignored").unit("mm").min(0);
      v.field("fill", fill, "footprint: fill each depth pixel's footprint (dense); point: one colour pixel per depth pixel")
          .choices({"footprint", "point"});
      v.field("threads", threads, "threads filling footprints (bands of colour rows); the result does not depend on it")
          .range(1, 8);
    }
  };

  static constexpr auto kDepth = Input<Image>{"depth", "gray16 depth image, counts of info.depth_unit_m"};
  static constexpr auto kInfo = Input<RgbdCameraInfo>{"info", "the colour and depth cameras and X_CD"};
  static constexpr auto kRegistered =
      Output<Image>{"registered", "gray16 depth along the colour camera's axis [mm] at colour resolution, 0 = unknown"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Registers a depth image to the colour camera (depth per colour pixel)")
        .input(kDepth)
        .input(kInfo)
        .output(kRegistered);
  }

  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

 private:
  RegistrationOptions options_;
  DepthRegistration registration_;
};

}  // namespace pipekit::depth
