#pragma once

#include <cstdint>
#include <string>

#include "pipekit/node.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::experiments {

/// gt_detections: the oracle detector. Every ground-truth object that is visible enough becomes a
/// detection with its true class and label, score 1 and the tight box of its visible pixels, so an
/// experiment measures the localisation error alone, without the detector's. `jitter_px` adds
/// Gaussian noise to each box edge (seeded by seed, frame and object id: the same run gives the same
/// boxes) to emulate a detector's box noise; the box centre then moves by jitter_px / sqrt(2) in x and
/// in y. A real detector replaces this node by changing its `type:`.
///
/// Inputs:
///   ground_truth  pipekit/GroundTruth     the objects of a frame (sim_kinect.ground_truth)
///   info          pipekit/RgbdCameraInfo  optional, latched: the colour image's size; without it
///                                         image_width x image_height
/// Outputs:
///   detections    pipekit/Detections      one per kept object, in ground-truth order
/// Params:
///   jitter_px             float  0 [px]     sigma of the Gaussian noise added to each box edge
///   seed                  int    0          seed of the jitter
///   min_visible_fraction  float  0.25       less visible objects are not detected, 0..1
///   min_box_px            float  4 [px]     objects with a narrower or lower box are not detected
///   include_attached      bool   false      also detect objects held by the gripper
///   frame_id              string "color"    Detections::frame_id
///   image_width           int    1920 [px]  image size without `info`
///   image_height          int    1080 [px]
/// Example:
///   detector:
///     type: gt_detections
///     params: {jitter_px: 2, seed: 1}
///     inputs: {ground_truth: camera.ground_truth, info: camera.info}
class GtDetections final : public Node {
 public:
  struct Params {
    double jitter_px = 0.0;
    std::int64_t seed = 0;
    double min_visible_fraction = 0.25;
    double min_box_px = 4.0;
    bool include_attached = false;
    std::string frame_id = "color";
    std::int64_t image_width = 1920;
    std::int64_t image_height = 1080;
    void visit(ParamVisitor& v) {
      v.field("jitter_px", jitter_px, "sigma of the Gaussian noise added to each box edge").unit("px").range(0, 100);
      v.field("seed", seed, "seed of the jitter: the same seed gives the same boxes").min(0);
      v.field("min_visible_fraction", min_visible_fraction, "objects less visible than this are not detected")
          .range(0, 1);
      v.field("min_box_px", min_box_px, "objects with a narrower or lower box are not detected").unit("px").min(0);
      v.field("include_attached", include_attached, "also detect objects held by the gripper");
      v.field("frame_id", frame_id, "the camera frame the detections are in");
      v.field("image_width", image_width, "image width when `info` is not connected").unit("px").range(1, 16384);
      v.field("image_height", image_height, "image height when `info` is not connected").unit("px").range(1, 16384);
    }
  };
  static constexpr auto kGroundTruth = Input<GroundTruth>{"ground_truth", "the objects of a frame"};
  static constexpr auto kInfo =
      Input<RgbdCameraInfo>{"info", "the colour image's size (optional)"}.optional().latched();
  static constexpr auto kDetections = Output<Detections>{"detections", "the true boxes, score 1"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Oracle detector: the ground truth's visible boxes as detections")
        .input(kGroundTruth)
        .input(kInfo)
        .output(kDetections);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

 private:
  Params params_;
};

}  // namespace pipekit::experiments
