#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pipekit/node.hpp"
#include "pipekit/types/image.hpp"

namespace pipekit::calibration {

/// calibration_images: reads the image files of a folder whose names match a pattern, in name order,
/// one per invocation: a set of calibration photographs (or the frames a hand-eye run saved) as a stream.
/// An image that cannot be read stops the run with its file name.
///
/// Outputs:
///   image     pipekit/Image   bgr8 (colour files) or gray8 (grey files), frame_id as set
///   name      pipekit/String  the file name (no folder), same timestamp
/// Params:
///   folder    path    required  the folder (relative to the YAML file)
///   pattern   string  "*.png"   shell wildcard for the file names (fnmatch: *, ?, [...])
///   frame_id  string  "color"   the camera frame the images belong to
/// Example:
///   images:
///     type: calibration_images
///     params: {folder: /usr/share/doc/opencv-doc/examples/data, pattern: "left[0-9]*.jpg"}
class CalibrationImages final : public Node {
 public:
  struct Params {
    Path folder;
    std::string pattern = "*.png";
    std::string frame_id = "color";
    void visit(ParamVisitor& v) {
      v.field("folder", folder, "folder holding the images").required();
      v.field("pattern", pattern, "shell wildcard the file names must match (*, ?, [...])");
      v.field("frame_id", frame_id, "camera frame the images belong to");
    }
  };
  static constexpr auto kImage = Output<Image>{"image", "one image per file, in name order"};
  static constexpr auto kName = Output<std::string>{"name", "the file name of each image"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Reads the images of a folder in name order (calibration photographs)")
        .output(kImage)
        .output(kName);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

  /// The matching regular files of `folder`, sorted by name.
  [[nodiscard]] static std::vector<std::string> list(const std::string& folder, const std::string& pattern);

 private:
  Params params_;
  std::vector<std::string> files_;
  std::size_t next_ = 0;
  std::int64_t last_ns_ = -1;
};

}  // namespace pipekit::calibration
