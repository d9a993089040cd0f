#include "report_files.hpp"

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <vector>

#include "pipekit_dataset/atomic_file.hpp"

namespace pipekit::experiments {

void write_file_atomically(const std::filesystem::path& file, const std::string& text) {
  if (const std::string err = dataset::write_file_atomically(file, text); !err.empty()) throw std::runtime_error(err);
}

void write_png(const std::filesystem::path& file, const cv::Mat& im) {
  std::vector<unsigned char> png;
  bool ok = false;
  try {
    ok = cv::imencode(".png", im, png);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error("cannot write " + file.string() + ": the image does not encode as PNG");
  if (const std::string err = dataset::write_file_atomically(file, png.data(), png.size()); !err.empty())
    throw std::runtime_error(err);
}

}  // namespace pipekit::experiments
