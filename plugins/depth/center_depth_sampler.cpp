#include "center_depth_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace pipekit::depth {

void undistort_pixel(const CameraInfo& cam, double u, double v, double& x, double& y) {
  const double xd = (u - cam.cx) / cam.fx;
  const double yd = (v - cam.cy) / cam.fy;
  const auto& d = cam.distortion;  // k1, k2, p1, p2, k3
  x = xd;
  y = yd;
  if (d[0] == 0 && d[1] == 0 && d[2] == 0 && d[3] == 0 && d[4] == 0) return;
  for (int it = 0; it < 20; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
    const double dx = 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
    const double dy = d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
    x = (xd - dx) / radial;
    y = (yd - dy) / radial;
  }
}

void CenterDepthSampler::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  if (params_.window_px % 2 == 0) cfg.fail("window_px", "must be odd (a window centred on the pixel), got " + std::to_string(params_.window_px));
  if (params_.min_valid > params_.window_px * params_.window_px)
    cfg.fail("min_valid", "is more than the window's " + std::to_string(params_.window_px * params_.window_px) + " pixels");
  if (params_.max_depth_mm <= params_.min_depth_mm) cfg.fail("max_depth_mm", "must be above min_depth_mm");
}

ObjectSamples sample_box_centres(const Detections& dets, const Image& depth, const RgbdCameraInfo& info,
                                 const CenterDepthSampler::Params& params) {
  const CameraInfo& cam = info.color;
  if (depth.format != PixelFormat::kGray16)
    throw std::invalid_argument(std::string("depth must be gray16, got ") + pixel_format_name(depth.format));
  if (depth.width != cam.width || depth.height != cam.height)
    throw std::invalid_argument("depth is " + std::to_string(depth.width) + "x" + std::to_string(depth.height) +
                         ", but the colour camera is " + std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                         ": register it to the colour camera first (depth_to_color)");
  if (!(cam.fx > 0) || !(cam.fy > 0)) throw std::invalid_argument("the colour camera's fx and fy must be positive");
  if (!(info.depth_unit_m > 0)) throw std::invalid_argument("the depth unit must be positive");
  if (dets.image_width != 0 && (dets.image_width != cam.width || dets.image_height != cam.height))
    throw std::invalid_argument("the detections are for a " + std::to_string(dets.image_width) + "x" +
                         std::to_string(dets.image_height) + " image, the colour camera is " + std::to_string(cam.width) +
                         "x" + std::to_string(cam.height));

  const auto lo = static_cast<std::uint16_t>(std::clamp(params.min_depth_mm * 1e-3 / info.depth_unit_m, 0.0, 65535.0));
  const auto hi = static_cast<std::uint16_t>(std::clamp(params.max_depth_mm * 1e-3 / info.depth_unit_m, 0.0, 65535.0));
  const int half = static_cast<int>(params.window_px / 2);
  ObjectSamples out;
  out.frame_id = cam.frame_id.empty() ? "color" : cam.frame_id;
  out.items.reserve(dets.items.size());
  std::vector<std::uint16_t> window;
  window.reserve(static_cast<std::size_t>(params.window_px * params.window_px));
  for (const Detection& d : dets.items) {
    ObjectSample s;
    s.detection = d;
    // Box edges are pixel boundaries (pixel i spans [i, i + 1)); the camera model puts pixel i's
    // centre at i, so the box's centre is half a pixel less.
    const double u = static_cast<double>(d.box.center_x()) - 0.5;
    const double v = static_cast<double>(d.box.center_y()) - 0.5;
    if (!std::isfinite(u) || !std::isfinite(v) || d.box.x1 < 0 || d.box.y1 < 0 || d.box.x2 > static_cast<float>(cam.width) ||
        d.box.y2 > static_cast<float>(cam.height) || d.box.x2 <= d.box.x1 || d.box.y2 <= d.box.y1) {
      s.quality = SampleQuality::kOutsideImage;
      s.reason = "the box [" + std::to_string(d.box.x1) + ", " + std::to_string(d.box.y1) + ", " + std::to_string(d.box.x2) +
                 ", " + std::to_string(d.box.y2) + "] is not inside the " + std::to_string(cam.width) + "x" +
                 std::to_string(cam.height) + " image";
      out.items.push_back(std::move(s));
      continue;
    }
    const int cu = std::clamp(static_cast<int>(std::lround(u)), 0, cam.width - 1);
    const int cv = std::clamp(static_cast<int>(std::lround(v)), 0, cam.height - 1);
    window.clear();
    for (int y = std::max(0, cv - half); y <= std::min(cam.height - 1, cv + half); ++y) {
      const auto* row = reinterpret_cast<const std::uint16_t*>(depth.row(y));
      for (int x = std::max(0, cu - half); x <= std::min(cam.width - 1, cu + half); ++x)
        if (row[x] != 0 && row[x] >= lo && row[x] <= hi) window.push_back(row[x]);
    }
    s.points = static_cast<int>(window.size());
    if (window.empty()) {
      s.quality = SampleQuality::kNoDepth;
      s.reason = "no valid depth in the " + std::to_string(params.window_px) + " px window at the box centre";
      out.items.push_back(std::move(s));
      continue;
    }
    auto mid = window.begin() + static_cast<std::ptrdiff_t>(window.size() / 2);
    std::nth_element(window.begin(), mid, window.end());
    double z_counts = *mid;
    if (window.size() % 2 == 0) {  // the mean of the two middle values
      const auto lower = *std::max_element(window.begin(), mid);
      z_counts = 0.5 * (z_counts + lower);
    }
    const double z = z_counts * info.depth_unit_m;
    double x = 0, y = 0;
    undistort_pixel(cam, u, v, x, y);
    s.p_C = {x * z, y * z, z};
    if (s.points < params.min_valid) {
      s.quality = SampleQuality::kFewPoints;
      s.reason = std::to_string(s.points) + " valid depth pixels at the box centre, fewer than " +
                 std::to_string(params.min_valid);
    } else {
      s.quality = SampleQuality::kGood;
    }
    out.items.push_back(std::move(s));
  }
  return out;
}

Status CenterDepthSampler::process(Context& ctx) {
  try {
    ctx.emit(kSamples, sample_box_centres(ctx.get(kDetections), ctx.get(kDepth), ctx.get(kInfo), params_));
  } catch (const std::invalid_argument& e) {
    return Status::error(e.what());
  }
  return Status::ok();
}

}  // namespace pipekit::depth
