#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "pipekit/error.hpp"
#include "pipekit/sim/world.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/vision.hpp"
#include "recording_world.hpp"

namespace pipekit::experiments::test {
namespace {

using pipekit::testing::NodeHarness;
using ::testing::HasSubstr;

/// A world of objects with ids 10 + k of classes k = 1 ... n that records every place_object().
std::shared_ptr<RecordingWorld> fake_world(int n) {
  std::vector<sim::ObjectState> objects;
  for (int k = 1; k <= n; ++k) {
    sim::ObjectState o;
    o.id = 10 + k;
    o.class_id = k;
    o.label = "class_" + std::to_string(k);
    o.height_m = 0.1 * k;
    o.X_BO.position_m = {0.5 + 0.01 * k, 0.3, 0.0};
    objects.push_back(o);
  }
  return std::make_shared<RecordingWorld>(std::move(objects));
}

constexpr double kParkX = -2.0, kParkY = 0.0, kSpacing = 0.25;

/// The ground truth a camera would report with class `k` at (x, y), every other object parked.
GroundTruth showing(int n, int k, double x, double y, std::uint64_t frame, double parked_visible = 0.0) {
  GroundTruth g;
  g.frame = frame;
  for (int c = 1; c <= n; ++c) {
    GroundTruthObject o;
    o.id = 10 + c;
    o.class_id = c;
    o.label = "class_" + std::to_string(c);
    o.height_m = 0.1 * c;
    if (c == k) {
      o.X_BO.position_m = {x, y, 0};
      o.box = {900, 400, 960, 560};
      o.visible_fraction = 1.0;
    } else {
      o.X_BO.position_m = {kParkX, kParkY + kSpacing * (c - 1), 0};
      o.visible_fraction = parked_visible;
    }
    g.objects.push_back(o);
  }
  return g;
}

struct ProtocolRun {
  Status status;
  std::vector<GroundTruth> out;
};

ProtocolRun run(const std::shared_ptr<RecordingWorld>& world, const std::string& params,
                const std::vector<GroundTruth>& frames) {
  NodeHarness h("localisation_protocol", params);
  h.provide<sim::World>("world", world);
  for (std::size_t i = 0; i < frames.size(); ++i) h.push("ground_truth", frames[i], Timestamp(1000 * (i + 1)));
  ProtocolRun r;
  r.status = h.run();
  r.out = h.values<GroundTruth>("ground_truth");
  return r;
}

TEST(LocalisationProtocol, PlacesEachObjectAtEachPositionAndPassesOnOnlyTheFramesThatShowIt) {
  auto world = fake_world(3);
  // Trials: class 2 at positions 1 and 3, then class 1 at positions 1 and 3 (the paper's (0.8, 0.2)
  // and (0.5, 0.7)); each with a stale frame first (the camera drew it before the change).
  std::vector<GroundTruth> frames;
  std::uint64_t f = 0;
  const std::vector<std::tuple<int, double, double>> trials = {
      {2, 0.8, 0.2}, {2, 0.5, 0.7}, {1, 0.8, 0.2}, {1, 0.5, 0.7}};
  for (std::size_t t = 0; t < trials.size(); ++t) {
    if (t > 0) {
      const auto& [k, x, y] = trials[t - 1];
      frames.push_back(showing(3, k, x, y, f++));  // stale: the previous trial
    }
    const auto& [k, x, y] = trials[t];
    frames.push_back(showing(3, k, x, y, f++));
    frames.push_back(showing(3, k, x, y, f++));
  }
  frames.push_back(showing(3, 1, 0.5, 0.7, f++));  // after the last trial: ignored
  const ProtocolRun r = run(world, "{objects: [2, 1], positions: [1, 3], frames_per_trial: 2}", frames);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  ASSERT_EQ(r.out.size(), 8U);
  const std::vector<std::uint64_t> expected_frames = {0, 1, 3, 4, 6, 7, 9, 10};
  for (std::size_t i = 0; i < r.out.size(); ++i) EXPECT_EQ(r.out[i].frame, expected_frames[i]);
  // Every trial parks the two other objects, then places its own object last.
  const std::vector<int> calls = world->placed_ids();
  ASSERT_EQ(calls.size(), 12U);
  EXPECT_EQ(std::vector<int>(calls.begin(), calls.begin() + 3), (std::vector<int>{11, 13, 12}));
  EXPECT_EQ(std::vector<int>(calls.end() - 3, calls.end()), (std::vector<int>{12, 13, 11}));
  const auto snap = world->snapshot();
  EXPECT_DOUBLE_EQ(snap->objects[0].X_BO.position_m.x, 0.5);
  EXPECT_DOUBLE_EQ(snap->objects[0].X_BO.position_m.y, 0.7);
  EXPECT_DOUBLE_EQ(snap->objects[1].X_BO.position_m.x, kParkX);
  EXPECT_DOUBLE_EQ(snap->objects[2].X_BO.position_m.y, kParkY + 2 * kSpacing);
}

TEST(LocalisationProtocol, DefaultsToEveryClassAtThePapersFourPositions) {
  auto world = fake_world(2);
  std::vector<GroundTruth> frames;
  const double pos[4][2] = {{0.8, 0.2}, {0.75, 0.35}, {0.5, 0.7}, {0.6, 0.6}};
  std::uint64_t f = 0;
  for (int k = 1; k <= 2; ++k)
    for (const auto& p : pos) frames.push_back(showing(2, k, p[0], p[1], f++));
  const ProtocolRun r = run(world, "{frames_per_trial: 1}", frames);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  EXPECT_EQ(r.out.size(), 8U);
}

TEST(LocalisationProtocol, YawsAreSeparateTrials) {
  auto world = fake_world(1);
  std::vector<GroundTruth> frames;
  for (double yaw_deg : {0.0, 90.0}) {
    GroundTruth g = showing(1, 1, 0.8, 0.2, 0);
    g.objects[0].X_BO.orientation = {std::cos(yaw_deg * M_PI / 360), 0, 0, std::sin(yaw_deg * M_PI / 360)};
    frames.push_back(g);
  }
  const ProtocolRun r = run(world, "{positions: [1], yaws_deg: [0, 90], frames_per_trial: 1}", frames);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  EXPECT_EQ(r.out.size(), 2U);
}

TEST(LocalisationProtocol, FailsWhenTheCameraNeverShowsTheTrial) {
  auto world = fake_world(2);
  std::vector<GroundTruth> frames(5, showing(2, 2, 0.6, 0.6, 0));
  const ProtocolRun r = run(world, "{max_stale_frames: 3}", frames);
  EXPECT_THAT(r.status.message(),
              HasSubstr("4 frames in a row do not show trial 1 of 8 (class 1 at position 1 (0.8, 0.2)): the camera "
                        "must render the same world resource the protocol sets"));
}

TEST(LocalisationProtocol, FailsWhenTheCameraStopsBeforeTheLastTrial) {
  auto world = fake_world(2);
  const ProtocolRun r = run(world, "{positions: [3], frames_per_trial: 2}",
                            {showing(2, 1, 0.5, 0.7, 0), showing(2, 1, 0.5, 0.7, 1), showing(2, 2, 0.5, 0.7, 2)});
  EXPECT_THAT(r.status.message(),
              HasSubstr("the camera stopped after 3 frames, in trial 2 of 2 (class 2 at position 3 (0.5, 0.7)) with 1 "
                        "of 2 frames: let the camera run until the protocol ends the run (frames: 0)"));
}

TEST(LocalisationProtocol, FailsWhenAParkedObjectIsInView) {
  auto world = fake_world(2);
  const ProtocolRun r = run(world, "{}", {showing(2, 1, 0.8, 0.2, 7, 0.5)});
  EXPECT_THAT(r.status.message(), HasSubstr("frame 7: parked object 12 (class_2) is in view (visible fraction "
                                            "0.500000): set park_xy_m to a place the camera cannot see"));
}

TEST(LocalisationProtocol, RejectsBadParametersNamingThem) {
  const auto error = [](const std::string& params) {
    try {
      auto world = fake_world(3);
      NodeHarness h("localisation_protocol", params);
      h.provide<sim::World>("world", world);
      return std::string(h.run().message());
    } catch (const Error& e) {
      return std::string(e.what());
    }
  };
  EXPECT_THAT(error("{objects: [1, 7]}"),
              HasSubstr("class 7 is not in the world (it holds classes 1, 2, 3); give the world a placement"));
  EXPECT_THAT(error("{objects: [1, 1]}"), HasSubstr("class 1 is listed twice"));
  EXPECT_THAT(error("{positions: [5]}"), HasSubstr("position 5 is not one of 1 ... 4 (positions_m has 4)"));
  EXPECT_THAT(error("{positions_m: [0.5, 0.2, 0.3]}"), HasSubstr("needs x, y pairs: got 3 numbers"));
  EXPECT_THAT(error("{yaws_deg: []}"), HasSubstr("needs at least one yaw"));
  EXPECT_THAT(error("{park_xy_m: [1]}"), HasSubstr("needs two finite numbers, x and y [m]"));
}

}  // namespace
}  // namespace pipekit::experiments::test
