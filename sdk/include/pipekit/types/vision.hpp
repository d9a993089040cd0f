#pragma once
// What detectors find and what a simulated or annotated scene knows to be true.

#include <cstdint>
#include <string>
#include <vector>

#include "pipekit/type.hpp"
#include "pipekit/types/geometry.hpp"
#include "pipekit/types/image.hpp"

namespace pipekit {

/// An axis-aligned box in image pixels: x1 <= x < x2, y1 <= y < y2 (x2, y2 exclusive, so width is
/// x2 - x1).
struct BoxPx {
  float x1 = 0.0F;
  float y1 = 0.0F;
  float x2 = 0.0F;
  float y2 = 0.0F;
  [[nodiscard]] float width() const { return x2 - x1; }
  [[nodiscard]] float height() const { return y2 - y1; }
  [[nodiscard]] float center_x() const { return 0.5F * (x1 + x2); }
  [[nodiscard]] float center_y() const { return 0.5F * (y1 + y2); }
};

struct Detection {
  int class_id = 0;    ///< 1-based class of the model's label map (0: background)
  std::string label;   ///< the class's name
  float score = 0.0F;  ///< confidence, 0 ... 1
  BoxPx box;           ///< in the image the detector ran on
  // Training labels (Pascal VOC's flags); a detector leaves them false.
  bool difficult = false;  ///< hard to see (mostly hidden): not counted against a detector that misses it
  bool truncated = false;  ///< the object extends beyond the box (the image border cut it)
};

struct Detections {
  std::string frame_id;  ///< the camera frame of the image
  int image_width = 0;   ///< [px]
  int image_height = 0;  ///< [px]
  std::vector<Detection> items;
};

/// One object as the scene knows it.
struct GroundTruthObject {
  int id = 0;                   ///< unique within the scene
  int class_id = 0;             ///< 1 ... 20 for the paper's objects
  std::string label;            ///< the class's name
  Pose X_BO;                    ///< the object's frame (bottom centre, z up) in the robot base
  double height_m = 0.0;        ///< true height of the object
  BoxPx box;                    ///< tight box of its visible pixels in the colour image
  double visible_fraction = 0;  ///< visible pixels / pixels it would cover unoccluded, 0 ... 1
  bool attached = false;        ///< held by the gripper
};

struct GroundTruth {
  std::uint64_t frame = 0;  ///< the camera frame number this describes
  Pose X_BC;                ///< the colour camera in the robot base
  std::vector<GroundTruthObject> objects;
};

/// An image with its labelled boxes, as training data travels (boxes in Detections with score 1).
struct AnnotatedImage {
  std::string name;  ///< a stable name for the sample ("000123_rot+10_noise" ...)
  Image image;
  Detections boxes;
};

}  // namespace pipekit

PIPEKIT_PAYLOAD_TYPE(pipekit::AnnotatedImage, "pipekit/AnnotatedImage")
PIPEKIT_PAYLOAD_TYPE(pipekit::Detections, "pipekit/Detections")
PIPEKIT_PAYLOAD_TYPE(pipekit::GroundTruth, "pipekit/GroundTruth")
