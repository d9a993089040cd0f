// Whole pipelines through pipe-run: replay feeding the recorder (threaded, as in production, with
// and without ground truth), and rate: recorded pacing seen through --deterministic --duration.

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "rgbd_test_util.hpp"

namespace pipekit::rgbd::test {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

struct PipeRun {
  int status = -1;
  std::string output;
};

PipeRun pipe_run(const fs::path& yaml, const std::string& flags = "") {
  PipeRun r;
  // ctest points PIPEKIT_CACHE_DIR into the build tree; run by hand, the user's cache is left alone.
  const std::string cache = std::getenv("PIPEKIT_CACHE_DIR") != nullptr ? "" : "PIPEKIT_CACHE_DIR=off ";
  const std::string cmd = cache + PIPEKIT_PIPE_RUN " '" + yaml.string() + "' " + flags + " 2>&1";
  FILE* f = ::popen(cmd.c_str(), "r");
  if (f == nullptr) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) r.output.append(buf, n);
  const int st = ::pclose(f);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

/// A replay of `from` feeding a recorder writing `to` (node ids with `suffix`).
std::string copy_nodes(const fs::path& from, const fs::path& to, bool truth, const std::string& suffix) {
  return "  camera" + suffix +
         ":\n"
         "    type: rgbd_replay\n"
         "    params: {folder: '" +
         from.string() +
         "', stamp: recorded, rate: max}\n"
         "  recorder" +
         suffix +
         ":\n"
         "    type: rgbd_recorder\n"
         "    params: {folder: '" +
         to.string() +
         "'}\n"
         "    inputs: {color: camera" +
         suffix + ".color, depth: camera" + suffix + ".depth, info: camera" + suffix + ".info" +
         (truth ? ", ground_truth: camera" + suffix + ".ground_truth" : "") + "}\n";
}

void expect_same_recording(const fs::path& a, const fs::path& b, bool truth) {
  for (const char* f : {"rgb.txt", "depth.txt", "associations.txt", "camera.yaml"})
    EXPECT_EQ(read_text(a / f), read_text(b / f)) << f;
  EXPECT_EQ(fs::exists(b / "ground_truth.jsonl"), truth);
  if (truth) {
    EXPECT_EQ(read_text(a / "ground_truth.jsonl"), read_text(b / "ground_truth.jsonl"));
  }
  for (const std::string& line : data_lines(a / "associations.txt")) {
    const std::string rgb = line.substr(line.find(' ') + 1, line.find(' ', line.find(' ') + 1) - line.find(' ') - 1);
    const std::string depth = line.substr(line.rfind(' ') + 1);
    EXPECT_EQ(read_text(a / rgb), read_text(b / rgb)) << rgb;
    EXPECT_EQ(read_text(a / depth), read_text(b / depth)) << depth;
  }
}

TEST(RgbdPipeline, ReplayIntoRecorderReproducesTheRecordingWithAndWithoutGroundTruth) {
  // Two copies in one threaded run: one with ground truth connected, one of a recording without it.
  TempDir d;
  make_recording(d.path / "a");
  make_recording(d.path / "c", default_stamps(), false);
  write_text(d.path / "copy.yaml", "pipekit: 1\nnodes:\n" + copy_nodes(d.path / "a", d.path / "b", true, "_gt") +
                                       copy_nodes(d.path / "c", d.path / "d", false, ""));
  const PipeRun r = pipe_run(d.path / "copy.yaml");
  ASSERT_EQ(r.status, 0) << r.output;
  expect_same_recording(d.path / "a", d.path / "b", true);
  expect_same_recording(d.path / "c", d.path / "d", false);
}

TEST(RgbdPipeline, RecordedRateIsPacedOnTheDeterministicClock) {
  TempDir d;
  std::vector<std::int64_t> stamps;
  for (int i = 0; i < 10; ++i) stamps.push_back(7'000'000'000 + i * 100'000'000LL);
  make_recording(d.path / "a", stamps, false);
  // One run, two replays of the recording: paced, and as fast as possible.
  std::string yaml = "pipekit: 1\nnodes:\n";
  for (const char* rate : {"recorded", "max"})
    yaml += std::string("  camera_") + rate + ": {type: rgbd_replay, params: {folder: '" + (d.path / "a").string() +
            "', rate: " + rate + "}}\n  recorder_" + rate + ":\n    type: rgbd_recorder\n    params: {folder: '" +
            (d.path / rate).string() + "'}\n    inputs: {color: camera_" + rate + ".color, depth: camera_" + rate +
            ".depth, info: camera_" + rate + ".info}\n";
  write_text(d.path / "p.yaml", yaml);
  const PipeRun r = pipe_run(d.path / "p.yaml", "--deterministic --duration 0.45");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto stamps_in = [&](const char* rate) {
    std::vector<std::string> ts;
    for (const std::string& line : data_lines(d.path / rate / "associations.txt"))
      ts.push_back(line.substr(0, line.find(' ')));
    return ts;
  };
  // Frames are due every 100 ms from the start of the run: 0.45 virtual seconds hold five.
  EXPECT_THAT(stamps_in("recorded"),
              ElementsAre("0.000000000", "0.100000000", "0.200000000", "0.300000000", "0.400000000"));
  // As fast as possible: every frame goes out at once, still with the recorded spacing.
  const std::vector<std::string> fast = stamps_in("max");
  ASSERT_EQ(fast.size(), 10U);
  EXPECT_EQ(fast[9], "0.900000000");
}

TEST(RgbdPipeline, AKilledRecorderLeavesARecordingThatReplays) {
  TempDir d;
  make_recording(d.path / "a");
  // A replay that loops forever, recorded until pipe-run is killed without warning.
  write_text(d.path / "p.yaml",
             "pipekit: 1\nnodes:\n"
             "  camera: {type: rgbd_replay, params: {folder: '" +
                 (d.path / "a").string() +
                 "', loop: true, rate: max}}\n"
                 "  recorder:\n    type: rgbd_recorder\n    params: {folder: '" +
                 (d.path / "b").string() +
                 "'}\n    inputs: {color: camera.color, depth: camera.depth, info: camera.info, "
                 "ground_truth: camera.ground_truth}\n");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    const std::string yaml = (d.path / "p.yaml").string();
    if (std::getenv("PIPEKIT_CACHE_DIR") == nullptr) ::setenv("PIPEKIT_CACHE_DIR", "off", 1);
    ::execl(PIPEKIT_PIPE_RUN, PIPEKIT_PIPE_RUN, yaml.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait (bounded) until some frames are listed, then kill it mid-stream.
  std::size_t listed = 0;
  for (int i = 0; i < 2000 && listed < 6; ++i) {
    ::usleep(10'000);
    if (fs::exists(d.path / "b" / "associations.txt")) listed = data_lines(d.path / "b" / "associations.txt").size();
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_GE(listed, 6U) << "the recorder wrote too few frames before the deadline";
  ASSERT_TRUE(WIFSIGNALED(status));

  // Whatever was listed replays, frame for frame, with its ground truth.
  testing::NodeHarness h("rgbd_replay", "{folder: '" + (d.path / "b").string() + "', rate: max}");
  ASSERT_TRUE(ran_ok(h.run()));
  const std::size_t frames = data_lines(d.path / "b" / "associations.txt").size();
  ASSERT_EQ(h.outputs("color").size(), frames);
  ASSERT_EQ(h.outputs("ground_truth").size(), frames);
  const std::vector<Image> depth = h.values<Image>("depth");
  for (std::size_t i = 0; i < frames; ++i)
    EXPECT_TRUE(same_pixels(depth[i], depth_frame(static_cast<int>(i % 4)))) << i;
}

TEST(RgbdPipeline, ValidateReportsABadRecordingAtTheParameter) {
  TempDir d;
  make_recording(d.path / "a");
  edit(d.path / "a" / "associations.txt", "1.066700001 rgb", "1.066700001");
  write_text(d.path / "p.yaml",
             "pipekit: 1\nnodes:\n"
             "  camera: {type: rgbd_replay, params: {folder: '" +
                 (d.path / "a").string() +
                 "'}}\n"
                 "  sink: {type: null_sink, inputs: {in: camera.color}}\n");
  const PipeRun r = pipe_run(d.path / "p.yaml");
  EXPECT_EQ(r.status, 2) << r.output;
  // The pipeline's line and column (the folder parameter), then the recording's file and line.
  EXPECT_THAT(r.output, HasSubstr((d.path / "p.yaml").string() + ":3:"));
  EXPECT_THAT(r.output, HasSubstr((d.path / "a" / "associations.txt").string() +
                                  ":5: expected 'timestamp rgb_file timestamp depth_file' (4 fields), got 3 fields"));
}

}  // namespace
}  // namespace pipekit::rgbd::test
