#include "rgbd_replay.hpp"

#include <map>
#include <system_error>
#include <utility>

namespace pipekit::rgbd {
namespace fs = std::filesystem;

void RgbdReplay::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  folder_ = params_.folder.value;
  std::error_code ec;
  if (!fs::is_directory(folder_, ec))
    cfg.fail("folder", fs::exists(folder_, ec) ? "'" + folder_.string() + "' is not a folder"
                                               : "no recording folder '" + folder_.string() + "'");
  try {
    camera_ = read_camera_yaml(folder_ / kCameraFile);
    const std::vector<Association> frames = read_associations(folder_ / kAssociations);
    if (frames.empty()) cfg.fail("folder", (folder_ / kAssociations).string() + ": the recording has no frames");
    std::map<std::int64_t, GroundTruth> truth;
    const fs::path gt_file = folder_ / kGroundTruthFile;
    const bool has_truth = fs::exists(gt_file, ec);
    if (has_truth) truth = read_ground_truth(gt_file);
    for (const Association& a : frames) {
      Frame f{a, std::nullopt};
      if (has_truth) {
        auto it = truth.find(a.t_color.ns);
        if (it == truth.end())
          cfg.fail("folder", gt_file.string() + ": no line for the frame at " + format_timestamp(a.t_color) + " (" +
                                 (folder_ / kAssociations).string() + ":" + std::to_string(a.line) + ")");
        f.ground_truth = std::move(it->second);
      }
      frames_.push_back(std::move(f));
    }
    // The first frame is read through, so that a recording of the wrong kind (sizes, bit depths) fails now.
    const Association& first = frames_.front().files;
    try {
      (void)read_color_image(folder_ / first.color_file, camera_.color.width, camera_.color.height);
      (void)read_depth_image(folder_ / first.depth_file, camera_.depth.width, camera_.depth.height);
    } catch (const FormatError& e) {
      cfg.fail("folder", std::string(e.what()) + " (" + (folder_ / kAssociations).string() + ":" +
                             std::to_string(first.line) + ")");
    }
  } catch (const FormatError& e) {
    cfg.fail("folder", e.what());
  }
  const Duration span = frames_.back().files.t_color - frames_.front().files.t_color;
  Duration gap = seconds_to_duration(params_.loop_gap_s);
  if (gap.count() == 0 && frames_.size() > 1) gap = span / static_cast<std::int64_t>(frames_.size() - 1);
  if (params_.loop && gap.count() == 0)
    cfg.fail("loop_gap_s", "a recording of one frame has no frame spacing: set loop_gap_s (> 0) to loop it");
  pass_length_ = span + gap;
}

Duration RgbdReplay::offset(std::size_t i, std::int64_t pass) const {
  return (frames_[i].files.t_color - frames_.front().files.t_color) + pass_length_ * pass;
}

Status RgbdReplay::process(Context& ctx) {
  if (ctx.stop_requested()) return Status::end_of_stream();
  if (params_.frames > 0 && emitted_ >= params_.frames) return Status::end_of_stream();
  if (next_ == frames_.size()) {
    if (!params_.loop) return Status::end_of_stream();
    next_ = 0;
    ++pass_;
  }
  if (!started_) {
    started_ = true;
    // Paced on the run's clock from the moment the first frame goes out, whatever the stamps.
    pace_origin_ = ctx.now();
    start_ = params_.stamp == "recorded" ? frames_.front().files.t_color : pace_origin_;
  }
  const bool paced = params_.rate == "recorded";
  const Duration off = offset(next_, pass_);
  if (paced && ctx.now() < pace_origin_ + off) {
    ctx.wake_at(pace_origin_ + off);
    return Status::ok();
  }
  const Timestamp stamp = start_ + off;
  const Frame& f = frames_[next_];
  ++next_;
  ++emitted_;
  // Not before the next frame is due, whatever becomes of this one.
  const bool more = (next_ < frames_.size() || params_.loop) && (params_.frames == 0 || emitted_ < params_.frames);
  if (paced && more) {
    const bool wraps = next_ == frames_.size();
    ctx.wake_at(pace_origin_ + offset(wraps ? 0 : next_, wraps ? pass_ + 1 : pass_));
  }

  Image color;
  Image depth;
  try {
    color = read_color_image(folder_ / f.files.color_file, camera_.color.width, camera_.color.height);
    depth = read_depth_image(folder_ / f.files.depth_file, camera_.depth.width, camera_.depth.height);
  } catch (const FormatError& e) {
    return Status::error(std::string(e.what()) + " (" + (folder_ / kAssociations).string() + ":" +
                         std::to_string(f.files.line) + ")");
  }
  ctx.emit(kColor, std::move(color), stamp);
  ctx.emit(kDepth, std::move(depth), stamp);
  ctx.emit(kInfo, camera_, stamp);
  if (f.ground_truth) ctx.emit(kGroundTruth, *f.ground_truth, stamp);
  return Status::ok();
}

}  // namespace pipekit::rgbd
