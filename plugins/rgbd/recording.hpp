#pragma once
// The on-disk RGB-D recording that rgbd_recorder writes and rgbd_replay reads (docs/rgbd.md has the
// layout): TUM RGB-D style lists and PNG folders, plus camera.yaml and ground_truth.jsonl. Everything
// here reads or writes files; nothing depends on the engine, so the cameras share it too (camera.yaml
// is also the override file of the real devices).

#include <cstdint>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "pipekit/time.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::rgbd {

/// A problem with a recording's file, its message starting "FILE:LINE: " (or "FILE: ") as far as known.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The names inside a recording folder.
inline constexpr const char* kColorDir = "rgb";
inline constexpr const char* kDepthDir = "depth";
inline constexpr const char* kColorList = "rgb.txt";
inline constexpr const char* kDepthList = "depth.txt";
inline constexpr const char* kAssociations = "associations.txt";
inline constexpr const char* kCameraFile = "camera.yaml";
inline constexpr const char* kGroundTruthFile = "ground_truth.jsonl";
/// Version of the layout, written to camera.yaml as `pipekit_rgbd: 1`.
inline constexpr int kFormatVersion = 1;

/// "12.345678901": seconds with nine decimals, so that a nanosecond timestamp survives the text.
std::string format_timestamp(Timestamp t);
/// Parses "12.345678901", "1305031102.175304", "-0.5", "7": digits with at most nine decimals.
/// std::nullopt when the text is not such a number or does not fit in 64-bit nanoseconds.
std::optional<Timestamp> parse_timestamp(std::string_view text);

/// One line of rgb.txt or depth.txt: "timestamp filename".
struct ListEntry {
  Timestamp t;
  std::string file;  ///< relative to the recording folder
  int line = 0;      ///< 1-based line in the list
};
/// One line of associations.txt: "t_color color_file t_depth depth_file" (TUM's associate.py output).
struct Association {
  Timestamp t_color;
  std::string color_file;
  Timestamp t_depth;
  std::string depth_file;
  int line = 0;
};

/// Reads a TUM "timestamp filename" list: '#' lines and blank lines are skipped, timestamps must
/// increase. Throws FormatError naming the file and line.
std::vector<ListEntry> read_list(const std::filesystem::path& file);
/// Reads associations.txt, with the same rules (colour timestamps must increase).
std::vector<Association> read_associations(const std::filesystem::path& file);

/// camera.yaml: both cameras' intrinsics and distortion, the depth camera's pose in the colour
/// camera, the depth unit.
std::string camera_yaml(const RgbdCameraInfo& info);
/// Reads and checks camera.yaml (every value in range, no unknown keys); throws FormatError naming
/// FILE:LINE:COL.
RgbdCameraInfo read_camera_yaml(const std::filesystem::path& file);

/// One line of ground_truth.jsonl (no newline): every field of `gt`, keyed by the frame's timestamp.
std::string ground_truth_json(Timestamp t, const GroundTruth& gt);
/// Reads ground_truth.jsonl into timestamp (ns) -> ground truth; throws FormatError naming FILE:LINE.
std::map<std::int64_t, GroundTruth> read_ground_truth(const std::filesystem::path& file);

/// Whether two camera models are the same, number for number.
bool same_camera(const RgbdCameraInfo& a, const RgbdCameraInfo& b);

/// A cv::Mat header over an Image's pixels (no copy); the Image must outlive it.
cv::Mat as_mat(const Image& image);
/// An Image that shares a cv::Mat's pixels (no copy): the Mat's buffer lives as long as the Image.
Image to_image(const cv::Mat& mat, PixelFormat format, std::string frame_id);

/// Encodes `mat` as `ext` (".png", ".jpg") and writes it to `file` through a hidden temporary file
/// renamed when complete, so a reader (or a crash) never leaves half an image. Throws FormatError.
void write_image_file(const std::filesystem::path& file, const cv::Mat& mat, const std::vector<int>& params);
/// Writes text to `file` the same way.
void write_text_file(const std::filesystem::path& file, const std::string& text);

/// Reads a colour image (8-bit, 3 channels, width x height) as bgr8; a depth image (16-bit, 1
/// channel) as gray16. Throws FormatError naming the file and what is wrong with it.
Image read_color_image(const std::filesystem::path& file, int width, int height);
Image read_depth_image(const std::filesystem::path& file, int width, int height);

}  // namespace pipekit::rgbd
