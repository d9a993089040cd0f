#pragma once
// What the real camera nodes share: the device clock mapped onto the run's clock, a pinhole model
// from a field of view, and the camera.yaml override checked against the streams.

#include <cstdint>
#include <optional>
#include <string>

#include "pipekit/node.hpp"
#include "pipekit/types/camera.hpp"

namespace pipekit::rgbd {

/// Maps a device's frame clock onto the run's clock: the first frame is stamped with the run's
/// clock when it arrives, later frames keep the device's spacing. When the two clocks drift more
/// than `max_drift` apart (or the device's clock steps back) the mapping starts over, so a stamp
/// is never in the future by more than that nor out of order.
class DeviceClock {
 public:
  explicit DeviceClock(Duration max_drift = std::chrono::milliseconds(500)) : max_drift_(max_drift) {}
  /// `device` in the device's own unit, `unit` long.
  Timestamp stamp(std::int64_t device, Duration unit, Timestamp now);
  /// How many times the mapping started over after the first frame.
  [[nodiscard]] std::uint64_t resets() const { return resets_; }

 private:
  Duration max_drift_;
  std::optional<std::int64_t> offset_ns_;
  std::optional<Timestamp> last_;
  std::uint64_t resets_ = 0;
};

/// A distortion-free pinhole camera covering hfov x vfov [rad], the principal point at the centre.
CameraInfo pinhole_from_fov(std::string frame_id, int width, int height, double hfov_rad, double vfov_rad);

/// Reads `file` (camera.yaml format) and checks that its cameras are the streams' sizes; calls
/// cfg.fail("camera_file", ...) with the file's FILE:LINE message otherwise.
RgbdCameraInfo camera_override(Config& cfg, const std::string& file, int color_width, int color_height, int depth_width,
                               int depth_height);

}  // namespace pipekit::rgbd
