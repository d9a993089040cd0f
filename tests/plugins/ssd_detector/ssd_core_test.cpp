// The SSD maths against hand-computed cases: prior boxes, decoding, per-class NMS, box mapping.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "ssd_core.hpp"

namespace pipekit::ssd {
namespace {

using ::testing::HasSubstr;

void expect_prior(const Prior& p, double cx, double cy, double w, double h) {
  EXPECT_NEAR(p.cx, cx, 1e-6);
  EXPECT_NEAR(p.cy, cy, 1e-6);
  EXPECT_NEAR(p.w, w, 1e-6);
  EXPECT_NEAR(p.h, h, 1e-6);
}

// A 16 x 8 input, one head of 2 x 1 cells of 8 px, min 4, max 16, aspect ratio 4.
PriorConfig one_head() {
  PriorConfig c;
  c.steps = {8};
  c.feature_maps = {{2, 1}};
  c.min_sizes = {{4}};
  c.max_sizes = {{16}};
  c.aspect_ratios = {{4}};
  return c;
}

TEST(Priors, OneHeadInTheContractsOrderByHand) {
  const auto p = make_priors(one_head(), 16, 8);
  ASSERT_EQ(p.size(), 8U);  // 2 cells x (square + max square + 2 for the ratio)
  // Cell (0, 0): centre (0.5 * 8 / 16, 0.5 * 8 / 8).
  expect_prior(p[0], 0.25, 0.5, 4.0 / 16, 4.0 / 8);     // s x s
  expect_prior(p[1], 0.25, 0.5, 8.0 / 16, 8.0 / 8);     // sqrt(4 * 16) = 8
  expect_prior(p[2], 0.25, 0.5, 8.0 / 16, 2.0 / 8);     // s * sqrt(4) x s / sqrt(4)
  expect_prior(p[3], 0.25, 0.5, 2.0 / 16, 8.0 / 8);     // s / sqrt(4) x s * sqrt(4)
  // Cell (1, 0): centre x 1.5 * 8 / 16.
  expect_prior(p[4], 0.75, 0.5, 4.0 / 16, 4.0 / 8);
  expect_prior(p[7], 0.75, 0.5, 2.0 / 16, 8.0 / 8);
}

TEST(Priors, WithoutFlipEachAspectRatioGivesOnePriorOfThatWidthOverHeight) {
  PriorConfig c = one_head();
  c.aspect_ratios = {{0.25, 4}};  // tall (w/h 1/4), then wide
  c.flip = false;
  EXPECT_EQ(priors_per_cell(c, 0), 4);  // square, max square, one per ratio
  const auto p = make_priors(c, 16, 8);
  ASSERT_EQ(p.size(), 8U);
  expect_prior(p[0], 0.25, 0.5, 4.0 / 16, 4.0 / 8);
  expect_prior(p[1], 0.25, 0.5, 8.0 / 16, 8.0 / 8);
  expect_prior(p[2], 0.25, 0.5, 2.0 / 16, 8.0 / 8);  // s * sqrt(1/4) x s / sqrt(1/4)
  expect_prior(p[3], 0.25, 0.5, 8.0 / 16, 2.0 / 8);  // s * sqrt(4) x s / sqrt(4)
  expect_prior(p[4], 0.75, 0.5, 4.0 / 16, 4.0 / 8);  // the next cell
  c.flip = true;
  EXPECT_EQ(priors_per_cell(c, 0), 6);
}

TEST(Priors, HeadsThenRowsThenColumnsThenSizes) {
  PriorConfig c;
  c.steps = {10, 20};
  c.feature_maps = {{2, 2}, {1, 1}};
  c.min_sizes = {{5, 7}, {20}};  // two min sizes on head 0, no max sizes, no ratios
  const auto p = make_priors(c, 20, 20);
  ASSERT_EQ(p.size(), 2U * 2U * 2U + 1U);
  EXPECT_EQ(priors_per_cell(c, 0), 2);
  // Row 0, column 0: the two sizes; then column 1; then row 1.
  expect_prior(p[0], 0.25, 0.25, 0.25, 0.25);
  expect_prior(p[1], 0.25, 0.25, 0.35, 0.35);
  expect_prior(p[2], 0.75, 0.25, 0.25, 0.25);
  expect_prior(p[4], 0.25, 0.75, 0.25, 0.25);
  expect_prior(p[8], 0.5, 0.5, 1.0, 1.0);  // head 1
}

TEST(Priors, ClipKeepsThemInsideTheUnitSquare) {
  PriorConfig c = one_head();
  c.max_sizes = {{64}};  // sqrt(4 * 64) = 16 px: 1 wide, 2 high
  c.clip = true;
  const auto p = make_priors(c, 16, 8);
  expect_prior(p[1], 0.25, 0.5, 1.0, 1.0);
  c.clip = false;
  expect_prior(make_priors(c, 16, 8)[1], 0.25, 0.5, 1.0, 2.0);
}

TEST(Priors, BadConfigsAreNamed) {
  PriorConfig c = one_head();
  c.feature_maps.push_back({1, 1});
  EXPECT_EQ(check_priors(c), "priors: feature_maps has 2 entries, steps has 1 (one per head)");
  c = one_head();
  c.max_sizes = {{16, 32}};
  EXPECT_EQ(check_priors(c), "priors: head 0: max_sizes has 2 sizes, min_sizes 1 (they pair up)");
  c = one_head();
  c.min_sizes = {{0}};
  EXPECT_EQ(check_priors(c), "priors: head 0: min sizes must be > 0");
  c = one_head();
  c.steps = {};
  EXPECT_EQ(check_priors(c), "priors: steps is empty (one step per output head)");
  c = one_head();
  c.aspect_ratios = {{-1}};
  EXPECT_THROW((void)make_priors(c, 16, 8), std::invalid_argument);
}

TEST(Decode, CentreSizeWithVariancesByHand) {
  const Prior p{0.5F, 0.5F, 0.2F, 0.4F};
  const float d[4] = {1.0F, -1.0F, std::log(2.0F) / 0.2F, 0.0F};
  const Candidate c = decode_box(p, d, 0.1F, 0.2F);
  // cx = 0.5 + 1 * 0.1 * 0.2, cy = 0.5 - 1 * 0.1 * 0.4, w = 0.2 * 2, h = 0.4.
  EXPECT_NEAR(c.x1, 0.52 - 0.2, 1e-6);
  EXPECT_NEAR(c.y1, 0.46 - 0.2, 1e-6);
  EXPECT_NEAR(c.x2, 0.52 + 0.2, 1e-6);
  EXPECT_NEAR(c.y2, 0.46 + 0.2, 1e-6);
}

TEST(Decode, RawHeadsKeepScoresAtOrAboveTheThresholdPerClass) {
  const std::vector<Prior> priors = {{0.25F, 0.5F, 0.5F, 1.0F}, {0.75F, 0.5F, 0.5F, 1.0F}};
  const float loc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  // Prior 0: class 1 at the threshold exactly, class 2 below; prior 1: class 2 only.
  const float conf[6] = {0.2F, 0.5F, 0.3F, 0.1F, 0.2F, 0.7F};
  std::vector<Candidate> out;
  decode_raw_heads(loc, conf, 2, 3, priors, 0.1F, 0.2F, 0.5F, {}, out);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].class_id, 1);
  EXPECT_FLOAT_EQ(out[0].score, 0.5F);
  EXPECT_FLOAT_EQ(out[0].x1, 0.0F);
  EXPECT_FLOAT_EQ(out[0].x2, 0.5F);
  EXPECT_EQ(out[1].class_id, 2);
  EXPECT_FLOAT_EQ(out[1].x1, 0.5F);
  // A class mask keeps class 2 only.
  out.clear();
  decode_raw_heads(loc, conf, 2, 3, priors, 0.1F, 0.2F, 0.5F, {0, 0, 1}, out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].class_id, 2);
}

Candidate box(int cls, float score, float x1, float y1, float x2, float y2) { return {cls, score, x1, y1, x2, y2}; }

TEST(Nms, IouByHand) {
  EXPECT_FLOAT_EQ(iou(box(1, 1, 0, 0, 1, 1), box(1, 1, 0.5F, 0, 1.5F, 1)), 0.5F / 1.5F);
  EXPECT_FLOAT_EQ(iou(box(1, 1, 0, 0, 1, 1), box(1, 1, 1, 0, 2, 1)), 0.0F);  // touching
  EXPECT_FLOAT_EQ(iou(box(1, 1, 0, 0, 0, 1), box(1, 1, 0, 0, 1, 1)), 0.0F);  // empty
}

// Two unit squares shifted by s overlap with IoU (1 - s) / (1 + s): 0.45 at s = 0.3793.
TEST(Nms, OverlapJustAboveTheThresholdIsSuppressedJustBelowIsKept) {
  std::vector<Candidate> c = {box(1, 0.9F, 0, 0, 1, 1), box(1, 0.8F, 0.37F, 0, 1.37F, 1)};  // IoU 0.4599
  auto kept = nms_per_class(c, 0.45F, 200);
  ASSERT_EQ(kept.size(), 1U);
  EXPECT_FLOAT_EQ(kept[0].score, 0.9F);
  c = {box(1, 0.9F, 0, 0, 1, 1), box(1, 0.8F, 0.39F, 0, 1.39F, 1)};  // IoU 0.4388
  kept = nms_per_class(c, 0.45F, 200);
  EXPECT_EQ(kept.size(), 2U);
}

TEST(Nms, DifferentClassesNeverSuppressEachOther) {
  std::vector<Candidate> c = {box(1, 0.9F, 0, 0, 1, 1), box(2, 0.8F, 0, 0, 1, 1), box(3, 0.7F, 0, 0, 1, 1)};
  const auto kept = nms_per_class(c, 0.45F, 200);
  ASSERT_EQ(kept.size(), 3U);
  EXPECT_EQ(kept[0].class_id, 1);
  EXPECT_EQ(kept[1].class_id, 2);
  EXPECT_EQ(kept[2].class_id, 3);
}

TEST(Nms, GreedyComparesWithKeptBoxesOnly) {
  // B overlaps A (suppressed); C overlaps B but not A: kept, since B was not kept.
  std::vector<Candidate> c = {box(1, 0.9F, 0, 0, 1, 1), box(1, 0.8F, 0.2F, 0, 1.2F, 1), box(1, 0.7F, 1.1F, 0, 2.1F, 1)};
  const auto kept = nms_per_class(c, 0.45F, 200);
  ASSERT_EQ(kept.size(), 2U);
  EXPECT_FLOAT_EQ(kept[1].score, 0.7F);
}

TEST(Nms, TopKKeepsTheBestOverallAcrossClasses) {
  std::vector<Candidate> c = {box(1, 0.6F, 0, 0, 1, 1), box(2, 0.9F, 5, 5, 6, 6), box(1, 0.8F, 3, 3, 4, 4),
                              box(3, 0.7F, 8, 8, 9, 9)};
  const auto kept = nms_per_class(c, 0.45F, 2);
  ASSERT_EQ(kept.size(), 2U);
  EXPECT_FLOAT_EQ(kept[0].score, 0.9F);
  EXPECT_FLOAT_EQ(kept[1].score, 0.8F);
  EXPECT_EQ(nms_per_class(c, 0.45F, 0).size(), 4U);  // 0: all
}

TEST(Nms, PerClassLimitTakesTheBestCandidatesOfEachClassFirst) {
  std::vector<Candidate> c = {box(1, 0.5F, 0, 0, 1, 1), box(1, 0.9F, 3, 3, 4, 4), box(1, 0.7F, 6, 6, 7, 7),
                              box(2, 0.4F, 0, 0, 1, 1)};
  const auto kept = nms_per_class(c, 0.45F, 0, 2);
  ASSERT_EQ(kept.size(), 3U);  // class 1: 0.9 and 0.7; class 2: 0.4
  EXPECT_FLOAT_EQ(kept[0].score, 0.9F);
  EXPECT_FLOAT_EQ(kept[1].score, 0.7F);
  EXPECT_FLOAT_EQ(kept[2].score, 0.4F);
}

TEST(Nms, AcrossClassesALowerScoredBoxOfAnyClassOverlappingAKeptOneIsDropped) {
  // 0.9 class 1 and 0.8 class 2 on one object (IoU 0.6); 0.7 class 2 overlaps only the dropped one
  // (IoU 0.5 with it, 0.2 with the kept one): kept; 0.6 class 3 elsewhere: kept.
  const std::vector<Candidate> in = {box(1, 0.9F, 0, 0, 1, 1), box(2, 0.8F, 0.25F, 0, 1.25F, 1),
                                     box(2, 0.7F, 0.75F, 0, 1.75F, 1), box(3, 0.6F, 5, 5, 6, 6)};
  EXPECT_NEAR(iou(in[0], in[1]), 0.6, 1e-6);
  EXPECT_NEAR(iou(in[0], in[2]), 0.25 / 1.75, 1e-6);
  std::vector<Candidate> d = in;
  suppress_across_classes(d, 0.5F);
  ASSERT_EQ(d.size(), 3U);
  EXPECT_FLOAT_EQ(d[0].score, 0.9F);
  EXPECT_FLOAT_EQ(d[1].score, 0.7F);
  EXPECT_FLOAT_EQ(d[2].score, 0.6F);
  d = in;
  suppress_across_classes(d, 0.6F);  // IoU 0.6 is not > 0.6: all kept
  EXPECT_EQ(d.size(), 4U);
  d = in;
  suppress_across_classes(d, 1.0F);  // off
  EXPECT_EQ(d.size(), 4U);
}

TEST(Mapping, NormalisedBoxesGoBackThroughTheRoi) {
  // A 640 x 320 crop at (100, 50): x_img = 100 + x_n * 640, y_img = 50 + y_n * 320, whatever the
  // network's input size.
  const BoxImg b = to_image(box(1, 1, 0.25F, 0.5F, 0.75F, 1.0F), RoiPx{100, 50, 640, 320});
  EXPECT_FLOAT_EQ(b.x1, 260.0F);
  EXPECT_FLOAT_EQ(b.y1, 210.0F);
  EXPECT_FLOAT_EQ(b.x2, 580.0F);
  EXPECT_FLOAT_EQ(b.y2, 370.0F);
}

}  // namespace
}  // namespace pipekit::ssd
