#pragma once
// What the rgbd tests share: made-up frames, camera models and ground truth that exercise every
// field, a temporary folder, a recording made through the recorder node, file helpers.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "pipekit/error.hpp"
#include "pipekit/packet.hpp"
#include "pipekit/status.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"
#include "harness_util.hpp"

namespace pipekit::rgbd::test {
using namespace pipekit::test_support;

namespace fs = std::filesystem;

/// A folder under the system's temporary folder, removed at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "pipekit-rgbd-XXXXXX").string();
    path = ::mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
inline void write_text(const fs::path& p, std::string_view text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}
/// The non-comment lines of a list file.
inline std::vector<std::string> data_lines(const fs::path& p) {
  std::vector<std::string> out;
  std::istringstream in(read_text(p));
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') out.push_back(line);
  return out;
}
/// Replaces the first `from` in a file with `to`; fails the test if it is not there.
inline void edit(const fs::path& p, std::string_view from, std::string_view to) {
  std::string s = read_text(p);
  const std::size_t at = s.find(from);
  ASSERT_NE(at, std::string::npos) << "'" << from << "' not in " << p;
  s.replace(at, from.size(), to);
  write_text(p, s);
}

constexpr int kColorW = 64;
constexpr int kColorH = 36;
constexpr int kDepthW = 32;
constexpr int kDepthH = 24;

/// A bgr8 frame that differs in every pixel, channel and frame; rows padded by `padding` bytes
/// holding a value a writer that ignored the stride would copy.
inline Image color_frame(int n, std::size_t padding = 0) {
  Image im;
  im.width = kColorW;
  im.height = kColorH;
  im.format = PixelFormat::kBgr8;
  im.frame_id = "color";
  im.stride = static_cast<std::size_t>(kColorW) * 3 + padding;
  im.buffer = std::make_shared<std::uint8_t[]>(im.stride * kColorH);
  for (int y = 0; y < kColorH; ++y) {
    std::uint8_t* r = im.mutable_row(y);
    for (int i = 0; i < kColorW * 3; ++i) r[i] = static_cast<std::uint8_t>((y * 37 + i * 11 + n * 53) % 256);
    std::memset(r + kColorW * 3, 0xA5, padding);
  }
  return im;
}

/// A gray16 depth frame with the whole 16-bit range: 0 (no return), 65535, and values whose high and
/// low bytes differ (a byte-order mistake shows).
inline Image depth_frame(int n) {
  Image im = Image::allocate(kDepthW, kDepthH, PixelFormat::kGray16, "depth");
  for (int y = 0; y < kDepthH; ++y) {
    auto* r = reinterpret_cast<std::uint16_t*>(im.mutable_row(y));
    for (int x = 0; x < kDepthW; ++x) r[x] = static_cast<std::uint16_t>((y * 2654 + x * 977 + n * 4099) % 65536);
  }
  reinterpret_cast<std::uint16_t*>(im.mutable_row(0))[0] = 0;
  reinterpret_cast<std::uint16_t*>(im.mutable_row(1))[1] = 65535;
  return im;
}

inline RgbdCameraInfo camera_info() {
  RgbdCameraInfo info;
  info.color = CameraInfo{"color", kColorW, kColorH, 1059.4, 1068.3, 31.24, 17.77, {0.1, -0.2, 0.001, -0.002, 0.05}};
  info.depth = CameraInfo{"depth", kDepthW, kDepthH, 365.5, 365.5, 15.9, 11.4, {0.0905, -0.268, 0, 0, 0.0951}};
  info.X_CD = Pose{{0.052, -0.0013, 0.0021}, {0.9999500004166653, 0.0099998333341667, 0, 0}};
  info.depth_unit_m = 0.001;
  return info;
}

inline GroundTruth ground_truth(int n) {
  GroundTruth gt;
  gt.frame = static_cast<std::uint64_t>(n);
  gt.X_BC = Pose{{1.2773, 0.5737, 0.3205}, {0.5, -0.5, 0.5, -0.5}};
  GroundTruthObject a;
  a.id = 3;
  a.class_id = 7;
  a.label = "pepsi \"can\"\\ \xC3\xA9";  // quotes, a backslash and UTF-8 survive
  a.X_BO = Pose{{0.8 + 0.001 * n, 0.2, 0.0}, {0.7071067811865476, 0, 0, 0.7071067811865475}};
  a.height_m = 0.1155;
  a.box = BoxPx{10.25F, 4.5F, 30.125F + static_cast<float>(n), 33.0F};
  a.visible_fraction = 0.875;
  a.attached = false;
  GroundTruthObject b;
  b.id = 9;
  b.class_id = 20;
  b.label = "box";
  b.X_BO = Pose{{0.5, 0.7, 0.01}, {1, 0, 0, 0}};
  b.height_m = 0.1214;
  b.box = BoxPx{0, 0, 1, 1};
  b.visible_fraction = 1.0 / 3.0;
  b.attached = true;
  gt.objects = {a, b};
  return gt;
}

inline bool same_pixels(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.format != b.format) return false;
  const std::size_t row_bytes = static_cast<std::size_t>(a.width) * bytes_per_pixel(a.format);
  for (int y = 0; y < a.height; ++y)
    if (std::memcmp(a.row(y), b.row(y), row_bytes) != 0) return false;
  return true;
}

inline void expect_same_pose(const Pose& a, const Pose& b) {
  EXPECT_EQ(a.position_m.x, b.position_m.x);
  EXPECT_EQ(a.position_m.y, b.position_m.y);
  EXPECT_EQ(a.position_m.z, b.position_m.z);
  EXPECT_EQ(a.orientation.w, b.orientation.w);
  EXPECT_EQ(a.orientation.x, b.orientation.x);
  EXPECT_EQ(a.orientation.y, b.orientation.y);
  EXPECT_EQ(a.orientation.z, b.orientation.z);
}

inline void expect_same_truth(const GroundTruth& a, const GroundTruth& b) {
  EXPECT_EQ(a.frame, b.frame);
  expect_same_pose(a.X_BC, b.X_BC);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const GroundTruthObject& x = a.objects[i];
    const GroundTruthObject& y = b.objects[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.class_id, y.class_id);
    EXPECT_EQ(x.label, y.label);
    expect_same_pose(x.X_BO, y.X_BO);
    EXPECT_EQ(x.height_m, y.height_m);
    EXPECT_EQ(x.box.x1, y.box.x1);
    EXPECT_EQ(x.box.y1, y.box.y1);
    EXPECT_EQ(x.box.x2, y.box.x2);
    EXPECT_EQ(x.box.y2, y.box.y2);
    EXPECT_EQ(x.visible_fraction, y.visible_fraction);
    EXPECT_EQ(x.attached, y.attached);
  }
}

/// The timestamps the recordings of these tests use [ns]: irregular spacing, as a real camera's.
inline std::vector<std::int64_t> default_stamps() {
  return {1'000'000'000, 1'033'333'333, 1'066'700'001, 1'100'000'000};
}

/// Records frames n = 0, 1, ... at `stamps` through rgbd_recorder (with ground truth unless
/// `with_truth` is false, in which case ground_truth.jsonl is removed afterwards).
inline void make_recording(const fs::path& folder, const std::vector<std::int64_t>& stamps = default_stamps(),
                           bool with_truth = true, const std::string& extra_params = "") {
  testing::NodeHarness h("rgbd_recorder", "{folder: '" + folder.string() + "'" + extra_params + "}");
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    const Timestamp t(stamps[i]);
    h.push("color", color_frame(static_cast<int>(i)), t);
    h.push("depth", depth_frame(static_cast<int>(i)), t);
    h.push("info", camera_info(), t);
    h.push("ground_truth", ground_truth(static_cast<int>(i)), t);
  }
  ASSERT_TRUE(ran_ok(h.run()));
  if (!with_truth) fs::remove(folder / "ground_truth.jsonl");
}

}  // namespace pipekit::rgbd::test
