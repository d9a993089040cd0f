#include "gt_detections.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "random.hpp"

namespace pipekit::experiments {

void GtDetections::configure(Config& cfg) { params_ = cfg.params<Params>(); }

Status GtDetections::process(Context& ctx) {
  const GroundTruth& gt = ctx.get(kGroundTruth);
  int width = static_cast<int>(params_.image_width);
  int height = static_cast<int>(params_.image_height);
  if (const RgbdCameraInfo* info = ctx.try_get(kInfo)) {
    if (info->color.width <= 0 || info->color.height <= 0)
      return Status::error("info.color is " + std::to_string(info->color.width) + "x" +
                           std::to_string(info->color.height) + ": each side must be > 0 px");
    width = info->color.width;
    height = info->color.height;
  }
  Detections out;
  out.frame_id = params_.frame_id;
  out.image_width = width;
  out.image_height = height;
  for (const GroundTruthObject& o : gt.objects) {
    const BoxPx& b = o.box;
    const std::string who = "ground-truth object " + std::to_string(o.id) + " (" + o.label + ")";
    if (!std::isfinite(b.x1) || !std::isfinite(b.y1) || !std::isfinite(b.x2) || !std::isfinite(b.y2))
      return Status::error(who + " has a non-finite box");
    if (!(o.visible_fraction >= 0.0 && o.visible_fraction <= 1.0))
      return Status::error(who + " has visible fraction " + std::to_string(o.visible_fraction) + ", outside 0 ... 1");
    if (b.x2 < b.x1 || b.y2 < b.y1) return Status::error(who + " has a box with x2 < x1 or y2 < y1");
    if (o.attached && !params_.include_attached) continue;
    if (o.visible_fraction < params_.min_visible_fraction || o.visible_fraction <= 0.0) continue;
    if (b.width() < params_.min_box_px || b.height() < params_.min_box_px || b.width() <= 0 || b.height() <= 0)
      continue;
    Detection d;
    d.class_id = o.class_id;
    d.label = o.label;
    d.score = 1.0F;
    d.box = b;
    if (params_.jitter_px > 0.0) {
      const auto edge = [&](int k) {
        return static_cast<float>(params_.jitter_px * normal(static_cast<std::uint64_t>(params_.seed), gt.frame,
                                                             static_cast<std::uint64_t>(o.id),
                                                             static_cast<std::uint64_t>(k)));
      };
      const float cx = b.center_x();
      const float cy = b.center_y();
      d.box.x1 += edge(0);
      d.box.y1 += edge(1);
      d.box.x2 += edge(2);
      d.box.y2 += edge(3);
      // Noise must not turn a box inside out: keep at least a pixel around the old centre.
      if (d.box.x2 - d.box.x1 < 1.0F) d.box.x1 = cx - 0.5F, d.box.x2 = cx + 0.5F;
      if (d.box.y2 - d.box.y1 < 1.0F) d.box.y1 = cy - 0.5F, d.box.y2 = cy + 0.5F;
    }
    const auto fw = static_cast<float>(width);
    const auto fh = static_cast<float>(height);
    d.box.x1 = std::clamp(d.box.x1, 0.0F, fw);
    d.box.x2 = std::clamp(d.box.x2, 0.0F, fw);
    d.box.y1 = std::clamp(d.box.y1, 0.0F, fh);
    d.box.y2 = std::clamp(d.box.y2, 0.0F, fh);
    if (d.box.width() <= 0.0F || d.box.height() <= 0.0F) continue;  // entirely off the image
    d.truncated = d.box.x1 <= 0.0F || d.box.y1 <= 0.0F || d.box.x2 >= fw || d.box.y2 >= fh;
    out.items.push_back(std::move(d));
  }
  ctx.emit(kDetections, std::move(out));
  return Status::ok();
}

}  // namespace pipekit::experiments
