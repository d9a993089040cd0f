// The recording's file formats, read and written directly: timestamps, TUM lists, camera.yaml,
// ground_truth.jsonl and the image checks, with every error message pinned.

#include "recording.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>

#include "rgbd_test_util.hpp"

namespace pipekit::rgbd::test {
namespace {

using ::testing::HasSubstr;

std::string error_of(const auto& f) {
  try {
    f();
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

TEST(Timestamps, AreWrittenAsSecondsWithNineDecimals) {
  EXPECT_EQ(format_timestamp(Timestamp(12'345'678'901)), "12.345678901");
  EXPECT_EQ(format_timestamp(Timestamp(0)), "0.000000000");
  EXPECT_EQ(format_timestamp(Timestamp(7)), "0.000000007");
  EXPECT_EQ(format_timestamp(Timestamp(-1'500'000'000)), "-1.500000000");
  EXPECT_EQ(format_timestamp(Timestamp(std::numeric_limits<std::int64_t>::min())), "-9223372036.854775808");
}

TEST(Timestamps, ParseTumsMicrosecondsAndOurNanoseconds) {
  EXPECT_EQ(parse_timestamp("1305031102.175304")->ns, 1'305'031'102'175'304'000);
  EXPECT_EQ(parse_timestamp("12.345678901")->ns, 12'345'678'901);
  EXPECT_EQ(parse_timestamp("7")->ns, 7'000'000'000);
  EXPECT_EQ(parse_timestamp(".5")->ns, 500'000'000);
  EXPECT_EQ(parse_timestamp("-0.25")->ns, -250'000'000);
  for (const char* bad : {"", "-", ".", "abc", "1.2.3", "1e5", "1.1234567891", "0x10", "1,5", "99999999999"})
    EXPECT_FALSE(parse_timestamp(bad).has_value()) << bad;
}

TEST(Timestamps, SurviveTheTextExactly) {
  std::mt19937_64 rng(42);
  for (int i = 0; i < 2000; ++i) {
    const auto ns = static_cast<std::int64_t>(rng() >> 1) * ((i % 2) != 0 ? 1 : -1);
    EXPECT_EQ(parse_timestamp(format_timestamp(Timestamp(ns)))->ns, ns);
  }
}

TEST(Lists, ReadTumListsSkippingCommentsAndBlankLines) {
  TempDir d;
  // As the TUM RGB-D benchmark ships them, with a blank line, tabs and CRLF line ends added.
  write_text(d.path / "rgb.txt",
             "# color images\n# file: 'rgbd_dataset_freiburg1_xyz.bag'\n# timestamp filename\n"
             "1305031102.175304 rgb/1305031102.175304.png\r\n\n"
             "1305031102.211214\trgb/1305031102.211214.png\n   # an indented comment\n"
             "1305031102.243211 rgb/1305031102.243211.png");
  const std::vector<ListEntry> l = read_list(d.path / "rgb.txt");
  ASSERT_EQ(l.size(), 3U);
  EXPECT_EQ(l[0].t.ns, 1'305'031'102'175'304'000);
  EXPECT_EQ(l[0].file, "rgb/1305031102.175304.png");
  EXPECT_EQ(l[0].line, 4);
  EXPECT_EQ(l[1].file, "rgb/1305031102.211214.png");
  EXPECT_EQ(l[1].line, 6);
  EXPECT_EQ(l[2].line, 8);
}

TEST(Lists, ReadAssociationsOfFourColumns) {
  TempDir d;
  write_text(d.path / "associations.txt",
             "# timestamp rgb_file timestamp depth_file\n"
             "1.0 rgb/1.png 1.01 depth/1.png\n"
             "2.0 rgb/2.png 1.99 depth/2.png\n");
  const std::vector<Association> a = read_associations(d.path / "associations.txt");
  ASSERT_EQ(a.size(), 2U);
  EXPECT_EQ(a[0].t_color.ns, 1'000'000'000);
  EXPECT_EQ(a[0].t_depth.ns, 1'010'000'000);
  EXPECT_EQ(a[1].color_file, "rgb/2.png");
  EXPECT_EQ(a[1].depth_file, "depth/2.png");
  EXPECT_EQ(a[1].line, 3);
}

TEST(Lists, NameTheFileAndLineOfEveryProblem) {
  TempDir d;
  const fs::path f = d.path / "rgb.txt";
  write_text(f, "# header\n1.0 rgb/1.png\n2.0 rgb/2.png extra\n");
  EXPECT_EQ(error_of([&] { read_list(f); }),
            f.string() + ":3: expected 'timestamp filename' (2 fields), got 3 fields: '2.0 rgb/2.png extra'");
  write_text(f, "1.0 rgb/1.png\nnoon rgb/2.png\n");
  EXPECT_EQ(error_of([&] { read_list(f); }), f.string() + ":2: bad timestamp 'noon' (seconds, at most 9 decimals)");
  write_text(f, "2.0 rgb/2.png\n1.0 rgb/1.png\n");
  EXPECT_EQ(
      error_of([&] { read_list(f); }),
      f.string() + ":2: timestamp 1.000000000 is not after the previous line's 2.000000000 (timestamps must increase)");
  write_text(f, "1.0\n");
  EXPECT_EQ(error_of([&] { read_list(f); }),
            f.string() + ":1: expected 'timestamp filename' (2 fields), got 1 field: '1.0'");
  const fs::path a = d.path / "associations.txt";
  write_text(a, "1.0 rgb/1.png 1.0\n");
  EXPECT_EQ(error_of([&] { read_associations(a); }),
            a.string() +
                ":1: expected 'timestamp rgb_file timestamp depth_file' (4 fields), got 3 fields: '1.0 rgb/1.png 1.0'");
  write_text(a, "1.0 rgb/1.png x depth/1.png\n");
  EXPECT_EQ(error_of([&] { read_associations(a); }),
            a.string() + ":1: bad timestamp 'x' (seconds, at most 9 decimals)");
  EXPECT_EQ(error_of([&] { read_list(d.path / "depth.txt"); }),
            (d.path / "depth.txt").string() + ": missing (a recording has depth.txt)");
}

TEST(CameraYaml, RoundTripsEveryNumberExactly) {
  TempDir d;
  const RgbdCameraInfo info = camera_info();
  write_text(d.path / "camera.yaml", camera_yaml(info));
  const RgbdCameraInfo back = read_camera_yaml(d.path / "camera.yaml");
  EXPECT_TRUE(same_camera(info, back));
  EXPECT_EQ(back.color.distortion[3], -0.002);
  EXPECT_EQ(back.X_CD.orientation.x, 0.0099998333341667);
}

TEST(CameraYaml, WritesNumbersEveryYamlReaderTakesForNumbers) {
  RgbdCameraInfo info = camera_info();
  info.X_CD.position_m = {1e-5, 0.0002, -3.5e-12};
  const std::string text = camera_yaml(info);
  // A '.' before every exponent (YAML 1.1 readers read "1e-05" as a string), no exponent when short.
  EXPECT_NE(text.find("position_m: [1.0e-05, 0.0002, -3.5e-12]"), std::string::npos) << text;
  TempDir d;
  write_text(d.path / "camera.yaml", text);
  EXPECT_TRUE(same_camera(read_camera_yaml(d.path / "camera.yaml"), info));
}

class CameraYamlErrors : public ::testing::Test {
 protected:
  void SetUp() override { write_text(file(), camera_yaml(camera_info())); }
  [[nodiscard]] fs::path file() const { return d_.path / "camera.yaml"; }
  std::string error_after(std::string_view from, std::string_view to) {
    edit(file(), from, to);
    return error_of([&] { read_camera_yaml(file()); });
  }
  TempDir d_;
};

TEST_F(CameraYamlErrors, NameTheLineAndColumnOfABadValue) {
  // Line 4 is color:, so color.fx is on line 8 ("  fx: ..."), its value at column 7.
  EXPECT_EQ(error_after("fx: 1059.4", "fx: -1"), file().string() + ":8:7: color.fx must be > 0 px, got -1");
}

TEST_F(CameraYamlErrors, RejectEachBadValue) {
  EXPECT_THAT(error_after("width: 64", "width: 0"), HasSubstr("color.width must be 1 ... 16384 px, got 0"));
  SetUp();
  EXPECT_THAT(error_after("height: 24", "height: many"), HasSubstr("depth.height must be an integer, got 'many'"));
  SetUp();
  EXPECT_THAT(error_after("cy: 11.4", "cy: .nan"), HasSubstr("depth.cy must be finite, got '.nan'"));
  SetUp();
  EXPECT_THAT(error_after("depth_unit_m: 0.001", "depth_unit_m: 0"),
              HasSubstr("depth_unit_m must be > 0 and <= 1 m per count, got 0"));
  SetUp();
  EXPECT_THAT(error_after("[0.1, -0.2, ", "[0.1, "),
              HasSubstr("color.distortion (k1, k2, p1, p2, k3) must be a list of 5 numbers"));
  SetUp();
  EXPECT_THAT(error_after("orientation_wxyz: [0.9999500004166653", "orientation_wxyz: [0.9"),
              HasSubstr("X_CD.orientation_wxyz must be a unit quaternion, its norm is 0.900"));
  SetUp();
  EXPECT_THAT(error_after("  fy: 365.5", "  fy: 365.5\n  fz: 1"),
              HasSubstr("unknown key 'fz' in depth (known: frame_id, width, height, fx, fy, cx, cy, distortion)"));
  SetUp();
  EXPECT_THAT(error_after("  cx: 31.24\n", ""), HasSubstr("color has no 'cx'"));
  SetUp();
  EXPECT_THAT(error_after("pipekit_rgbd: 1", "pipekit_rgbd: 2"),
              HasSubstr("pipekit_rgbd: 2 is not a version this build reads (1)"));
  SetUp();
  EXPECT_THAT(error_after("color:\n", "color: [\n"), HasSubstr(": not valid YAML: "));
  write_text(file(), "- a list\n");
  EXPECT_EQ(error_of([&] { read_camera_yaml(file()); }),
            file().string() + ":1:1: must be a map with color, depth, X_CD and depth_unit_m");
  fs::remove(file());
  EXPECT_EQ(error_of([&] { read_camera_yaml(file()); }), file().string() + ": missing");
}

TEST(GroundTruthJson, RoundTripsEveryField) {
  TempDir d;
  const fs::path f = d.path / "ground_truth.jsonl";
  write_text(f, ground_truth_json(Timestamp(1'000'000'000), ground_truth(0)) + "\n" +
                    ground_truth_json(Timestamp(1'033'333'333), ground_truth(1)) + "\n");
  const std::map<std::int64_t, GroundTruth> back = read_ground_truth(f);
  ASSERT_EQ(back.size(), 2U);
  expect_same_truth(back.at(1'000'000'000), ground_truth(0));
  expect_same_truth(back.at(1'033'333'333), ground_truth(1));
}

TEST(GroundTruthJson, ErrorsNameTheFileAndLine) {
  TempDir d;
  const fs::path f = d.path / "ground_truth.jsonl";
  const std::string good = ground_truth_json(Timestamp(1'000'000'000), ground_truth(0));
  write_text(f, good + "\n{\"timestamp\": \"2.0\", \"frame\": 1, \"X_BC\": 3, \"objects\": []}\n");
  EXPECT_THAT(error_of([&] { read_ground_truth(f); }), HasSubstr(f.string() + ":2:"));
  EXPECT_THAT(error_of([&] { read_ground_truth(f); }), HasSubstr("X_BC must be a map"));
  write_text(f, good + "\n" + good + "\n");
  EXPECT_THAT(error_of([&] { read_ground_truth(f); }), HasSubstr("a second line for timestamp 1.000000000"));
  write_text(f, good + "\n{\"timestamp\": \"2.0\", \"frame\": 1, \"X_BC\"\n");
  EXPECT_THAT(error_of([&] { read_ground_truth(f); }), HasSubstr(f.string() + ":2:"));
  EXPECT_THAT(error_of([&] { read_ground_truth(f); }), HasSubstr("not a JSON object"));
  write_text(f,
             "{\"timestamp\": \"2.0\", \"frame\": 1, \"X_BC\": {\"position_m\": [0, 0, 0], \"orientation_wxyz\": [1, "
             "0, 0, 0]}}\n");
  EXPECT_EQ(error_of([&] { read_ground_truth(f); }), f.string() + ":1:1: the line has no 'objects'");
  write_text(f, "{\"timestamp\": \"2.0\", \"frame\": 1, \"colour\": 1}\n");
  EXPECT_THAT(error_of([&] { read_ground_truth(f); }), HasSubstr("unknown key 'colour' in a ground-truth line"));
}

TEST(Images, AreCheckedForFormatAndSize) {
  TempDir d;
  const fs::path depth8 = d.path / "depth8.png";
  cv::imwrite(depth8.string(), cv::Mat(kDepthH, kDepthW, CV_8UC1, cv::Scalar(7)));
  EXPECT_EQ(error_of([&] { read_depth_image(depth8, kDepthW, kDepthH); }),
            depth8.string() + ": a 8-bit 1-channel image; depth images must be 16-bit 1-channel PNG");
  const fs::path depth16 = d.path / "depth16.png";
  cv::imwrite(depth16.string(), cv::Mat(kDepthH, kDepthW, CV_16UC1, cv::Scalar(700)));
  EXPECT_EQ(error_of([&] { read_depth_image(depth16, kDepthW + 1, kDepthH); }),
            depth16.string() + ": 32x24 px, but camera.yaml gives the depth camera 33x24");
  const Image im = read_depth_image(depth16, kDepthW, kDepthH);
  EXPECT_EQ(im.format, PixelFormat::kGray16);
  EXPECT_EQ(reinterpret_cast<const std::uint16_t*>(im.row(3))[5], 700);
  EXPECT_EQ(error_of([&] { read_color_image(depth16, kDepthW, kDepthH); }),
            depth16.string() + ": a 16-bit 1-channel image; colour images must be 8-bit 3-channel (bgr8)");
  const fs::path rgba = d.path / "rgba.png";
  cv::imwrite(rgba.string(), cv::Mat(4, 4, CV_8UC4, cv::Scalar(1, 2, 3, 4)));
  EXPECT_EQ(error_of([&] { read_color_image(rgba, 4, 4); }),
            rgba.string() + ": a 8-bit 4-channel image; colour images must be 8-bit 3-channel (bgr8)");
  const fs::path text = d.path / "text.png";
  write_text(text, "not a picture");
  EXPECT_EQ(error_of([&] { read_color_image(text, 4, 4); }),
            text.string() + ": cannot decode (not a PNG or JPEG image, or truncated)");
  EXPECT_EQ(error_of([&] { read_color_image(d.path / "gone.png", 4, 4); }),
            (d.path / "gone.png").string() + ": missing");
}

TEST(Images, ShareTheDecodersBufferAndKeepItAlive) {
  cv::Mat m(3, 5, CV_16UC1, cv::Scalar(1234));
  const std::uint8_t* pixels = m.data;
  const Image im = to_image(m, PixelFormat::kGray16, "depth");
  m.release();  // the Image keeps the buffer
  EXPECT_EQ(im.data(), pixels);
  EXPECT_EQ(im.stride, 10U);
  EXPECT_EQ(reinterpret_cast<const std::uint16_t*>(im.row(2))[4], 1234);
}

}  // namespace
}  // namespace pipekit::rgbd::test
