// rgbd_recorder through the SDK harness: the folder layout it writes, what it refuses, overwrite.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "rgbd_test_util.hpp"

namespace pipekit::rgbd::test {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::NodeHarness;

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(RgbdRecorder, WritesTheDocumentedLayout) {
  TempDir d;
  const fs::path rec = d.path / "rec";  // created by the recorder
  make_recording(rec, {1'000'000'000, 1'033'333'333});
  EXPECT_THAT(entries(rec), ElementsAre("associations.txt", "camera.yaml", "depth", "depth.txt", "ground_truth.jsonl",
                                        "rgb", "rgb.txt"));
  EXPECT_THAT(entries(rec / "rgb"), ElementsAre("1.000000000.png", "1.033333333.png"));
  EXPECT_THAT(entries(rec / "depth"), ElementsAre("1.000000000.png", "1.033333333.png"));
  EXPECT_EQ(read_text(rec / "rgb.txt"),
            "# color images (pipekit rgbd_recorder)\n# timestamp filename\n"
            "1.000000000 rgb/1.000000000.png\n1.033333333 rgb/1.033333333.png\n");
  EXPECT_EQ(read_text(rec / "depth.txt"),
            "# depth images (pipekit rgbd_recorder)\n# timestamp filename\n"
            "1.000000000 depth/1.000000000.png\n1.033333333 depth/1.033333333.png\n");
  EXPECT_EQ(read_text(rec / "associations.txt"),
            "# color and depth images of one frame (pipekit rgbd_recorder)\n# timestamp rgb_file timestamp depth_file\n"
            "1.000000000 rgb/1.000000000.png 1.000000000 depth/1.000000000.png\n"
            "1.033333333 rgb/1.033333333.png 1.033333333 depth/1.033333333.png\n");
  const std::string cam = read_text(rec / "camera.yaml");
  EXPECT_THAT(cam, HasSubstr("pipekit_rgbd: 1\n"));
  EXPECT_THAT(cam, HasSubstr("depth_unit_m: 0.001"));
  EXPECT_THAT(cam, HasSubstr("color:\n  frame_id: \"color\"\n  width: 64\n  height: 36\n  fx: 1059.4\n  fy: 1068.3\n"
                             "  cx: 31.24\n  cy: 17.77\n  distortion: [0.1, -0.2, 0.001, -0.002, 0.05]"));
  EXPECT_THAT(cam, HasSubstr("X_CD:"));
  EXPECT_THAT(cam, HasSubstr("  position_m: [0.052, -0.0013, 0.0021]\n  orientation_wxyz: [0.9999500004166653, "
                             "0.0099998333341667, 0, 0]"));
  const std::vector<std::string> gt = data_lines(rec / "ground_truth.jsonl");
  ASSERT_EQ(gt.size(), 2U);
  EXPECT_THAT(
      gt[0],
      HasSubstr("{\"timestamp\": \"1.000000000\", \"frame\": 0, \"X_BC\": {\"position_m\": [1.2773, 0.5737, 0.3205]"));
  EXPECT_THAT(gt[1], HasSubstr("\"label\": \"pepsi \\\"can\\\"\\\\ \xC3\xA9\""));
  // 16-bit depth and 8-bit colour PNGs, exactly the pixels given.
  const cv::Mat depth = cv::imread((rec / "depth" / "1.033333333.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_16UC1);
  const Image want = depth_frame(1);
  EXPECT_EQ(depth.at<std::uint16_t>(5, 7), reinterpret_cast<const std::uint16_t*>(want.row(5))[7]);
  const cv::Mat color = cv::imread((rec / "rgb" / "1.000000000.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(color.type(), CV_8UC3);
  EXPECT_EQ(color.at<cv::Vec3b>(2, 3)[2], color_frame(0).row(2)[3 * 3 + 2]);
}

TEST(RgbdRecorder, HonoursTheStrideOfPaddedRows) {
  TempDir d;
  NodeHarness h("rgbd_recorder", "{folder: '" + d.path.string() + "'}");
  h.push("color", color_frame(3, 5), Timestamp(0));
  h.push("depth", depth_frame(3), Timestamp(0));
  h.push("info", camera_info(), Timestamp(0));
  h.push("ground_truth", ground_truth(3), Timestamp(0));
  ASSERT_TRUE(ran_ok(h.run()));
  const cv::Mat color = cv::imread((d.path / "rgb" / "0.000000000.png").string(), cv::IMREAD_UNCHANGED);
  const Image want = color_frame(3);  // the same pixels, unpadded
  ASSERT_EQ(color.cols, kColorW);
  for (int y = 0; y < kColorH; ++y) ASSERT_EQ(std::memcmp(color.ptr(y), want.row(y), kColorW * 3), 0) << "row " << y;
}

TEST(RgbdRecorder, WritesJpegColourWhenAsked) {
  TempDir d;
  make_recording(d.path, {0, 100'000'000}, true, ", color_format: jpg, jpeg_quality: 90");
  EXPECT_THAT(entries(d.path / "rgb"), ElementsAre("0.000000000.jpg", "0.100000000.jpg"));
  EXPECT_THAT(data_lines(d.path / "rgb.txt"),
              ElementsAre("0.000000000 rgb/0.000000000.jpg", "0.100000000 rgb/0.100000000.jpg"));
  EXPECT_THAT(entries(d.path / "depth"), ElementsAre("0.000000000.png", "0.100000000.png"));  // depth stays lossless
}

TEST(RgbdRecorder, RefusesANonEmptyFolder) {
  TempDir d;
  make_recording(d.path);
  NodeHarness h("rgbd_recorder", "{folder: '" + d.path.string() + "'}");
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(),
              HasSubstr("'" + d.path.string() + "' is not empty; set overwrite: true to replace the recording in it"));
  EXPECT_EQ(data_lines(d.path / "associations.txt").size(), 4U);  // untouched
}

TEST(RgbdRecorder, OverwriteReplacesAnEarlierRecording) {
  TempDir d;
  make_recording(d.path);
  make_recording(d.path, {5'000'000'000}, false, ", overwrite: true");
  EXPECT_THAT(data_lines(d.path / "associations.txt"),
              ElementsAre("5.000000000 rgb/5.000000000.png 5.000000000 depth/5.000000000.png"));
  EXPECT_THAT(entries(d.path / "rgb"), ElementsAre("5.000000000.png"));
}

TEST(RgbdRecorder, OverwriteNeverDeletesWhatIsNotARecording) {
  TempDir d;
  write_text(d.path / "thesis.tex", "precious");
  NodeHarness h("rgbd_recorder", "{folder: '" + d.path.string() + "', overwrite: true}");
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(),
              HasSubstr("holds 'thesis.tex', which is not part of a recording; refusing to overwrite the folder"));
  EXPECT_EQ(read_text(d.path / "thesis.tex"), "precious");
}

TEST(RgbdRecorder, RefusesAFolderThatIsAFile) {
  TempDir d;
  write_text(d.path / "file", "x");
  NodeHarness h("rgbd_recorder", "{folder: '" + (d.path / "file").string() + "'}");
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("exists and is not a folder"));
}

/// Runs the recorder on one frame made by `change` from a good one; the run's error message.
template <class F>
std::string one_bad_frame(F change) {
  TempDir d;
  Image color = color_frame(0);
  Image depth = depth_frame(0);
  RgbdCameraInfo info = camera_info();
  change(color, depth, info);
  NodeHarness h("rgbd_recorder", "{folder: '" + d.path.string() + "'}");
  h.push("color", color, Timestamp(2'500'000'000));
  h.push("depth", depth, Timestamp(2'500'000'000));
  h.push("info", info, Timestamp(2'500'000'000));
  h.push("ground_truth", ground_truth(0), Timestamp(2'500'000'000));
  const Status s = h.run();
  return s.is_error() ? s.message() : "";
}

TEST(RgbdRecorder, RefusesFramesItCannotReplay) {
  EXPECT_THAT(one_bad_frame([](Image& c, Image&, RgbdCameraInfo&) { c.format = PixelFormat::kRgb8; }),
              HasSubstr("frame 2.500000000: the color image is rgb8; rgbd_recorder records bgr8"));
  EXPECT_THAT(one_bad_frame([](Image&, Image& d, RgbdCameraInfo&) {
                d = Image::allocate(kDepthW, kDepthH, PixelFormat::kGray8);
              }),
              HasSubstr("frame 2.500000000: the depth image is gray8; rgbd_recorder records gray16"));
  EXPECT_THAT(one_bad_frame([](Image&, Image&, RgbdCameraInfo& i) { i.color.width = 640; }),
              HasSubstr("frame 2.500000000: the color image is 64x36 px but info.color says 640x36"));
  EXPECT_THAT(one_bad_frame([](Image&, Image&, RgbdCameraInfo& i) { i.depth.height = 1; }),
              HasSubstr("the depth image is 32x24 px but info.depth says 32x1"));
  EXPECT_THAT(one_bad_frame([](Image& c, Image&, RgbdCameraInfo&) { c = Image(); }),
              HasSubstr("the color image is empty"));
  EXPECT_THAT(one_bad_frame([](Image&, Image&, RgbdCameraInfo& i) { i.depth_unit_m = 0; }),
              HasSubstr("the camera info has a non-positive focal length or depth unit"));
}

TEST(RgbdRecorder, RefusesAChangedCameraAndSkipsItWithOnErrorSkip) {
  TempDir d;
  NodeHarness h("rgbd_recorder", "{params: {folder: '" + d.path.string() + "'}, on_error: skip}");
  RgbdCameraInfo other = camera_info();
  other.color.fx += 1;
  for (int i = 0; i < 3; ++i) {
    const Timestamp t(i * 100'000'000);
    h.push("color", color_frame(i), t);
    h.push("depth", depth_frame(i), t);
    h.push("info", i == 1 ? other : camera_info(), t);
    h.push("ground_truth", ground_truth(i), t);
  }
  ASSERT_TRUE(ran_ok(h.run()));
  EXPECT_THAT(data_lines(d.path / "associations.txt"),
              ElementsAre("0.000000000 rgb/0.000000000.png 0.000000000 depth/0.000000000.png",
                          "0.200000000 rgb/0.200000000.png 0.200000000 depth/0.200000000.png"));
  EXPECT_EQ(data_lines(d.path / "ground_truth.jsonl").size(), 2U);

  TempDir d2;
  NodeHarness stop("rgbd_recorder", "{folder: '" + d2.path.string() + "'}");
  for (int i = 0; i < 2; ++i) {
    const Timestamp t(i * 100'000'000);
    stop.push("color", color_frame(i), t);
    stop.push("depth", depth_frame(i), t);
    stop.push("info", i == 1 ? other : camera_info(), t);
    stop.push("ground_truth", ground_truth(i), t);
  }
  const Status s = stop.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("frame 0.100000000: the camera info differs from the first frame's (camera.yaml); "
                                     "a recording holds one camera model"));
}

TEST(RgbdRecorder, TakesLatchedInfoFromACameraThatSendsItOnce) {
  for (const bool send_info : {true, false}) {
    TempDir d;
    testing::HarnessOptions options;
    options.latched_inputs = {"info"};
    NodeHarness h("rgbd_recorder", "{folder: '" + d.path.string() + "'}", options);
    if (send_info) h.push("info", camera_info(), Timestamp(0));
    for (int i = 1; i <= 2; ++i) {
      const Timestamp t(i * 10'000'000);
      h.push("color", color_frame(i), t);
      h.push("depth", depth_frame(i), t);
      h.push("ground_truth", ground_truth(i), t);
    }
    const Status s = h.run();
    if (send_info) {
      ASSERT_TRUE(ran_ok(s));
      EXPECT_EQ(data_lines(d.path / "associations.txt").size(), 2U);
    } else {
      ASSERT_TRUE(s.is_error());
      EXPECT_THAT(s.message(),
                  HasSubstr("frame 0.010000000: no camera info has arrived yet (info is latched and empty)"));
    }
  }
}

TEST(RgbdRecorder, WritesTheSameRecordingWithEncodingThreads) {
  TempDir d;
  std::vector<std::int64_t> stamps;
  for (int i = 0; i < 12; ++i) stamps.push_back(i * 33'333'333LL);
  make_recording(d.path / "one", stamps);
  make_recording(d.path / "four", stamps, true, ", threads: 4");
  for (const char* f : {"rgb.txt", "depth.txt", "associations.txt", "camera.yaml", "ground_truth.jsonl"})
    EXPECT_EQ(read_text(d.path / "one" / f), read_text(d.path / "four" / f)) << f;
  for (const std::string& name : entries(d.path / "one" / "rgb")) {
    EXPECT_EQ(read_text(d.path / "one" / "rgb" / name), read_text(d.path / "four" / "rgb" / name)) << name;
    EXPECT_EQ(read_text(d.path / "one" / "depth" / name), read_text(d.path / "four" / "depth" / name)) << name;
  }
  EXPECT_EQ(entries(d.path / "four" / "rgb").size(), 12U);
}

TEST(RgbdRecorder, AFrameThatCannotBeWrittenIsReportedAndNotListed) {
  // JPEG cannot hold an image wider than 65500 px: every frame fails in the encoder.
  for (const char* threads : {"1", "3"}) {
    SCOPED_TRACE(std::string("threads: ") + threads);
    TempDir d;
    NodeHarness h("rgbd_recorder", "{folder: '" + d.path.string() + "', color_format: jpg, threads: " + threads + "}");
    RgbdCameraInfo info = camera_info();
    info.color.width = 70000;
    info.color.height = 1;
    for (int i = 0; i < 3; ++i) {
      const Timestamp t(i * 100'000'000LL);
      h.push("color", Image::allocate(70000, 1, PixelFormat::kBgr8, "color"), t);
      h.push("depth", depth_frame(i), t);
      h.push("info", info, t);
      h.push("ground_truth", ground_truth(i), t);
    }
    const Status s = h.run();
    ASSERT_TRUE(s.is_error());
    EXPECT_THAT(s.message(), HasSubstr("frame 0.000000000: cannot write '" +
                                       (d.path / "rgb" / "0.000000000.jpg").string() + "': cannot encode"));
    EXPECT_TRUE(data_lines(d.path / "associations.txt").empty());
    EXPECT_TRUE(data_lines(d.path / "rgb.txt").empty());
  }
}

TEST(RgbdRecorder, RefusesBadParameters) {
  TempDir d;
  EXPECT_THROW(NodeHarness("rgbd_recorder", "{}"), Error);  // folder is required
  try {
    NodeHarness h("rgbd_recorder", "{folder: '" + d.path.string() + "', color_format: tiff}");
    FAIL() << "accepted color_format: tiff";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("color_format"));
    EXPECT_THAT(e.what(), HasSubstr("tiff"));
  }
}

}  // namespace
}  // namespace pipekit::rgbd::test
