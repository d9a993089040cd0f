#pragma once
// The simulated cell for the samplers' accuracy: one object of the paper's localisation protocol at one
// of its four positions (sim_world placement paper_position), or at a seeded pose in a grasp region
// (placement grasp_region), seen by sim_kinect with every depth error on; the ground truth boxes are
// the detections. Shared by the reduced check in
// pcl_depth_sampler_test.cpp and the full 20 x 4 sweep (sampler_accuracy, docs/depth.md).

#include <string>
#include <vector>

#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::depth::test {

struct CellFrame {
  Image depth;
  RgbdCameraInfo info;
  GroundTruth truth;
  Detections detections;  ///< the ground truth's boxes of the visible objects
};

/// Renders object `object` (1 ... 20) at paper position `position` (1 ... 4), camera seed `seed`.
CellFrame render_cell(int object, int position, int seed);

/// Renders object `object` at a seeded pose in grasp region `region` (1 ... 6; sim_world placement
/// grasp_region, pose seed `pose_seed`), camera seed `seed`.
CellFrame render_cell_in_region(int object, int region, int pose_seed, int seed);

/// Errors of one sampler's sample against the ground truth, in the robot base [mm] (NaN: none).
struct SampleError {
  bool has_position = false;
  double dx_mm = 0, dy_mm = 0, dh_mm = 0;  ///< measured - true; dh NaN when the sampler gives no height
  std::string reason;
};

/// Runs the node `type` with `params_yaml` on the frame (pcl_depth_sampler on the raw depth;
/// center_depth_sampler on depth_to_color's registration) and compares its sample of the object with
/// the truth through the calibration's X_BC.
SampleError sample_error(const CellFrame& frame, const std::string& type, const std::string& params_yaml);

/// The repository's configs/ path of a file.
std::string source_file(const std::string& relative);

}  // namespace pipekit::depth::test
