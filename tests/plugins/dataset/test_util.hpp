#pragma once
// Helpers shared by the dataset plugin's tests: a scratch folder, synthetic samples, running a node.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "pipekit/error.hpp"
#include "pipekit/packet.hpp"
#include "pipekit/status.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::dataset::test {

namespace fs = std::filesystem;

// The harness connects every input of the node under test, optional ones included, so a node with
// an optional input is only invoked when a packet is pushed there too. The tests push an empty
// image to `labels` (annotate) and `masks` (augment), which both nodes read as "none for this
// frame", exactly what annotate sends on `masks` when the camera gives no labels.

inline ::testing::AssertionResult ran_ok(const Status& s) {
  if (s.is_ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << (s.is_error() ? "error: " : "end of stream: ") << s.message();
}

/// A fresh folder under the system's temporary folder, removed with everything in it at the end.
class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (fs::temp_directory_path() / "pipekit_dataset_XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) ADD_FAILURE() << "mkdtemp: " << std::strerror(errno);
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// An OpenCV header over a pipekit image (no copy).
inline cv::Mat as_mat(const Image& im) {
  const int type = im.format == PixelFormat::kGray16 ? CV_16UC1
                   : im.format == PixelFormat::kGray8 ? CV_8UC1
                                                       : CV_8UC3;
  return cv::Mat(im.height, im.width, type, const_cast<std::uint8_t*>(im.data()), im.stride);
}

/// A bgr8 image of one colour.
inline Image solid(int w, int h, cv::Scalar bgr, const std::string& frame_id = "color") {
  Image im = Image::allocate(w, h, PixelFormat::kBgr8, frame_id);
  as_mat(im).setTo(bgr);
  return im;
}

inline Detection detection(int class_id, const std::string& label, BoxPx box, bool difficult = false) {
  Detection d;
  d.class_id = class_id;
  d.label = label;
  d.score = 1.0F;
  d.difficult = difficult;
  d.box = box;
  return d;
}

inline AnnotatedImage sample(const std::string& name, Image image, std::vector<Detection> items) {
  AnnotatedImage a;
  a.name = name;
  a.boxes.frame_id = image.frame_id;
  a.boxes.image_width = image.width;
  a.boxes.image_height = image.height;
  a.boxes.items = std::move(items);
  a.image = std::move(image);
  return a;
}

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::vector<std::string> read_lines(const fs::path& p) {
  std::vector<std::string> lines;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// The message of a run that is expected to fail in configure or process (or of a harness that
/// refuses the parameters).
template <class Push>
std::string run_error(std::string_view type, const std::string& yaml, Push push) {
  try {
    testing::NodeHarness h(type, yaml);
    push(h);
    const Status s = h.run();
    return s.is_error() ? s.message() : std::string();
  } catch (const Error& e) {
    return e.what();
  }
}

}  // namespace pipekit::dataset::test
