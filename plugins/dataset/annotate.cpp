#include "annotate.hpp"

#include <cmath>
#include <unordered_map>
#include <vector>

#include "pipekit_dataset/labels.hpp"

namespace pipekit::dataset {

void Annotate::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  if (params_.difficult_visible_fraction < params_.min_visible_fraction)
    cfg.fail("difficult_visible_fraction", "must be at least min_visible_fraction (" +
                                               std::to_string(params_.min_visible_fraction) + ")");
  std::string error;
  if (!pattern_.parse(params_.name_pattern, error))
    cfg.fail("name_pattern", "'" + params_.name_pattern + "' " + error);
}

Status Annotate::process(Context& ctx) {
  const Packet& image_packet = ctx.packet(kImage);
  const Image& image = image_packet.get<Image>();
  const GroundTruth& truth = ctx.get(kGroundTruth);
  const Image* labels = ctx.try_get(kLabels);
  if (labels != nullptr && labels->empty()) labels = nullptr;  // a camera without labels for this frame

  if (image.empty()) return Status::error("the image is empty");
  if (image.format != PixelFormat::kBgr8)
    return Status::error(std::string("the image is ") + pixel_format_name(image.format) + "; annotate needs bgr8");
  if (labels != nullptr) {
    if (labels->format != PixelFormat::kGray16)
      return Status::error(std::string("the labels image is ") + pixel_format_name(labels->format) +
                           "; it must be gray16 (an object id per pixel)");
    if (labels->width != image.width || labels->height != image.height)
      return Status::error("the labels image is " + std::to_string(labels->width) + "x" +
                           std::to_string(labels->height) + " but the colour image is " +
                           std::to_string(image.width) + "x" + std::to_string(image.height));
  }

  const std::string frame_text = "ground truth of frame " + std::to_string(truth.frame);
  // The tight box of every object id in the label image, when there is one.
  struct Extent {
    int x1 = 1 << 30, y1 = 1 << 30, x2 = -1, y2 = -1;
  };
  std::unordered_map<int, Extent> extents;
  if (labels != nullptr) {
    for (int y = 0; y < labels->height; ++y) {
      const auto* row = reinterpret_cast<const std::uint16_t*>(labels->row(y));
      for (int x = 0; x < labels->width; ++x) {
        if (row[x] == 0) continue;
        Extent& e = extents[row[x]];
        e.x1 = std::min(e.x1, x);
        e.x2 = std::max(e.x2, x);
        e.y1 = std::min(e.y1, y);
        e.y2 = std::max(e.y2, y);
      }
    }
  }

  AnnotatedImage out;
  out.name = pattern_.format(truth.frame, image_packet.sequence());
  out.image = image;
  out.boxes.frame_id = image.frame_id;
  out.boxes.image_width = image.width;
  out.boxes.image_height = image.height;
  std::unordered_map<int, std::uint16_t> mask_value;  // object id -> k + 1

  for (const GroundTruthObject& o : truth.objects) {
    const std::string who = frame_text + ": object " + std::to_string(o.id);
    if (o.label.empty()) return Status::error(who + " (class " + std::to_string(o.class_id) + ") has an empty label");
    if (const std::string why = class_name_problem(o.label); !why.empty()) return Status::error(who + ": " + why);
    if (o.class_id <= 0)
      return Status::error(who + " (" + o.label + ") has class_id " + std::to_string(o.class_id) +
                           "; class ids start at 1 (0 is the background)");
    if (!std::isfinite(o.visible_fraction) || o.visible_fraction < 0 || o.visible_fraction > 1)
      return Status::error(who + " (" + o.label + ") has visible_fraction " + std::to_string(o.visible_fraction) +
                           "; it must be within 0 ... 1");
    if (o.visible_fraction < params_.min_visible_fraction) continue;

    BoxPx box = o.box;
    if (labels != nullptr) {
      const auto it = extents.find(o.id);
      if (it == extents.end()) continue;  // not a single pixel of it in view
      const Extent& e = it->second;
      box = {static_cast<float>(e.x1), static_cast<float>(e.y1), static_cast<float>(e.x2 + 1),
             static_cast<float>(e.y2 + 1)};
    } else {
      // A renderer's box may overshoot the border by rounding; more than that is a broken camera.
      if (const std::string why = box_problem(box, image.width, image.height, 0.5F); !why.empty())
        return Status::error(who + " (" + o.label + "): " + why);
      box.x1 = std::max(box.x1, 0.0F);
      box.y1 = std::max(box.y1, 0.0F);
      box.x2 = std::min(box.x2, static_cast<float>(image.width));
      box.y2 = std::min(box.y2, static_cast<float>(image.height));
    }
    if (box.width() < params_.min_box_px || box.height() < params_.min_box_px) continue;

    if (out.boxes.items.size() == 65535)
      return Status::error(frame_text + ": more than 65535 labelled objects (the masks are 16-bit)");
    Detection d;
    d.class_id = o.class_id;
    d.label = o.label;
    d.score = kClearScore;
    d.difficult = o.visible_fraction < params_.difficult_visible_fraction;
    d.box = box;
    out.boxes.items.push_back(std::move(d));
    if (labels != nullptr) mask_value[o.id] = static_cast<std::uint16_t>(out.boxes.items.size());
  }

  Image masks;
  if (labels != nullptr) {
    masks = Image::allocate(labels->width, labels->height, PixelFormat::kGray16, labels->frame_id);
    for (int y = 0; y < labels->height; ++y) {
      const auto* in = reinterpret_cast<const std::uint16_t*>(labels->row(y));
      auto* m = reinterpret_cast<std::uint16_t*>(masks.mutable_row(y));
      for (int x = 0; x < labels->width; ++x) {
        if (in[x] == 0) continue;
        const auto it = mask_value.find(in[x]);
        if (it != mask_value.end()) m[x] = it->second;
      }
    }
  }
  ctx.emit(kAnnotated, std::move(out));
  ctx.emit(kMasks, std::move(masks));
  return Status::ok();
}

}  // namespace pipekit::dataset
