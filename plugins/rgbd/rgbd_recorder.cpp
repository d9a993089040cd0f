#include "rgbd_recorder.hpp"

#include <cerrno>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <system_error>

#include "recording.hpp"

namespace pipekit::rgbd {
namespace {

namespace fs = std::filesystem;

std::string errno_message(int err) { return std::error_code(err, std::generic_category()).message(); }

/// The entries of a recording folder that overwrite: true may remove.
bool is_recording_entry(const std::string& name) {
  for (const char* n : {kColorDir, kDepthDir, kColorList, kDepthList, kAssociations, kCameraFile, kGroundTruthFile})
    if (name == n) return true;
  // Temporary files of an interrupted write.
  return name.size() > 5 && name.front() == '.' && name.ends_with(".tmp");
}

}  // namespace

RgbdRecorder::~RgbdRecorder() { stop(); }

void RgbdRecorder::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  folder_ = params_.folder.value;
  std::error_code ec;
  if (fs::exists(folder_, ec) && !fs::is_directory(folder_, ec))
    cfg.fail("folder", "'" + folder_.string() + "' exists and is not a folder");
  if (fs::is_directory(folder_, ec)) {
    std::vector<fs::path> entries;
    for (const fs::directory_entry& e : fs::directory_iterator(folder_, ec)) entries.push_back(e.path());
    if (ec) cfg.fail("folder", "cannot list '" + folder_.string() + "': " + ec.message());
    if (!entries.empty() && !params_.overwrite)
      cfg.fail("folder", "'" + folder_.string() + "' is not empty; set overwrite: true to replace the recording in it");
    for (const fs::path& p : entries)
      if (!is_recording_entry(p.filename().string()))
        cfg.fail("folder", "'" + folder_.string() + "' holds '" + p.filename().string() +
                               "', which is not part of a recording; refusing to overwrite the folder");
    for (const fs::path& p : entries) {
      fs::remove_all(p, ec);
      if (ec) cfg.fail("folder", "cannot remove '" + p.string() + "': " + ec.message());
    }
  }
  for (const fs::path& dir : {folder_, folder_ / kColorDir, folder_ / kDepthDir}) {
    fs::create_directories(dir, ec);
    if (ec) cfg.fail("folder", "cannot create folder '" + dir.string() + "': " + ec.message());
  }

  if (params_.color_format == "jpg") {
    color_ext_ = ".jpg";
    color_params_ = {cv::IMWRITE_JPEG_QUALITY, params_.jpeg_quality};
  } else {
    color_ext_ = ".png";
    color_params_ = {cv::IMWRITE_PNG_COMPRESSION, params_.png_compression};
  }
  depth_params_ = {cv::IMWRITE_PNG_COMPRESSION, params_.png_compression};

  open_list(cfg, color_list_, kColorList, "# color images (pipekit rgbd_recorder)\n# timestamp filename\n");
  open_list(cfg, depth_list_, kDepthList, "# depth images (pipekit rgbd_recorder)\n# timestamp filename\n");
  open_list(
      cfg, associations_, kAssociations,
      "# color and depth images of one frame (pipekit rgbd_recorder)\n# timestamp rgb_file timestamp depth_file\n");
  ground_truth_.path = folder_ / kGroundTruthFile;  // opened with the first ground truth
  if (params_.threads > 1)
    for (int i = 0; i < params_.threads; ++i) workers_.emplace_back([this] { worker(); });
}

void RgbdRecorder::open_list(Config& cfg, ListFile& list, const char* name, const std::string& header) {
  list.path = folder_ / name;
  list.file = std::fopen(list.path.c_str(), "w");
  if (list.file == nullptr) cfg.fail("folder", "cannot create '" + list.path.string() + "': " + errno_message(errno));
  if (std::fputs(header.c_str(), list.file) < 0 || std::fflush(list.file) != 0)
    cfg.fail("folder", "cannot write '" + list.path.string() + "': " + errno_message(errno));
}

std::string RgbdRecorder::append(ListFile& list, const std::string& line) {
  if (list.file == nullptr) {
    list.file = std::fopen(list.path.c_str(), "a");
    if (list.file == nullptr) return "cannot create '" + list.path.string() + "': " + errno_message(errno);
  }
  // One write per line, flushed: a crash leaves whole lines only.
  const std::string text = line + "\n";
  if (std::fwrite(text.data(), 1, text.size(), list.file) != text.size() || std::fflush(list.file) != 0)
    return "cannot write '" + list.path.string() + "': " + errno_message(errno);
  return {};
}

Status RgbdRecorder::process(Context& ctx) {
  const Timestamp t = ctx.timestamp();
  const std::string ts = format_timestamp(t);
  const auto fail = [&](const std::string& why) { return Status::error("frame " + ts + ": " + why); };
  const Image& color = ctx.get(kColor);
  const Image& depth = ctx.get(kDepth);
  // Latched by the pipeline (a camera that sends its info once), info may not have arrived yet.
  const RgbdCameraInfo* info_or_null = ctx.try_get(kInfo);
  if (info_or_null == nullptr) return fail("no camera info has arrived yet (info is latched and empty)");
  const RgbdCameraInfo& info = *info_or_null;
  const GroundTruth* gt = ctx.try_get(kGroundTruth);

  if (last_ && t <= *last_)
    return fail("not after the previous frame " + format_timestamp(*last_) + " (timestamps must increase)");
  if (color.empty()) return fail("the color image is empty");
  if (depth.empty()) return fail("the depth image is empty");
  if (color.format != PixelFormat::kBgr8)
    return fail(std::string("the color image is ") + pixel_format_name(color.format) + "; rgbd_recorder records bgr8");
  if (depth.format != PixelFormat::kGray16)
    return fail(std::string("the depth image is ") + pixel_format_name(depth.format) +
                "; rgbd_recorder records gray16");
  const auto size_check = [&](const Image& im, const CameraInfo& c, const char* which) -> std::string {
    if (im.width == c.width && im.height == c.height) return {};
    return std::string("the ") + which + " image is " + std::to_string(im.width) + "x" + std::to_string(im.height) +
           " px but info." + which + " says " + std::to_string(c.width) + "x" + std::to_string(c.height);
  };
  if (std::string why = size_check(color, info.color, "color"); !why.empty()) return fail(why);
  if (std::string why = size_check(depth, info.depth, "depth"); !why.empty()) return fail(why);
  if (camera_ && !same_camera(*camera_, info))
    return fail("the camera info differs from the first frame's (camera.yaml); a recording holds one camera model");
  if (!camera_) {
    // Checked as the replay will check it, so that a recording that cannot be read is not made.
    if (!(info.depth_unit_m > 0) || !(info.color.fx > 0) || !(info.depth.fx > 0) || !(info.color.fy > 0) ||
        !(info.depth.fy > 0))
      return fail("the camera info has a non-positive focal length or depth unit");
    try {
      write_text_file(folder_ / kCameraFile, camera_yaml(info));
    } catch (const FormatError& e) {
      return fail(e.what());
    }
    camera_ = info;
  }
  last_ = t;

  auto job = std::make_shared<Job>();
  job->ts = ts;
  job->t = t;
  job->color = color;  // shares the pixels: packets are immutable
  job->depth = depth;
  if (gt != nullptr) job->ground_truth = *gt;
  if (workers_.empty()) {
    if (std::string why = write_images(*job); !why.empty()) return fail(why);
    if (std::string why = append_lines(*job); !why.empty()) return fail(why);
    return Status::ok();
  }
  // Earlier frames' failures are reported now; this frame is queued all the same.
  Status earlier = commit(2 * workers_.size() - 1);
  {
    std::lock_guard lk(m_);
    pending_.push_back(job);
    todo_.push_back(job);
  }
  work_cv_.notify_one();
  return earlier;
}

Status RgbdRecorder::end_of_stream(Context& /*ctx*/) {
  if (workers_.empty()) return Status::ok();
  return commit(0);
}

std::string RgbdRecorder::write_images(const Job& job) const {
  try {
    write_image_file(folder_ / (std::string(kColorDir) + "/" + job.ts + color_ext_), as_mat(job.color), color_params_);
    write_image_file(folder_ / (std::string(kDepthDir) + "/" + job.ts + ".png"), as_mat(job.depth), depth_params_);
  } catch (const FormatError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("cannot write the images: ") + e.what();
  }
  return {};
}

std::string RgbdRecorder::append_lines(const Job& job) {
  const std::string color_file = std::string(kColorDir) + "/" + job.ts + color_ext_;
  const std::string depth_file = std::string(kDepthDir) + "/" + job.ts + ".png";
  // Ground truth before the lists: a frame in associations.txt is complete.
  if (job.ground_truth)
    if (std::string why = append(ground_truth_, ground_truth_json(job.t, *job.ground_truth)); !why.empty()) return why;
  if (std::string why = append(color_list_, job.ts + " " + color_file); !why.empty()) return why;
  if (std::string why = append(depth_list_, job.ts + " " + depth_file); !why.empty()) return why;
  return append(associations_, job.ts + " " + color_file + " " + job.ts + " " + depth_file);
}

Status RgbdRecorder::commit(std::size_t max_waiting) {
  std::string errors;
  int failed = 0;
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lk(m_);
      if (pending_.empty()) break;
      if (!pending_.front()->done) {
        if (pending_.size() <= max_waiting) break;
        done_cv_.wait(lk, [&] { return pending_.front()->done; });
      }
      job = std::move(pending_.front());
      pending_.pop_front();
    }
    // The job is finished and no worker holds it any more: its fields are this thread's now.
    std::string why = job->error.empty() ? append_lines(*job) : job->error;
    if (!why.empty() && failed++ == 0) errors = "frame " + job->ts + ": " + why;
  }
  if (failed == 0) return Status::ok();
  if (failed > 1) errors += " (and " + std::to_string(failed - 1) + " later frame" + (failed > 2 ? "s" : "") + ")";
  return Status::error(errors);
}

void RgbdRecorder::worker() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lk(m_);
      work_cv_.wait(lk, [&] { return quit_ || !todo_.empty(); });
      if (todo_.empty()) return;  // quit, with nothing left to write
      job = std::move(todo_.front());
      todo_.pop_front();
    }
    std::string why = write_images(*job);
    {
      std::lock_guard lk(m_);
      job->error = std::move(why);
      job->done = true;
    }
    done_cv_.notify_all();
  }
}

void RgbdRecorder::stop() {
  {
    std::lock_guard lk(m_);
    quit_ = true;
  }
  work_cv_.notify_all();
  // The workers write every image still queued; then those frames are listed too (after an
  // interrupted run, whose end of stream may not have come).
  for (std::thread& w : workers_) w.join();
  if (!workers_.empty()) (void)commit(0);
  workers_.clear();
  close_all();
}

void RgbdRecorder::close_all() {
  for (ListFile* l : {&color_list_, &depth_list_, &associations_, &ground_truth_}) {
    if (l->file != nullptr) std::fclose(l->file);
    l->file = nullptr;
  }
}

}  // namespace pipekit::rgbd
