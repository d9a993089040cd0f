#pragma once

#include <string>

#include "calibration.hpp"
#include "pipekit/node.hpp"
#include "pipekit/types/localisation.hpp"

namespace pipekit::localiser {

/// pixel_to_base: the paper's eq. 16 — each sampled grasp point from the colour camera's frame into
/// the robot base frame {0}, with the camera pose from a calibration file:
/// p_B = X_BC * (p_C + depth_offset * p_C / |p_C|) (the offset corrects the range along the ray).
/// A sample without a position (no depth, outside the image) passes through flagged, its p_B NaN:
/// nothing downstream can mistake it for a place to go.
///
/// Inputs:
///   samples      pipekit/ObjectSamples     grasp points in the colour camera frame
/// Outputs:
///   objects      pipekit/LocalisedObjects  the same objects in the robot base, with X_BC
/// Params:
///   calibration  path  the shipped configs/calib/sim_cell.yaml   camera pose (X_BC) and depth offset
/// Example:
///   localiser:
///     type: pixel_to_base
///     params: {calibration: ../configs/calib/cell.yaml}
///     inputs: {samples: sampler.samples}
class PixelToBase final : public Node {
 public:
  struct Params {
    Path calibration;
    void visit(ParamVisitor& v) {
      v.field("calibration", calibration,
              "calibration file with the camera pose X_BC and the depth offset; not set: the shipped "
              "configs/calib/sim_cell.yaml");
    }
  };
  static constexpr auto kSamples = Input<ObjectSamples>{"samples", "grasp points in the colour camera frame"};
  static constexpr auto kObjects = Output<LocalisedObjects>{"objects", "the objects in the robot base frame"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Camera-frame grasp points into the robot base frame (the paper's eq. 16)")
        .input(kSamples)
        .output(kObjects);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

 private:
  CameraCalibration calibration_;
};

}  // namespace pipekit::localiser
