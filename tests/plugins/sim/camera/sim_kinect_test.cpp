// The sim_kinect node, loaded from the built sim plugin through the SDK harness.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "pipekit/sim/world.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"
#include "scenes.hpp"

namespace pipekit::sim {
namespace {

using pipekit::testing::HarnessOptions;
using pipekit::testing::NodeHarness;
using ::testing::HasSubstr;

std::shared_ptr<testing::FakeWorld> world_with_cans() {
  WorldSnapshot w = testing::table_scene();
  w.objects.push_back(testing::can_object(4, testing::pose(0.6, 0.4, 0.0), 0.033, 0.12));
  w.objects.push_back(testing::box_object(9, testing::pose(0.75, 0.6, 0.0), 0.06, 0.05, 0.15));
  return std::make_shared<testing::FakeWorld>(w);
}

std::string params(const std::string& extra = "") {
  return "{camera: " + testing::small_camera() + (extra.empty() ? "" : ", " + extra) + "}";
}

TEST(SimKinect, EmitsEveryOutputOfAFrameWithOneTimestampSteppingByThePeriod) {
  NodeHarness h("sim_kinect", params("frames: 4, fps: 20, seed: 3"));
  auto world = world_with_cans();
  h.provide<World>("world", world);
  const Status s = h.run();
  ASSERT_TRUE(s.is_ok()) << s.message();
  for (const char* port : {"color", "depth", "info", "ground_truth", "labels"}) {
    const auto& packets = h.outputs(port);
    ASSERT_EQ(packets.size(), 4U) << port;
    for (std::size_t i = 0; i < packets.size(); ++i) {
      EXPECT_EQ(packets[i].timestamp().ns, h.outputs("color")[i].timestamp().ns) << port;
      if (i > 0) {
        EXPECT_EQ(packets[i].timestamp().ns - packets[i - 1].timestamp().ns, 50'000'000) << port;
      }
    }
  }
  const auto color = h.values<Image>("color");
  EXPECT_EQ(color[0].width, 192);
  EXPECT_EQ(color[0].height, 108);
  EXPECT_EQ(color[0].format, PixelFormat::kBgr8);
  EXPECT_EQ(color[0].frame_id, "color");
  const auto depth = h.values<Image>("depth");
  EXPECT_EQ(depth[0].width, 128);
  EXPECT_EQ(depth[0].format, PixelFormat::kGray16);
  EXPECT_EQ(depth[0].frame_id, "depth");
  const auto labels = h.values<Image>("labels");
  EXPECT_EQ(labels[0].format, PixelFormat::kGray16);
  const auto info = h.values<RgbdCameraInfo>("info");
  EXPECT_DOUBLE_EQ(info[0].color.fx, 105.94);
  EXPECT_DOUBLE_EQ(info[0].depth.cx, 63.725);
  EXPECT_NEAR(info[0].X_CD.position_m.x, -0.052, 1e-12);
  const auto gt = h.values<GroundTruth>("ground_truth");
  for (std::size_t i = 0; i < gt.size(); ++i) {
    EXPECT_EQ(gt[i].frame, i);
    ASSERT_EQ(gt[i].objects.size(), 2U);
    EXPECT_EQ(gt[i].objects[0].id, 4);
    EXPECT_EQ(gt[i].objects[1].id, 9);
    EXPECT_GT(gt[i].objects[0].visible_fraction, 0.9);
    EXPECT_NEAR(gt[i].X_BC.position_m.x, 1.75, 1e-12);
  }
  // Noise differs from frame to frame.
  EXPECT_NE(std::memcmp(depth[0].data(), depth[1].data(), depth[0].size_bytes()), 0);
  EXPECT_TRUE(world->scatter_seeds.empty());
}

TEST(SimKinect, TheSameSeedGivesTheSameFrames) {
  auto run = [](const std::string& seed) {
    NodeHarness h("sim_kinect", params("frames: 2, seed: " + seed + ", blur_sigma_px: 0.7"));
    h.provide<World>("world", world_with_cans());
    EXPECT_EQ(h.run(), Status::ok());
    return std::pair{h.values<Image>("color"), h.values<Image>("depth")};
  };
  const auto a = run("5"), b = run("5"), c = run("6");
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(std::memcmp(a.first[i].data(), b.first[i].data(), a.first[i].size_bytes()), 0);
    EXPECT_EQ(std::memcmp(a.second[i].data(), b.second[i].data(), a.second[i].size_bytes()), 0);
    EXPECT_NE(std::memcmp(a.first[i].data(), c.first[i].data(), a.first[i].size_bytes()), 0);
    EXPECT_NE(std::memcmp(a.second[i].data(), c.second[i].data(), a.second[i].size_bytes()), 0);
  }
}

TEST(SimKinect, ScattersTheWorldEveryNFramesWithSeedPlusFrame) {
  NodeHarness h("sim_kinect", params("frames: 5, seed: 100, scatter_every: 2"));
  auto world = world_with_cans();
  h.provide<World>("world", world);
  ASSERT_EQ(h.run(), Status::ok());
  EXPECT_EQ(world->scatter_seeds, (std::vector<std::uint64_t>{100, 102, 104}));
}

TEST(SimKinect, AScatterFailureIsANodeErrorWithTheReason) {
  NodeHarness h("sim_kinect", params("frames: 3, seed: 7, scatter_every: 1"));
  auto world = world_with_cans();
  world->scatter_error = "20 objects do not fit on the table";
  h.provide<World>("world", world);
  const Status s = h.run();
  ASSERT_TRUE(s.is_error());
  EXPECT_THAT(s.message(), HasSubstr("frame 0: the world could not scatter a new scene (seed 7): 20 objects do not "
                                     "fit on the table"));
  EXPECT_TRUE(h.outputs("color").empty());
}

std::string configure_error(const std::string& yaml) {
  try {
    NodeHarness h("sim_kinect", yaml);
    h.provide<World>("world", world_with_cans());
    const Status s = h.run();
    return s.is_ok() ? "(ran)" : s.message();
  } catch (const Error& e) {
    return e.what();
  }
}

TEST(SimKinect, BadCameraFilesAreConfigurationErrorsNamingTheFileAndLine) {
  const std::string missing = configure_error("{camera: /nonexistent/kinect.yaml}");
  EXPECT_THAT(missing, HasSubstr("/nonexistent/kinect.yaml: cannot open the camera file"));
  const std::string bad_fx = testing::write_temp(
      "bad_fx.yaml", testing::replace(testing::read(testing::camera_file()), "  fx: 1059.4", "  fx: -1059.4"));
  EXPECT_THAT(configure_error("{camera: " + bad_fx + "}"),
              HasSubstr(bad_fx + ":" + testing::line_of(testing::read(testing::camera_file()), "  fx: 1059.4") +
                        "7: color.fx must be > 0"));
  const std::string bad_rot = testing::write_temp(
      "bad_rot.yaml", testing::replace(testing::read(testing::camera_file()), "[1.000000, 0.000000, 0.000000]",
                                       "[1.000000, 0.500000, 0.000000]"));
  EXPECT_THAT(configure_error("{camera: " + bad_rot + "}"),
              HasSubstr(bad_rot + ":" +
                        testing::line_of(testing::read(testing::camera_file()), "[0.000000, 0.413803, -0.910366]") +
                        "5: X_BC.rotation is not a rotation matrix"));
  EXPECT_THAT(configure_error("{camera: " + testing::write_temp("junk.yaml", "color: {width: [\n") + "}"),
              HasSubstr("junk.yaml:2:1: malformed YAML"));
}

TEST(SimKinect, BadParametersAreRejectedBeforeAnythingRuns) {
  EXPECT_THAT(configure_error(params("fps: 0")), HasSubstr("fps"));
  EXPECT_THAT(configure_error(params("threads: 0")), HasSubstr("threads"));
  EXPECT_THAT(configure_error(params("scatter_every: -1")), HasSubstr("scatter_every"));
  EXPECT_THAT(configure_error(params("exposure: 3")), HasSubstr("exposure"));
  EXPECT_THAT(configure_error("{fps: 30, camera: \"\"}"), HasSubstr("camera"));  // a path given must not be empty
  EXPECT_EQ(configure_error("{frames: 1}"), "(ran)");  // no camera file: the shipped one
}

}  // namespace
}  // namespace pipekit::sim
