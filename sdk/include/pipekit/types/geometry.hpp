#pragma once
// Rigid poses as plain numbers, so that every plugin can read them whatever maths library it uses
// (pipekit/types/eigen.hpp converts to and from Eigen).
//
// Naming: X_AB is the pose of frame B in frame A; a point p_B in B is X_AB * p_B in A. Frames used
// across the project: "base" (the robot base {0} of the paper), "color" and "depth" (the Kinect's two
// cameras, optical convention: z forward, x right, y down), "flange", "tool".

#include <string>

#include "pipekit/type.hpp"

namespace pipekit {

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

/// A unit quaternion (Hamilton, w first).
struct Quat {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

/// A rigid transform: rotation, then translation [m].
struct Pose {
  Vec3 position_m;
  Quat orientation;
};

/// A pose with the names of its two frames: X_parent_child.
struct Transform {
  std::string parent_frame;
  std::string child_frame;
  Pose pose;
};

}  // namespace pipekit

PIPEKIT_PAYLOAD_TYPE(pipekit::Pose, "pipekit/Pose")
PIPEKIT_PAYLOAD_TYPE(pipekit::Transform, "pipekit/Transform")
