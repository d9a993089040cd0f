#include "augment.hpp"

#include <cmath>
#include <set>
#include <string>

#include "pipekit_dataset/labels.hpp"

namespace pipekit::dataset {
namespace {

/// A pipekit image and an OpenCV header over the same pixels: OpenCV writes straight into the
/// buffer that travels in the packet.
struct Canvas {
  Image image;
  cv::Mat mat;
};

Canvas new_canvas(const Image& like) {
  Canvas c;
  c.image = Image::allocate_for_overwrite(like.width, like.height, PixelFormat::kBgr8, like.frame_id);
  c.mat = cv::Mat(c.image.height, c.image.width, CV_8UC3, c.image.mutable_data(), c.image.stride);
  return c;
}

cv::Mat wrap(const Image& im, int type) {
  // OpenCV has no read-only Mat; nothing here writes through this header.
  return cv::Mat(im.height, im.width, type, const_cast<std::uint8_t*>(im.data()), im.stride);
}

}  // namespace

void Augment::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  std::set<std::string> tags;
  for (const double a : params_.angles_deg) {
    if (!std::isfinite(a) || a == 0.0 || std::abs(a) >= 180.0)
      cfg.fail("angles_deg", "angle " + std::to_string(a) +
                                 " deg: every angle must be non-zero and within -180 ... 180 deg (the original "
                                 "is always included)");
    if (!tags.insert(angle_tag(a)).second)
      cfg.fail("angles_deg", "angle " + angle_tag(a) + " deg is listed twice");
  }
  if (params_.blur_kernel_px != 0 && params_.blur_kernel_px % 2 == 0)
    cfg.fail("blur_kernel_px", "must be odd (or 0 for no blur), not " + std::to_string(params_.blur_kernel_px));
  if (params_.blur_kernel_px == 1 && params_.blur_sigma_px > 0)
    cfg.fail("blur_kernel_px", "a 1 px kernel does not blur; use 3 or more (or 0 for no blur)");
  variants_ = make_variants(params_.angles_deg, params_.noise_sigma > 0, params_.blur_kernel_px != 0);
}

Status Augment::process(Context& ctx) {
  const Packet& packet = ctx.packet(kAnnotated);
  const AnnotatedImage& in = packet.get<AnnotatedImage>();
  const Image* masks = ctx.try_get(kMasks);
  if (masks != nullptr && masks->empty()) masks = nullptr;

  const std::string who = "sample '" + in.name + "'";
  if (in.name.empty()) return Status::error("a sample has no name");
  if (in.image.empty()) return Status::error(who + ": the image is empty");
  if (in.image.format != PixelFormat::kBgr8)
    return Status::error(who + ": the image is " + pixel_format_name(in.image.format) + "; augment needs bgr8");
  const int w = in.image.width;
  const int h = in.image.height;
  const std::vector<Detection>& boxes = in.boxes.items;
  for (std::size_t k = 0; k < boxes.size(); ++k)
    if (const std::string why = box_problem(boxes[k].box, w, h); !why.empty())
      return Status::error(who + ": " + box_name(k, boxes[k]) + ": " + why);

  cv::Mat mask;
  MaskBoxes before;
  if (masks != nullptr) {
    if (masks->format != PixelFormat::kGray16)
      return Status::error(who + ": the masks image is " + pixel_format_name(masks->format) + "; it must be gray16");
    if (masks->width != w || masks->height != h)
      return Status::error(who + ": the masks image is " + std::to_string(masks->width) + "x" +
                           std::to_string(masks->height) + " but the image is " + std::to_string(w) + "x" +
                           std::to_string(h));
    mask = wrap(*masks, CV_16UC1);
    int bad = 0;
    if (!boxes_from_mask(mask, boxes.size(), before, bad))
      return Status::error(who + ": the masks hold value " + std::to_string(bad) + " but the sample has " +
                           std::to_string(boxes.size()) + " boxes");
  }

  const cv::Mat src = wrap(in.image, CV_8UC3);
  std::int64_t k = 0;
  std::size_t v = 0;
  while (v < variants_.size()) {
    const double angle = variants_[v].angle_deg;
    // The base picture of this angle, and its boxes.
    Image base_image;
    cv::Mat base;
    std::vector<Detection> kept;
    if (angle == 0.0) {
      base_image = in.image;  // shares the pixels: the original is not copied
      base = src;
      kept = boxes;
    } else {
      Canvas c = new_canvas(in.image);
      const cv::Matx23d M = rotation_about_centre(w, h, angle);
      rotate_image(src, M, c.mat);
      CV_Assert(c.mat.data == c.image.data());
      base_image = c.image;
      base = c.mat;
      MaskBoxes after;
      if (!mask.empty()) {
        int bad = 0;
        (void)boxes_from_mask(rotate_labels(mask, M), boxes.size(), after, bad);  // values were checked above
      }
      for (std::size_t b = 0; b < boxes.size(); ++b) {
        BoxPx box;
        double kept_fraction = 0.0;
        if (!mask.empty() && before.pixels[b] > 0) {
          if (after.pixels[b] == 0) continue;
          box = after.boxes[b];
          kept_fraction = static_cast<double>(after.pixels[b]) / static_cast<double>(before.pixels[b]);
        } else {
          const std::optional<ClippedBox> clipped = rotate_and_clip_box(boxes[b].box, M, w, h);
          if (!clipped) continue;
          box = clipped->box;
          kept_fraction = clipped->kept_fraction;
        }
        if (kept_fraction < params_.min_kept_fraction) continue;
        if (box.width() < params_.min_box_px || box.height() < params_.min_box_px) continue;
        Detection d = boxes[b];
        d.box = box;
        kept.push_back(std::move(d));
      }
    }

    for (; v < variants_.size() && variants_[v].angle_deg == angle; ++v, ++k) {
      const Variant& var = variants_[v];
      AnnotatedImage out;
      out.name = in.name + var.suffix;
      out.boxes = in.boxes;
      out.boxes.items = kept;
      switch (var.effect) {
        case Variant::Effect::kPlain:
          out.image = base_image;
          break;
        case Variant::Effect::kNoise: {
          Canvas c = new_canvas(in.image);
          add_gaussian_noise(base, params_.noise_sigma, seed_for(static_cast<std::uint64_t>(params_.seed), out.name),
                             c.mat);
          CV_Assert(c.mat.data == c.image.data());
          out.image = std::move(c.image);
          break;
        }
        case Variant::Effect::kBlur: {
          Canvas c = new_canvas(in.image);
          gaussian_blur(base, params_.blur_kernel_px, params_.blur_sigma_px, c.mat);
          CV_Assert(c.mat.data == c.image.data());
          out.image = std::move(c.image);
          break;
        }
      }
      ctx.emit(kAugmented, std::move(out), Timestamp(packet.timestamp().ns + k));
    }
  }
  return Status::ok();
}

}  // namespace pipekit::dataset
