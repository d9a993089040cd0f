#include "camera_common.hpp"

#include <cmath>

#include "recording.hpp"

namespace pipekit::rgbd {

Timestamp DeviceClock::stamp(std::int64_t device, Duration unit, Timestamp now) {
  const std::int64_t device_ns = device * unit.count();
  if (offset_ns_) {
    const Timestamp t(device_ns + *offset_ns_);
    const bool in_order = !last_ || t > *last_;
    const bool near = t - now <= max_drift_ && now - t <= max_drift_;
    if (in_order && near) {
      last_ = t;
      return t;
    }
    ++resets_;
  }
  offset_ns_ = now.ns - device_ns;
  Timestamp t = now;
  if (last_ && t <= *last_) t = *last_ + Duration(1);
  last_ = t;
  return t;
}

CameraInfo pinhole_from_fov(std::string frame_id, int width, int height, double hfov_rad, double vfov_rad) {
  CameraInfo c;
  c.frame_id = std::move(frame_id);
  c.width = width;
  c.height = height;
  c.fx = 0.5 * width / std::tan(0.5 * hfov_rad);
  c.fy = 0.5 * height / std::tan(0.5 * vfov_rad);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

RgbdCameraInfo camera_override(Config& cfg, const std::string& file, int color_width, int color_height, int depth_width,
                               int depth_height) {
  RgbdCameraInfo info;
  try {
    info = read_camera_yaml(file);
  } catch (const FormatError& e) {
    cfg.fail("camera_file", e.what());
  }
  const auto check = [&](const CameraInfo& c, int w, int h, const char* which) {
    if (c.width != w || c.height != h)
      cfg.fail("camera_file", file + ": the " + which + " camera is " + std::to_string(c.width) + "x" +
                                  std::to_string(c.height) + " px, but the " + which + " stream is " +
                                  std::to_string(w) + "x" + std::to_string(h));
  };
  check(info.color, color_width, color_height, "color");
  check(info.depth, depth_width, depth_height, "depth");
  return info;
}

}  // namespace pipekit::rgbd
