#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "pipekit/error.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/vision.hpp"
#include "report_test_util.hpp"

namespace pipekit::experiments::test {
namespace {

namespace fs = std::filesystem;
using pipekit::testing::NodeHarness;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class LocalisationEvalTest : public ReportFolderTest {
 protected:
  static std::size_t lines(const fs::path& p) {
    const std::string s = read(p);
    return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
  }
};

GroundTruthObject truth_object(int id, int class_id, double x, double y, double h) {
  GroundTruthObject o;
  o.id = id;
  o.class_id = class_id;
  o.label = "class_" + std::to_string(class_id);
  o.X_BO.position_m = {x, y, 0};
  o.height_m = h;
  o.box = {900, 400, 960, 560};
  o.visible_fraction = 1.0;
  return o;
}

LocalisedObject localised(int class_id, double x, double y, double z, double h, SampleQuality q = SampleQuality::kGood,
                          std::string reason = {}) {
  LocalisedObject l;
  l.detection.class_id = class_id;
  l.detection.label = "class_" + std::to_string(class_id);
  l.p_B = {x, y, z};
  l.height_m = h;
  l.quality = q;
  l.points = 25;
  l.reason = std::move(reason);
  return l;
}

struct Frame {
  GroundTruth truth;
  LocalisedObjects objects;
};

/// Class 1 (0.1155 m) and class 5 (0.2185 m) at the paper's positions 1 and 3, two frames each; the
/// measurements are off by known amounts: class 1 by (+2, -1) mm and (+4, -3) mm in its two frames
/// (mean (+3, -2)), class 5 by (-1, +1) mm; heights +1 mm (class 1) and -3 mm (class 5).
std::vector<Frame> known_frames() {
  std::vector<Frame> frames;
  std::uint64_t f = 0;
  const double pos[2][2] = {{0.8, 0.2}, {0.5, 0.7}};
  for (int k : {1, 5}) {
    const double h = k == 1 ? 0.1155 : 0.2185;
    for (const auto& p : pos)
      for (int i = 0; i < 2; ++i) {
        Frame fr;
        fr.truth.frame = f++;
        fr.truth.objects.push_back(truth_object(10 + k, k, p[0], p[1], h));
        GroundTruthObject parked = truth_object(30, 9, -2.0, 0.0, 0.1);
        parked.visible_fraction = 0.0;
        fr.truth.objects.push_back(parked);
        const double dx = k == 1 ? (i == 0 ? 0.002 : 0.004) : -0.001;
        const double dy = k == 1 ? (i == 0 ? -0.001 : -0.003) : 0.001;
        const double dh = k == 1 ? 0.001 : -0.003;
        fr.objects.items.push_back(localised(k, p[0] + dx, p[1] + dy, 0.05, h + dh));
        frames.push_back(std::move(fr));
      }
  }
  return frames;
}

Status run_eval(const std::string& params, const std::vector<Frame>& frames) {
  NodeHarness h("localisation_eval", params);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    h.push("objects", frames[i].objects, Timestamp(1000000 * (i + 1)));
    h.push("ground_truth", frames[i].truth, Timestamp(1000000 * (i + 1)));
  }
  return h.run();
}

TEST_F(LocalisationEvalTest, ComputesTheKnownErrorsAndWritesTheCsvReportAndFigure) {
  const Status s =
      run_eval("{folder: " + dir_.string() + ", method: test_sampler, command: 'pipe-run x.yaml'}", known_frames());
  ASSERT_TRUE(s.is_ok()) << s.message();
  // One row per ground-truth object per frame (the parked, invisible object is not expected) + header.
  EXPECT_EQ(lines(dir_ / "localisation.csv"), 9U);
  EXPECT_EQ(lines(dir_ / "localisation_trials.csv"), 5U);
  const std::string csv = read(dir_ / "localisation.csv");
  EXPECT_THAT(csv, HasSubstr("test_sampler,0,0.001000,1,1,1,class_1,0.800000,0.200000,0.115500,0.802000,0.199000,"
                             "0.050000,0.116500,2.000,-1.000,1.000,good,25,\n"));
  const std::string trials = read(dir_ / "localisation_trials.csv");
  EXPECT_THAT(trials, HasSubstr("test_sampler,1,1,1,class_1,0.000,0.800000,0.200000,0.115500,2,2,2,0.803000,0.198000,"
                                "0.116500,3.000,-2.000,1.000\n"));
  const std::string md = read(dir_ / "localisation.md");
  // Per trial: x errors 3, 3, 1, 1 -> MAE 2; y: 2, 2, 1, 1 -> 1.5; heights 1, 1, 3, 3 -> 2.
  EXPECT_THAT(md, HasSubstr("| **ours, per trial** (mean of its frames) | **2.00** | **1.50** | **2.00** |"));
  // Single frames: x 2, 4, 2, 4, 1, 1, 1, 1 -> 2; y 1, 3, 1, 3, 1 x4 -> 1.5.
  EXPECT_THAT(md, HasSubstr("| ours, single frames | 2.00 | 1.50 | 2.00 |"));
  EXPECT_THAT(md, HasSubstr("| paper (Huang et al. 2019) | 5.2 | 2.8 | 4.5 |"));
  // Position 1: trial x means 803 and 799 mm -> mean 801, variance (2^2 + 2^2) / 1 = 8.
  EXPECT_THAT(md, HasSubstr("| x, position 1 | 800.0 | 794.5 | 3.5 | 801.0 | 8.00 | 2.00 | 2 |"));
  EXPECT_THAT(md, HasSubstr("| y, position 3 | 700.0 | 695.7 | 3.8 | 699.5 | 4.50 | 1.50 | 2 |"));
  EXPECT_THAT(md, HasSubstr("| 1 | class_1 | 115.5 | 116.9 | 1.4 | 116.5 | 1.0 | 2 |"));
  EXPECT_THAT(md, HasSubstr("| 5 | class_5 | 218.5 | 211.1 | -7.4 | 215.5 | -3.0 | 2 |"));
  EXPECT_THAT(md, HasSubstr("None: every frame of every trial gave a good sample with a position."));
  EXPECT_THAT(md, HasSubstr("pipe-run x.yaml"));
  EXPECT_THAT(md, HasSubstr("![measured (x) and true (+) positions on the table](localisation_fig10.png)"));
  const cv::Mat png = cv::imread((dir_ / "localisation_fig10.png").string());
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.cols, 1240);
  EXPECT_EQ(png.rows, 1000);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_NE(e.path().filename().string()[0], '.') << "temporary file left: " << e.path();
}

TEST_F(LocalisationEvalTest, FailsTheRunWhenAnErrorExceedsItsThreshold) {
  const std::string base = "{folder: " + dir_.string();
  EXPECT_TRUE(run_eval(base + ", max_mae_x_mm: 2.01, max_mae_y_mm: 1.51, max_mae_height_mm: 2.01, expected_trials: 4}",
                       known_frames())
                  .is_ok());
  const Status s = run_eval(base + ", max_mae_x_mm: 1.9, max_mae_height_mm: 1.5, expected_trials: 5}", known_frames());
  EXPECT_THAT(s.message(), HasSubstr("MAE x 2.00 mm exceeds max_mae_x_mm 1.90 mm; MAE height 2.00 mm exceeds "
                                     "max_mae_height_mm 1.50 mm; 4 trials were measured, expected_trials is 5"));
  EXPECT_TRUE(fs::exists(dir_ / "localisation.md")) << "the report is written before the run fails";
}

TEST_F(LocalisationEvalTest, CountsFlaggedSamplesWithTheirReasons) {
  std::vector<Frame> frames = known_frames();
  frames[0].objects.items.clear();  // missed
  frames[1].objects.items[0] =
      localised(1, kNaN, kNaN, kNaN, kNaN, SampleQuality::kNoDepth, "no valid depth in the window");
  frames[2].objects.items[0].height_m = kNaN;                      // no height
  frames[3].objects.items[0].quality = SampleQuality::kFewPoints;  // kept, flagged
  frames[3].objects.items[0].reason = "3 valid pixels";
  frames[4].objects.items.push_back(localised(7, 0.6, 0.6, 0.1, 0.1));  // no such object
  ASSERT_TRUE(run_eval("{folder: " + dir_.string() + ", name: flagged}", frames).is_ok());
  const std::string md = read(dir_ / "flagged.md");
  EXPECT_THAT(md, HasSubstr("| missed (no localised object of its class) | 1 |"));
  EXPECT_THAT(md, HasSubstr("| no depth: no valid depth in the window | 1 |"));
  EXPECT_THAT(md, HasSubstr("| no height | 1 |"));
  EXPECT_THAT(md, HasSubstr("| few points: 3 valid pixels | 1 |"));
  EXPECT_THAT(md, HasSubstr("| localised object with no ground-truth object of its class | 1 |"));
  EXPECT_THAT(md, HasSubstr("Trials without any position: 1."));
  const std::string csv = read(dir_ / "flagged.csv");
  EXPECT_THAT(csv, HasSubstr(",missed,0,missed (no localised object of its class)\n"));
}

TEST_F(LocalisationEvalTest, SaysSoWhenNoHeightWasMeasuredAndFailsAHeightThreshold) {
  std::vector<Frame> frames = known_frames();
  for (Frame& f : frames) f.objects.items[0].height_m = kNaN;
  const Status s = run_eval("{folder: " + dir_.string() + ", max_mae_height_mm: 2}", frames);
  EXPECT_THAT(s.message(), HasSubstr("no height was measured (max_mae_height_mm is 2.00 mm)"));
  EXPECT_THAT(read(dir_ / "localisation.md"), HasSubstr("No height was measured: the sampler gives no top height"));
}

TEST_F(LocalisationEvalTest, RejectsBadParameters) {
  const auto error = [&](const std::string& params) {
    try {
      NodeHarness h("localisation_eval", params);
      const Status s = h.run();
      return s.is_ok() ? std::string("accepted") : s.message();
    } catch (const Error& e) {
      return std::string(e.what());
    }
  };
  EXPECT_THAT(error("{folder: " + dir_.string() + ", positions_m: [0.1]}"),
              HasSubstr("needs x, y pairs: got 1 numbers"));
  EXPECT_THAT(error("{folder: " + dir_.string() + ", name: a/b}"),
              HasSubstr("must be a file name stem without '/', got 'a/b'"));
  EXPECT_THAT(error("{name: x}"), HasSubstr("folder"));
  std::ofstream(dir_ / "file") << "x";
  EXPECT_THAT(error("{folder: " + (dir_ / "file" / "sub").string() + "}"), HasSubstr("cannot create the folder"));
}

}  // namespace
}  // namespace pipekit::experiments::test
