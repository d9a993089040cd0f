#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "pipekit/testing/harness.hpp"
#include "pipekit/types/localisation.hpp"

namespace pipekit::localiser::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using pipekit::testing::NodeHarness;

class PixelToBaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/pipekit-localiser-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& text) {
    const fs::path f = dir_ / ("calib" + std::to_string(++n_) + ".yaml");
    std::ofstream(f) << text;
    return f.string();
  }
  /// Runs the node on one set of samples; returns the status message ("" when it ran).
  std::string run(const std::string& calib_file, ObjectSamples samples, LocalisedObjects* out = nullptr) {
    NodeHarness h("pixel_to_base", "{calibration: \"" + calib_file + "\"}");
    h.push("samples", std::move(samples), Timestamp(1));
    const Status s = h.run();
    if (s.is_ok() && out != nullptr) *out = h.values<LocalisedObjects>("objects").at(0);
    return s.is_ok() ? std::string() : s.message();
  }

  fs::path dir_;
  int n_ = 0;
};

ObjectSample sample(double x, double y, double z, SampleQuality q = SampleQuality::kGood) {
  ObjectSample s;
  s.detection.class_id = 1;
  s.detection.label = "pepsi_can";
  s.detection.score = 0.9F;
  s.p_C = {x, y, z};
  s.top_height_m = 0.1155;
  s.points = 120;
  s.quality = q;
  return s;
}

// A camera 1.2 m above the base origin looking straight down, its x along the base's -y: R maps
// camera x -> base -y, camera y -> base -x, camera z -> base -z.
const char* kDownward =
    "camera: color\nX_BC:\n  position_m: [0.6, 0.4, 1.2]\n  rotation:\n"
    "    - [0, -1, 0]\n    - [-1, 0, 0]\n    - [0, 0, -1]\n";

TEST_F(PixelToBaseTest, MapsCameraPointsIntoTheBaseFrame) {
  ObjectSamples in;
  in.items = {sample(0.0, 0.0, 1.1), sample(0.1, -0.05, 1.0)};
  LocalisedObjects out;
  ASSERT_EQ(run(write(kDownward), in, &out), "");
  ASSERT_EQ(out.items.size(), 2u);
  EXPECT_NEAR(out.items[0].p_B.x, 0.6, 1e-12);
  EXPECT_NEAR(out.items[0].p_B.y, 0.4, 1e-12);
  EXPECT_NEAR(out.items[0].p_B.z, 0.1, 1e-12);
  EXPECT_NEAR(out.items[1].p_B.x, 0.6 + 0.05, 1e-12);
  EXPECT_NEAR(out.items[1].p_B.y, 0.4 - 0.1, 1e-12);
  EXPECT_NEAR(out.items[1].p_B.z, 0.2, 1e-12);
  EXPECT_EQ(out.items[1].detection.label, "pepsi_can");
  EXPECT_DOUBLE_EQ(out.items[1].height_m, 0.1155);
  EXPECT_EQ(out.items[1].points, 120);
  EXPECT_NEAR(out.X_BC.position_m.z, 1.2, 1e-12);
}

TEST_F(PixelToBaseTest, CorrectsTheRangeAlongTheRay) {
  ObjectSamples in;
  in.items = {sample(0.3, 0.0, 0.4)};  // range 0.5 m
  LocalisedObjects out;
  ASSERT_EQ(run(write(std::string(kDownward) + "depth_offset_mm: 5\n"), in, &out), "");
  // 0.505 / 0.5 of the point: (0.303, 0, 0.404) in the camera.
  EXPECT_NEAR(out.items[0].p_B.y, 0.4 - 0.303, 1e-12);
  EXPECT_NEAR(out.items[0].p_B.z, 1.2 - 0.404, 1e-12);
}

TEST_F(PixelToBaseTest, PassesSamplesWithoutAPositionOnFlaggedNeverAsAPlace) {
  ObjectSamples in;
  ObjectSample none = sample(0.0, 0.0, 1.0, SampleQuality::kNoDepth);
  none.reason = "no valid depth in the box";
  ObjectSample nan = sample(std::nan(""), 0.0, 1.0, SampleQuality::kGood);
  in.items = {none, nan, sample(0, 0, 1.0, SampleQuality::kFewPoints)};
  LocalisedObjects out;
  ASSERT_EQ(run(write(kDownward), in, &out), "");
  EXPECT_EQ(out.items[0].quality, SampleQuality::kNoDepth);
  EXPECT_EQ(out.items[0].reason, "no valid depth in the box");
  EXPECT_TRUE(std::isnan(out.items[0].p_B.x));
  EXPECT_EQ(out.items[1].quality, SampleQuality::kNoDepth);
  EXPECT_THAT(out.items[1].reason, HasSubstr("no finite point"));
  EXPECT_TRUE(std::isnan(out.items[1].p_B.z));
  EXPECT_EQ(out.items[2].quality, SampleQuality::kFewPoints);
  EXPECT_NEAR(out.items[2].p_B.z, 0.2, 1e-12);
}

TEST_F(PixelToBaseTest, RefusesSamplesFromAnotherCamera) {
  ObjectSamples in;
  in.frame_id = "depth";
  in.items = {sample(0, 0, 1)};
  EXPECT_THAT(run(write(kDownward), in), HasSubstr("samples are in frame 'depth', but the calibration is of camera 'color'"));
}

TEST_F(PixelToBaseTest, TheShippedSimulatedCellCalibrationPutsTheOpticalAxisOnTheTable) {
  ObjectSamples in;
  in.items = {sample(0.0, 0.0, 1.0)};
  LocalisedObjects out;
  ASSERT_EQ(run(PIPEKIT_CALIB_DIR "/sim_cell.yaml", in, &out), "");
  // One metre along the optical axis from (1.75, 0.45, 0.55), looking along -x and down.
  EXPECT_NEAR(out.items[0].p_B.x, 1.75 - 0.910366, 1e-6);
  EXPECT_NEAR(out.items[0].p_B.z, 0.55 - 0.413803, 1e-6);
}


TEST_F(PixelToBaseTest, NamesEveryCalibrationFileProblemWithItsLine) {
  auto err = [&](const std::string& text) {
    const std::string f = write(text);
    ObjectSamples in;
    return run(f, in);
  };
  EXPECT_THAT(err("camera: color\n"), HasSubstr(": missing X_BC (the camera's pose in the robot base)"));
  EXPECT_THAT(err("X_BC:\n  position_m: [1, 2]\n  rotation: [[1,0,0],[0,1,0],[0,0,1]]\n"),
              HasSubstr(":2:15: X_BC.position_m must be a list of 3 numbers [m]"));
  EXPECT_THAT(err("X_BC:\n  position_m: [1, 2, 3]\n  rotation: [[1,0,0],[0,1,0],[0,0,2]]\n"),
              HasSubstr(":3:13: X_BC.rotation is not orthonormal"));
  EXPECT_THAT(err("X_BC:\n  position_m: [1, 2, 3]\n  rotation: [[1,0,0],[0,1,0],[0,0,-1]]\n"),
              HasSubstr("X_BC.rotation is a reflection (determinant -1), not a rotation"));
  EXPECT_THAT(err("X_BC:\n  position_m: [1, .nan, 3]\n  rotation: [[1,0,0],[0,1,0],[0,0,1]]\n"),
              HasSubstr(":2:19: X_BC.position_m must be finite"));
  EXPECT_THAT(err("X_BC:\n  position_m: [1, x, 3]\n  rotation: [[1,0,0],[0,1,0],[0,0,1]]\n"),
              HasSubstr("X_BC.position_m must be a number, got 'x'"));
  EXPECT_THAT(err("X_BC:\n  position: [1, 2, 3]\n  rotation: [[1,0,0],[0,1,0],[0,0,1]]\n"),
              HasSubstr(":2:3: unknown key 'position' in X_BC (known: position_m, rotation)"));
  EXPECT_THAT(err("X_BC: {position_m: [1, 2, 3], rotation: [[1,0,0],[0,1,0],[0,0,1]]}\ndepth_ofset_mm: 3\n"),
              HasSubstr(":2:1: unknown key 'depth_ofset_mm' in the calibration"));
  EXPECT_THAT(err("X_BC: [1, 2\n"), HasSubstr("not valid YAML"));
  EXPECT_THAT(run((dir_ / "missing.yaml").string(), ObjectSamples{}), HasSubstr("missing.yaml: cannot open the calibration file"));
  // The engine puts the node and the parameter in front.
  EXPECT_THAT(err("camera: color\n"), HasSubstr("node 'node' (pixel_to_base): parameter 'calibration':"));
}

}  // namespace
}  // namespace pipekit::localiser::test
