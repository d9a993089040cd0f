#include "color_blob_detector.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "pipekit/data.hpp"

namespace pipekit::ssd {

void ColorBlobDetector::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  std::filesystem::path file = params_.stats.value;
  if (file.empty()) {
    file = find_data_file("models/color_blob/class_stats.yaml");
    if (file.empty())
      cfg.fail("stats", "not set, and no models/color_blob/class_stats.yaml found in " + data_dirs_text());
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) cfg.fail("stats", "file '" + file.string() + "' does not exist");
  try {
    stats_ = blob::load_stats(file.string());
  } catch (const std::exception& e) {
    cfg.fail("stats", e.what());
  }
  if (!params_.roi.empty() &&
      (params_.roi.size() != 4 || params_.roi[0] < 0 || params_.roi[1] < 0 || params_.roi[2] < 1 || params_.roi[3] < 1))
    cfg.fail("roi", "must be [x, y, w, h] with x, y >= 0 and w, h >= 1 (px), or empty for the whole image");
  if (params_.max_area_px < params_.min_area_px) cfg.fail("max_area_px", "must be >= min_area_px");
  keep_.assign(stats_.classes.size(), params_.classes.empty() ? 1 : 0);
  for (const std::string& name : params_.classes) {
    auto it = std::find_if(stats_.classes.begin(), stats_.classes.end(), [&](const auto& c) { return c.label == name; });
    if (it == stats_.classes.end()) {
      std::string names;
      for (const auto& c : stats_.classes) names += (names.empty() ? "" : ", ") + c.label;
      cfg.fail("classes", "'" + name + "' is not a class of '" + file.string() + "' (classes: " + names + ")");
    }
    keep_[static_cast<std::size_t>(it - stats_.classes.begin())] = 1;
  }
}

Status ColorBlobDetector::process(Context& ctx) {
  const Image& image = ctx.get(kImage);
  if (image.format != PixelFormat::kBgr8 && image.format != PixelFormat::kRgb8)
    return Status::error(std::string("input image is ") + pixel_format_name(image.format) +
                         "; color_blob_detector takes bgr8 or rgb8");
  if (image.empty()) return Status::error("input image is empty");
  if (image.stride < static_cast<std::size_t>(image.width) * 3)
    return Status::error("input image: the stride (" + std::to_string(image.stride) + " bytes) is shorter than a row");
  cv::Rect roi(0, 0, image.width, image.height);
  if (!params_.roi.empty()) {
    roi = cv::Rect(static_cast<int>(params_.roi[0]), static_cast<int>(params_.roi[1]), static_cast<int>(params_.roi[2]),
                   static_cast<int>(params_.roi[3]));
    if (roi.x + roi.width > image.width || roi.y + roi.height > image.height)
      return Status::error("roi [" + std::to_string(roi.x) + ", " + std::to_string(roi.y) + ", " +
                           std::to_string(roi.width) + ", " + std::to_string(roi.height) + "] does not fit in the " +
                           std::to_string(image.width) + " x " + std::to_string(image.height) + " input image");
  }
  const cv::Mat src(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data()), image.stride);
  cv::Mat bgr = src(roi);
  if (image.format == PixelFormat::kRgb8) {
    cv::cvtColor(bgr, rgb_to_bgr_, cv::COLOR_RGB2BGR);
    bgr = rgb_to_bgr_;
  }
  blob::segment(bgr, stats_.table, stats_.downscale, stats_.open_px, seg_);

  const int ds = seg_.downscale;
  const double area_scale = static_cast<double>(ds) * ds;
  Detections out;
  out.frame_id = image.frame_id;
  out.image_width = image.width;
  out.image_height = image.height;
  for (int i = 1; i < seg_.count; ++i) {
    const int* st = seg_.stats.ptr<int>(i);
    const double area = st[cv::CC_STAT_AREA] * area_scale;
    if (area < static_cast<double>(params_.min_area_px) || area > static_cast<double>(params_.max_area_px)) continue;
    const cv::Rect box(st[cv::CC_STAT_LEFT], st[cv::CC_STAT_TOP], st[cv::CC_STAT_WIDTH], st[cv::CC_STAT_HEIGHT]);
    cv::compare(seg_.labels(box), cv::Scalar(i), component_, cv::CMP_EQ);
    blob::Features f{};
    if (!blob::features(seg_.small, component_, box, lab_, f)) continue;
    // Posterior over the classes (equal priors, diagonal Gaussians).
    std::vector<double> log_like(stats_.classes.size());
    for (std::size_t c = 0; c < stats_.classes.size(); ++c) {
      const double d2 = blob::distance2(f, stats_.classes[c]);
      double log_norm = 0;
      for (double s : stats_.classes[c].stddev) log_norm += std::log(std::max(s, 1e-3));
      log_like[c] = -0.5 * d2 - log_norm;
    }
    std::size_t arg = 0;
    double best_ll = -std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < log_like.size(); ++c)
      if (log_like[c] > best_ll) {
        best_ll = log_like[c];
        arg = c;
      }
    const std::size_t best = arg;
    if (keep_[best] == 0) continue;
    if (std::sqrt(blob::distance2(f, stats_.classes[best]) / blob::kFeatures) > params_.max_distance) continue;
    double z = 0;
    for (double ll : log_like) z += std::exp(ll - best_ll);
    const double score = 1.0 / z;
    if (score < params_.score_threshold) continue;
    Detection d;
    d.class_id = stats_.classes[best].id;
    d.label = stats_.classes[best].label;
    d.score = static_cast<float>(score);
    d.box = {static_cast<float>(roi.x + box.x * ds), static_cast<float>(roi.y + box.y * ds),
             static_cast<float>(roi.x + (box.x + box.width) * ds), static_cast<float>(roi.y + (box.y + box.height) * ds)};
    out.items.push_back(std::move(d));
  }
  std::stable_sort(out.items.begin(), out.items.end(), [](const Detection& a, const Detection& b) { return a.score > b.score; });
  if (params_.top_k > 0 && out.items.size() > static_cast<std::size_t>(params_.top_k))
    out.items.resize(static_cast<std::size_t>(params_.top_k));
  ctx.emit(kDetections, std::move(out));
  return Status::ok();
}

}  // namespace pipekit::ssd
