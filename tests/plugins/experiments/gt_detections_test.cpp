#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pipekit/error.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::experiments::test {
namespace {

using pipekit::testing::NodeHarness;
using ::testing::HasSubstr;

GroundTruthObject object(int id, int class_id, BoxPx box, double visible = 1.0) {
  GroundTruthObject o;
  o.id = id;
  o.class_id = class_id;
  o.label = "class_" + std::to_string(class_id);
  o.height_m = 0.1155;
  o.box = box;
  o.visible_fraction = visible;
  return o;
}

GroundTruth truth(std::vector<GroundTruthObject> objects, std::uint64_t frame = 0) {
  GroundTruth g;
  g.frame = frame;
  g.objects = std::move(objects);
  return g;
}

TEST(GtDetections, GivesTheTrueClassLabelAndVisibleBoxOfEveryVisibleEnoughObject) {
  NodeHarness h("gt_detections", "{min_visible_fraction: 0.3}");
  GroundTruthObject held = object(4, 7, {100, 100, 200, 300});
  held.attached = true;
  h.push("ground_truth",
         truth({object(1, 3, {800, 400, 870, 560}, 0.9), object(2, 5, {10, 10, 60, 90}, 0.2),
                object(3, 9, {0, 0, 0, 0}, 0.0), held, object(5, 13, {1900, 500, 1920, 600}, 1.0)}),
         Timestamp(5));
  ASSERT_EQ(h.run(), Status::ok());
  const auto out = h.values<Detections>("detections");
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].frame_id, "color");
  EXPECT_EQ(out[0].image_width, 1920);
  EXPECT_EQ(out[0].image_height, 1080);
  ASSERT_EQ(out[0].items.size(), 2U);
  const Detection& d = out[0].items[0];
  EXPECT_EQ(d.class_id, 3);
  EXPECT_EQ(d.label, "class_3");
  EXPECT_EQ(d.score, 1.0F);
  EXPECT_EQ(d.box.x1, 800);
  EXPECT_EQ(d.box.y1, 400);
  EXPECT_EQ(d.box.x2, 870);
  EXPECT_EQ(d.box.y2, 560);
  EXPECT_FALSE(d.truncated);
  EXPECT_EQ(out[0].items[1].class_id, 13);
  EXPECT_TRUE(out[0].items[1].truncated);  // it reaches the right border
  EXPECT_EQ(h.outputs("detections")[0].timestamp(), Timestamp(5));
}

TEST(GtDetections, TakesTheImageSizeFromInfoAndClipsBoxesToIt) {
  NodeHarness h("gt_detections", "{include_attached: true}", {.latched_inputs = {"info"}});
  RgbdCameraInfo info;
  info.color = {"color", 960, 540, 530, 534, 482, 262, {}};
  h.push("info", info, Timestamp(1));
  GroundTruthObject held = object(4, 7, {900, 500, 1000, 600});
  held.attached = true;
  h.push("ground_truth", truth({held}), Timestamp(2));
  ASSERT_EQ(h.run(), Status::ok());
  const auto out = h.values<Detections>("detections");
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].image_width, 960);
  ASSERT_EQ(out[0].items.size(), 1U);
  EXPECT_EQ(out[0].items[0].box.x2, 960);
  EXPECT_EQ(out[0].items[0].box.y2, 540);
  EXPECT_TRUE(out[0].items[0].truncated);
}

TEST(GtDetections, JitterIsSeededUnbiasedAndHasTheRequestedSigma) {
  const auto run = [](const std::string& params) {
    NodeHarness h("gt_detections", params);
    for (int f = 0; f < 1500; ++f)
      h.push("ground_truth",
             truth({object(1, 1, {900, 400, 980, 560}), object(2, 2, {500, 400, 560, 500})},
                   static_cast<std::uint64_t>(f)),
             Timestamp(f + 1));
    EXPECT_EQ(h.run(), Status::ok());
    return h.values<Detections>("detections");
  };
  const auto a = run("{jitter_px: 3, seed: 4}");
  const auto b = run("{jitter_px: 3, seed: 4}");
  const auto c = run("{jitter_px: 3, seed: 5}");
  ASSERT_EQ(a.size(), 1500U);
  double sum = 0, sum2 = 0, sum_c = 0, sum_c2 = 0;
  int same_as_b = 0, same_as_c = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = a[i].items[0].box.x1 - 900.0;
    sum += e;
    sum2 += e * e;
    const double ec = a[i].items[0].box.center_x() - 940.0;
    sum_c += ec;
    sum_c2 += ec * ec;
    same_as_b += a[i].items[0].box.x1 == b[i].items[0].box.x1 ? 1 : 0;
    same_as_c += a[i].items[0].box.x1 == c[i].items[0].box.x1 ? 1 : 0;
    EXPECT_NE(a[i].items[0].box.x1 - 900.0F, a[i].items[1].box.x1 - 500.0F);  // objects differ
  }
  const double n = static_cast<double>(a.size());
  EXPECT_NEAR(sum / n, 0.0, 0.25);
  EXPECT_NEAR(std::sqrt(sum2 / n), 3.0, 0.2);
  EXPECT_NEAR(std::sqrt(sum_c2 / n), 3.0 / std::sqrt(2.0), 0.15);  // the centre moves by sigma / sqrt(2)
  EXPECT_EQ(same_as_b, 1500);
  EXPECT_LT(same_as_c, 10);
}

TEST(GtDetections, RejectsBadGroundTruthWithTheObjectNamed) {
  const auto error = [](GroundTruthObject o) {
    NodeHarness h("gt_detections");
    h.push("ground_truth", truth({o}), Timestamp(1));
    return h.run().message();
  };
  EXPECT_THAT(error(object(3, 1, {NAN, 0, 10, 10})), HasSubstr("ground-truth object 3 (class_1) has a non-finite box"));
  EXPECT_THAT(error(object(4, 2, {50, 0, 10, 10})),
              HasSubstr("ground-truth object 4 (class_2) has a box with x2 < x1 or y2 < y1"));
  EXPECT_THAT(error(object(5, 2, {0, 0, 10, 10}, 1.5)),
              HasSubstr("ground-truth object 5 (class_2) has visible fraction 1.500000, outside 0 ... 1"));
}

TEST(GtDetections, RejectsParametersOutOfRange) {
  try {
    NodeHarness h("gt_detections", "{jitter_px: -1}");
    FAIL() << "accepted a negative jitter";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("jitter_px"));
  }
  try {
    NodeHarness h("gt_detections", "{min_visible_fraction: 2}");
    FAIL() << "accepted a visible fraction of 2";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("min_visible_fraction"));
  }
}

}  // namespace
}  // namespace pipekit::experiments::test
