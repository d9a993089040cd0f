// rgbd_replay through the SDK harness: a recording replays to identical frames; pacing, stamps,
// loop and frames; every bad recording is refused with the file and line.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "recording.hpp"
#include "rgbd_test_util.hpp"

namespace pipekit::rgbd::test {
namespace {

using ::testing::ElementsAre;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;
using testing::NodeHarness;

NodeHarness replay(const fs::path& folder, const std::string& params = "", const std::string& on_error = "stop") {
  return NodeHarness("rgbd_replay",
                     "{params: {folder: '" + folder.string() + "'" + params + "}, on_error: " + on_error + "}");
}

TEST(RgbdReplay, ARecordingReplaysToIdenticalFrames) {
  TempDir d;
  const std::vector<std::int64_t> stamps = default_stamps();
  make_recording(d.path, stamps);
  NodeHarness h = replay(d.path, ", stamp: recorded, rate: max");
  ASSERT_TRUE(ran_ok(h.run()));
  const std::vector<Image> color = h.values<Image>("color");
  const std::vector<Image> depth = h.values<Image>("depth");
  const std::vector<RgbdCameraInfo> info = h.values<RgbdCameraInfo>("info");
  const std::vector<GroundTruth> truth = h.values<GroundTruth>("ground_truth");
  ASSERT_EQ(color.size(), stamps.size());
  ASSERT_EQ(depth.size(), stamps.size());
  ASSERT_EQ(info.size(), stamps.size());
  ASSERT_EQ(truth.size(), stamps.size());
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    const int n = static_cast<int>(i);
    EXPECT_TRUE(same_pixels(color[i], color_frame(n))) << "colour frame " << i;
    EXPECT_TRUE(same_pixels(depth[i], depth_frame(n))) << "depth frame " << i;
    EXPECT_EQ(color[i].format, PixelFormat::kBgr8);
    EXPECT_EQ(color[i].frame_id, "color");
    EXPECT_EQ(depth[i].format, PixelFormat::kGray16);
    EXPECT_EQ(depth[i].frame_id, "depth");
    EXPECT_TRUE(same_camera(info[i], camera_info())) << "info " << i;
    expect_same_truth(truth[i], ground_truth(n));
  }
  // Every output of a frame carries the frame's recorded timestamp.
  for (const char* port : {"color", "depth", "info", "ground_truth"})
    EXPECT_THAT(timestamps_ns(h.outputs(port)), ElementsAreArray(stamps)) << port;
}

TEST(RgbdReplay, RecordedRateKeepsTheRecordedSpacingFromTheRunsClock) {
  TempDir d;
  make_recording(d.path);          // 1.0, 1.033333333, 1.066700001, 1.1 s
  NodeHarness h = replay(d.path);  // rate: recorded, stamp: run
  ASSERT_TRUE(ran_ok(h.run()));
  // The virtual clock starts at 0: frame n is due, and stamped, at t_n - t_0.
  EXPECT_THAT(timestamps_ns(h.outputs("color")), ElementsAre(0, 33'333'333, 66'700'001, 100'000'000));
  EXPECT_THAT(timestamps_ns(h.outputs("ground_truth")), ElementsAre(0, 33'333'333, 66'700'001, 100'000'000));
}

TEST(RgbdReplay, LoopsOneMeanSpacingAfterTheLastFrame) {
  TempDir d;
  make_recording(d.path, {0, 100'000'000, 300'000'000});  // mean spacing 150 ms: a pass lasts 450 ms
  NodeHarness h = replay(d.path, ", loop: true, frames: 7");
  ASSERT_TRUE(ran_ok(h.run()));
  EXPECT_THAT(timestamps_ns(h.outputs("depth")),
              ElementsAre(0, 100'000'000, 300'000'000, 450'000'000, 550'000'000, 750'000'000, 900'000'000));
  const std::vector<Image> depth = h.values<Image>("depth");
  EXPECT_TRUE(same_pixels(depth[3], depth_frame(0)));
  EXPECT_TRUE(same_pixels(depth[6], depth_frame(0)));
  const std::vector<GroundTruth> truth = h.values<GroundTruth>("ground_truth");
  ASSERT_EQ(truth.size(), 7U);
  EXPECT_EQ(truth[5].frame, 2U);
}

TEST(RgbdReplay, LoopGapSetsThePauseBetweenPasses) {
  TempDir d;
  make_recording(d.path, {2'000'000'000});  // one frame: only an explicit gap makes it loop
  NodeHarness h = replay(d.path, ", loop: true, frames: 3, loop_gap_s: 0.5, stamp: recorded");
  ASSERT_TRUE(ran_ok(h.run()));
  EXPECT_THAT(timestamps_ns(h.outputs("color")), ElementsAre(2'000'000'000, 2'500'000'000, 3'000'000'000));
  EXPECT_THAT(configure_error("rgbd_replay", "{folder: '" + d.path.string() + "', loop: true}"),
              HasSubstr("a recording of one frame has no frame spacing: set loop_gap_s (> 0) to loop it"));
}

TEST(RgbdReplay, FramesLimitsAReplayWithoutLoop) {
  TempDir d;
  make_recording(d.path);
  NodeHarness h = replay(d.path, ", frames: 2, rate: max");
  ASSERT_TRUE(ran_ok(h.run()));
  EXPECT_THAT(timestamps_ns(h.outputs("info")), ElementsAre(0, 33'333'333));
}

TEST(RgbdReplay, HasNoGroundTruthWhenTheRecordingHasNone) {
  TempDir d;
  make_recording(d.path, default_stamps(), false);
  NodeHarness h = replay(d.path);
  ASSERT_TRUE(ran_ok(h.run()));
  EXPECT_EQ(h.outputs("color").size(), 4U);
  EXPECT_TRUE(h.outputs("ground_truth").empty());
}

TEST(RgbdReplay, ReplaysATumStyleFolder) {
  // As a TUM RGB-D sequence after associate.py, with a camera.yaml added: microsecond timestamps,
  // depth stamped apart from colour, comments; the frame takes the colour image's timestamp.
  TempDir d;
  fs::create_directories(d.path / "rgb");
  fs::create_directories(d.path / "depth");
  RgbdCameraInfo info = camera_info();
  info.depth_unit_m = 0.0002;          // TUM's depth PNGs count fifths of a millimetre
  make_recording(d.path / "scratch");  // for its PNG files
  write_text(d.path / "camera.yaml", read_text(d.path / "scratch" / "camera.yaml"));
  edit(d.path / "camera.yaml", "depth_unit_m: 0.001", "depth_unit_m: 0.0002");
  fs::copy_file(d.path / "scratch/rgb/1.000000000.png", d.path / "rgb/1305031102.175304.png");
  fs::copy_file(d.path / "scratch/depth/1.000000000.png", d.path / "depth/1305031102.160407.png");
  fs::copy_file(d.path / "scratch/rgb/1.033333333.png", d.path / "rgb/1305031102.211214.png");
  fs::copy_file(d.path / "scratch/depth/1.033333333.png", d.path / "depth/1305031102.194330.png");
  fs::remove_all(d.path / "scratch");
  write_text(d.path / "associations.txt",
             "# made by associate.py\n"
             "1305031102.175304 rgb/1305031102.175304.png 1305031102.160407 depth/1305031102.160407.png\n"
             "1305031102.211214 rgb/1305031102.211214.png 1305031102.194330 depth/1305031102.194330.png\n");
  NodeHarness h = replay(d.path, ", stamp: recorded");
  ASSERT_TRUE(ran_ok(h.run()));
  EXPECT_THAT(timestamps_ns(h.outputs("depth")), ElementsAre(1'305'031'102'175'304'000, 1'305'031'102'211'214'000));
  EXPECT_EQ(h.values<RgbdCameraInfo>("info")[0].depth_unit_m, 0.0002);
  EXPECT_TRUE(same_pixels(h.values<Image>("depth")[1], depth_frame(1)));
}

// --- bad recordings: refused at start, naming the file (and line) ---

class BadRecording : public ::testing::Test {
 protected:
  void SetUp() override { make_recording(d_.path); }
  std::string error() { return configure_error("rgbd_replay", "{folder: '" + d_.path.string() + "'}"); }
  [[nodiscard]] std::string at(const char* name) const { return (d_.path / name).string(); }
  TempDir d_;
};

TEST_F(BadRecording, AMissingFolder) {
  EXPECT_THAT(configure_error("rgbd_replay", "{folder: '" + at("nowhere") + "'}"),
              HasSubstr("no recording folder '" + at("nowhere") + "'"));
}

TEST_F(BadRecording, AMissingList) {
  fs::remove(d_.path / "associations.txt");
  EXPECT_THAT(error(), HasSubstr(at("associations.txt") + ": missing (a recording has associations.txt)"));
}

TEST_F(BadRecording, AMissingCameraFile) {
  fs::remove(d_.path / "camera.yaml");
  EXPECT_THAT(error(), HasSubstr(at("camera.yaml") + ": missing"));
}

TEST_F(BadRecording, AListLineThatDoesNotParse) {
  edit(d_.path / "associations.txt", "1.033333333 rgb", "1.03333333x rgb");
  EXPECT_THAT(error(),
              HasSubstr(at("associations.txt") + ":4: bad timestamp '1.03333333x' (seconds, at most 9 decimals)"));
}

TEST_F(BadRecording, ABadCameraValue) {
  edit(d_.path / "camera.yaml", "fy: 365.5", "fy: 0");
  EXPECT_THAT(error(), HasSubstr(at("camera.yaml") + ":18:7: depth.fy must be > 0 px, got 0"));
}

TEST_F(BadRecording, AMissingFirstImage) {
  fs::remove(d_.path / "rgb" / "1.000000000.png");
  EXPECT_THAT(error(), HasSubstr(at("rgb/1.000000000.png") + ": missing (" + at("associations.txt") + ":3)"));
}

TEST_F(BadRecording, AnImageOfTheWrongSize) {
  cv::imwrite(at("rgb/1.000000000.png"), cv::Mat(10, 20, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_THAT(error(),
              HasSubstr(at("rgb/1.000000000.png") + ": 20x10 px, but camera.yaml gives the color camera 64x36"));
}

TEST_F(BadRecording, ADepthImageThatIsNot16Bit) {
  cv::imwrite(at("depth/1.000000000.png"), cv::Mat(kDepthH, kDepthW, CV_8UC1, cv::Scalar(9)));
  EXPECT_THAT(error(), HasSubstr(at("depth/1.000000000.png") +
                                 ": a 8-bit 1-channel image; depth images must be 16-bit 1-channel PNG (" +
                                 at("associations.txt") + ":3)"));
}

TEST_F(BadRecording, GroundTruthWithoutALineForAFrame) {
  const std::vector<std::string> lines = data_lines(d_.path / "ground_truth.jsonl");
  write_text(d_.path / "ground_truth.jsonl", lines[0] + "\n" + lines[2] + "\n" + lines[3] + "\n");
  EXPECT_THAT(error(), HasSubstr(at("ground_truth.jsonl") + ": no line for the frame at 1.033333333 (" +
                                 at("associations.txt") + ":4)"));
}

TEST_F(BadRecording, ARecordingWithoutFrames) {
  write_text(d_.path / "associations.txt", "# nothing recorded\n");
  EXPECT_THAT(error(), HasSubstr(at("associations.txt") + ": the recording has no frames"));
}

TEST_F(BadRecording, ALaterFrameMissingFailsThatFrameAtRunTime) {
  fs::remove(d_.path / "depth" / "1.066700001.png");
  NodeHarness stop = replay(d_.path);
  const Status s = stop.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr(at("depth/1.066700001.png") + ": missing (" + at("associations.txt") + ":5)"));
  EXPECT_EQ(stop.outputs("color").size(), 2U);

  // on_error: skip drops the frame and goes on, at the recorded pace.
  NodeHarness skip = replay(d_.path, "", "skip");
  ASSERT_TRUE(ran_ok(skip.run()));
  EXPECT_THAT(timestamps_ns(skip.outputs("color")), ElementsAre(0, 33'333'333, 100'000'000));
  EXPECT_THAT(timestamps_ns(skip.outputs("ground_truth")), ElementsAre(0, 33'333'333, 100'000'000));
}

TEST_F(BadRecording, ALaterFrameThatIsCorrupt) {
  write_text(d_.path / "rgb" / "1.100000000.png", "\x89PNG\r\n\x1a\n truncated");
  NodeHarness h = replay(d_.path);
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(),
              HasSubstr(at("rgb/1.100000000.png") + ": cannot decode (not a PNG or JPEG image, or truncated) (" +
                        at("associations.txt") + ":6)"));
}

}  // namespace
}  // namespace pipekit::rgbd::test
