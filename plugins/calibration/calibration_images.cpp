#include "calibration_images.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace pipekit::calibration {

namespace fs = std::filesystem;

std::vector<std::string> CalibrationImages::list(const std::string& folder, const std::string& pattern) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (!e.is_regular_file(ec)) continue;
    const std::string name = e.path().filename().string();
    if (::fnmatch(pattern.c_str(), name.c_str(), 0) == 0) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void CalibrationImages::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  std::error_code ec;
  if (!fs::is_directory(params_.folder.value, ec))
    cfg.fail("folder", "'" + params_.folder.string() + "' is not a folder");
  if (params_.pattern.empty()) cfg.fail("pattern", "the pattern must not be empty");
  files_ = list(params_.folder.string(), params_.pattern);
  if (files_.empty())
    cfg.fail("pattern", "no file in '" + params_.folder.string() + "' matches '" + params_.pattern + "'");
}

Status CalibrationImages::process(Context& ctx) {
  if (next_ >= files_.size()) return Status::end_of_stream();
  const std::string& name = files_[next_++];
  const fs::path file = params_.folder.value / name;
  cv::Mat m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (m.empty()) return Status::error("cannot read the image '" + file.string() + "'");
  if (m.depth() != CV_8U) return Status::error("'" + file.string() + "' is not an 8-bit image");
  if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
  if (m.channels() != 1 && m.channels() != 3)
    return Status::error("'" + file.string() + "' has " + std::to_string(m.channels()) + " channels (1 or 3 expected)");
  Image im = Image::allocate_for_overwrite(m.cols, m.rows, m.channels() == 1 ? PixelFormat::kGray8 : PixelFormat::kBgr8,
                                           params_.frame_id);
  for (int y = 0; y < m.rows; ++y)
    std::memcpy(im.mutable_row(y), m.ptr(y), static_cast<std::size_t>(m.cols) * m.elemSize());
  // Strictly increasing stamps (a virtual clock may not move between two files): the two outputs of
  // one file pair by timestamp downstream.
  const Timestamp ts(std::max(ctx.now().ns, last_ns_ + 1));
  last_ns_ = ts.ns;
  ctx.emit(kImage, std::move(im), ts);
  ctx.emit(kName, name, ts);
  return Status::ok();
}

}  // namespace pipekit::calibration
