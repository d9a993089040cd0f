#include "voc_source.hpp"

#include <cmath>
#include <cstring>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace pipekit::dataset {

void VocSource::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  root_ = params_.folder.value;
  std::error_code ec;
  if (root_.empty()) cfg.fail("folder", "is empty");
  if (!std::filesystem::is_directory(root_, ec)) cfg.fail("folder", "'" + root_.string() + "' is not a folder");
  if (!(params_.frame_period_s > 0.0) || !std::isfinite(params_.frame_period_s))
    cfg.fail("frame_period_s", "must be > 0 s");
  if (params_.split.empty() || params_.split.find('/') != std::string::npos)
    cfg.fail("split", "'" + params_.split + "' is not a split name such as train or val");
  const std::filesystem::path list = root_ / "ImageSets" / "Main" / (params_.split + ".txt");
  const std::filesystem::path labels = params_.labels.value.empty() ? root_ / "labels.txt" : params_.labels.value;
  std::vector<std::string> names;
  std::map<std::string, int> class_ids;
  try {
    const std::vector<std::string> classes = read_class_names(labels);
    for (std::size_t i = 0; i < classes.size(); ++i) class_ids[classes[i]] = static_cast<int>(i + 1);
  } catch (const VocReadError& e) {
    cfg.fail(params_.labels.value.empty() ? "folder" : "labels", e.what());
  }
  try {
    names = read_split_list(list);
  } catch (const VocReadError& e) {
    cfg.fail("split", e.what());
  }
  const auto first = static_cast<std::size_t>(params_.first);
  if (first >= names.size())
    cfg.fail("first", "is " + std::to_string(first) + " but " + list.string() + " lists " +
                          std::to_string(names.size()) + " images");
  std::size_t end = names.size();
  if (params_.max_images > 0) end = std::min(end, first + static_cast<std::size_t>(params_.max_images));
  for (std::size_t i = first; i < end; ++i) {
    Entry e;
    e.name = names[i];
    try {
      e.annotation = read_annotation(root_ / "Annotations" / (e.name + ".xml"), class_ids);
    } catch (const VocReadError& err) {
      cfg.fail("folder", err.what());
    }
    const std::filesystem::path jpg = root_ / "JPEGImages" / (e.name + ".jpg");
    if (!std::filesystem::is_regular_file(jpg, ec)) cfg.fail("folder", jpg.string() + ": no such image");
    entries_.push_back(std::move(e));
  }
}

Status VocSource::start(Context& ctx) {
  start_ = ctx.deterministic() ? Timestamp(0) : ctx.now();
  return Status::ok();
}

Status VocSource::process(Context& ctx) {
  if (ctx.stop_requested() || next_ >= entries_.size()) return Status::end_of_stream();
  const Entry& e = entries_[next_];
  const std::filesystem::path jpg = root_ / "JPEGImages" / (e.name + ".jpg");
  const cv::Mat m = cv::imread(jpg.string(), cv::IMREAD_COLOR);
  if (m.empty()) return Status::error(jpg.string() + ": cannot decode the image");
  if (m.cols != e.annotation.width || m.rows != e.annotation.height)
    return Status::error(jpg.string() + ": the image is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                         ", its annotation says " + std::to_string(e.annotation.width) + "x" +
                         std::to_string(e.annotation.height));
  Image im = Image::allocate_for_overwrite(m.cols, m.rows, PixelFormat::kBgr8, params_.frame_id);
  for (int y = 0; y < m.rows; ++y)
    std::memcpy(im.mutable_row(y), m.ptr<std::uint8_t>(y), static_cast<std::size_t>(m.cols) * 3);
  Detections gt;
  gt.frame_id = params_.frame_id;
  gt.image_width = m.cols;
  gt.image_height = m.rows;
  gt.items = e.annotation.objects;
  const Timestamp ts = start_ + seconds_to_duration(params_.frame_period_s * static_cast<double>(next_));
  ctx.emit(kImage, std::move(im), ts);
  ctx.emit(kGroundTruth, std::move(gt), ts);
  ++next_;
  if (params_.rate_hz > 0.0 && next_ < entries_.size())
    ctx.wake_at(start_ + seconds_to_duration(static_cast<double>(next_) / params_.rate_hz));
  return Status::ok();
}

}  // namespace pipekit::dataset
