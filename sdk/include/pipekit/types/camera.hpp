#pragma once
// Camera models published with every frame, so that every consumer uses the numbers the frame was
// made with.

#include <array>
#include <string>

#include "pipekit/type.hpp"
#include "pipekit/types/geometry.hpp"

namespace pipekit {

/// A pinhole camera with Brown-Conrady distortion (OpenCV's k1, k2, p1, p2, k3 order): a point
/// (x, y, z) in the camera's optical frame (z forward, x right, y down) projects to
/// u = fx * x' + cx, v = fy * y' + cy, with x' = x / z, y' = y / z distorted.
struct CameraInfo {
  std::string frame_id;  ///< "color", "depth", ...
  int width = 0;         ///< [px]
  int height = 0;        ///< [px]
  double fx = 0.0;       ///< [px]
  double fy = 0.0;       ///< [px]
  double cx = 0.0;       ///< [px]
  double cy = 0.0;       ///< [px]
  std::array<double, 5> distortion{};  ///< k1, k2, p1, p2, k3; all zero for an ideal pinhole
};

/// The two cameras of an RGB-D sensor and how they sit relative to each other.
struct RgbdCameraInfo {
  CameraInfo color;
  CameraInfo depth;
  Pose X_CD;                    ///< the depth camera's frame in the colour camera's frame
  double depth_unit_m = 0.001;  ///< metres per depth count (1 mm: 16-bit depth images in millimetres)
};

}  // namespace pipekit

PIPEKIT_PAYLOAD_TYPE(pipekit::CameraInfo, "pipekit/CameraInfo")
PIPEKIT_PAYLOAD_TYPE(pipekit::RgbdCameraInfo, "pipekit/RgbdCameraInfo")
