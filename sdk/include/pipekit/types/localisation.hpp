#pragma once
// From a detection to a point the robot can reach: what a depth sampler measures in the camera frame,
// and what a localiser makes of it in the robot base frame. A sample that could not be measured is
// flagged, never given a made-up position: nodes downstream must check `quality` before they act.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "pipekit/type.hpp"
#include "pipekit/types/geometry.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit {

enum class SampleQuality : std::uint8_t {
  kGood,          ///< enough valid depth: the position is a measurement
  kFewPoints,     ///< some depth, less than the sampler wants: usable with care
  kNoDepth,       ///< no valid depth in the box: no position
  kOutsideImage,  ///< the box lies (partly) outside the image the depth belongs to: no position
};

[[nodiscard]] constexpr const char* to_string(SampleQuality q) {
  switch (q) {
    case SampleQuality::kGood: return "good";
    case SampleQuality::kFewPoints: return "few points";
    case SampleQuality::kNoDepth: return "no depth";
    case SampleQuality::kOutsideImage: return "outside the image";
  }
  return "?";
}

/// True when the sample carries a position (kGood or kFewPoints).
[[nodiscard]] constexpr bool has_position(SampleQuality q) {
  return q == SampleQuality::kGood || q == SampleQuality::kFewPoints;
}

/// One detection, measured by a depth sampler in the colour camera's optical frame.
struct ObjectSample {
  Detection detection;
  Vec3 p_C;                     ///< the grasp point [m]; meaningless unless has_position(quality)
  /// The object's top above the table [m], when the sampler could tell (NaN otherwise).
  double top_height_m = std::numeric_limits<double>::quiet_NaN();
  int points = 0;               ///< depth points the measurement used
  SampleQuality quality = SampleQuality::kNoDepth;
  std::string reason;           ///< why it is not kGood
  /// The direction a parallel gripper should close along, when the object's shape says (a box: across
  /// its narrower side), a horizontal unit vector in the camera frame; NaN when it does not matter
  /// (a round object) or the sampler cannot tell. The sign is arbitrary.
  Vec3 grasp_axis_C{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
                    std::numeric_limits<double>::quiet_NaN()};
};

struct ObjectSamples {
  std::string frame_id = "color";  ///< the camera frame of p_C
  std::vector<ObjectSample> items;
};

/// One object in the robot base frame.
struct LocalisedObject {
  Detection detection;
  Vec3 p_B;                  ///< the grasp point in the base [m]; meaningless unless has_position(quality)
  double height_m = std::numeric_limits<double>::quiet_NaN();  ///< top above the table, NaN when unknown
  int points = 0;
  SampleQuality quality = SampleQuality::kNoDepth;
  std::string reason;
  /// The sample's grasp_axis_C in the base: a horizontal unit vector, or NaN (no preferred direction).
  Vec3 grasp_axis_B{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
                    std::numeric_limits<double>::quiet_NaN()};
};

struct LocalisedObjects {
  Pose X_BC;  ///< the camera pose the positions were computed with
  std::vector<LocalisedObject> items;
};

}  // namespace pipekit

PIPEKIT_PAYLOAD_TYPE(pipekit::ObjectSamples, "pipekit/ObjectSamples")
PIPEKIT_PAYLOAD_TYPE(pipekit::LocalisedObjects, "pipekit/LocalisedObjects")
