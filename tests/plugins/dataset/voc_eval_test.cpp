// The VOC evaluation against cases computed by hand: the ranking, the two APs, duplicates, difficult
// boxes, the IoU threshold (strictly above, as the devkit), classes without ground truth.
#include <gtest/gtest.h>

#include <vector>

#include "pipekit_dataset/voc_eval.hpp"

namespace pipekit::dataset {
namespace {

Detection box(int cls, float x1, float y1, float x2, float y2, float score = 1.0F, bool difficult = false) {
  Detection d;
  d.class_id = cls;
  d.label = "c" + std::to_string(cls);
  d.score = score;
  d.box = BoxPx{x1, y1, x2, y2};
  d.difficult = difficult;
  return d;
}

const ClassEvaluation& of(const Evaluation& e, int id) {
  for (const ClassEvaluation& c : e.classes)
    if (c.class_id == id) return c;
  ADD_FAILURE() << "no class " << id;
  static ClassEvaluation none;
  return none;
}

TEST(VocEval, IouOfBoxes) {
  EXPECT_DOUBLE_EQ(box_iou({0, 0, 10, 10}, {5, 0, 15, 10}), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(box_iou({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0);
  EXPECT_DOUBLE_EQ(box_iou({0, 0, 10, 10}, {10, 0, 20, 10}), 0.0);  // touching: no overlap
  EXPECT_DOUBLE_EQ(box_iou({0, 0, 0, 10}, {0, 0, 10, 10}), 0.0);    // empty box
}

// Two boxes, three detections ranked hit, miss, hit: recall 0.5, 0.5, 1; precision 1, 0.5, 2/3.
// All points: 0.5 * 1 + 0.5 * 2/3 = 0.8333. 11-point: recall >= 0 ... 0.5 -> 1 (6 points),
// 0.6 ... 1 -> 2/3 (5 points): (6 + 10/3) / 11 = 0.84848.
TEST(VocEval, HandComputedApBothWays) {
  VocEvaluator ev;
  ev.add_image({box(1, 0, 0, 10, 10, 0.9F), box(1, 50, 50, 60, 60, 0.8F), box(1, 20, 0, 30, 10, 0.7F)},
               {box(1, 0, 0, 10, 10), box(1, 20, 0, 30, 10)});
  const Evaluation e = ev.evaluate();
  const ClassEvaluation& c = of(e, 1);
  EXPECT_EQ(c.positives, 2);
  EXPECT_EQ(c.true_positives, 2);
  EXPECT_EQ(c.false_positives, 1);
  EXPECT_NEAR(c.ap_all_points, 0.5 + 0.5 * 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(c.ap_voc07, (6.0 + 5.0 * 2.0 / 3.0) / 11.0, 1e-12);
  EXPECT_NEAR(c.recall, 1.0, 1e-12);
  EXPECT_NEAR(c.precision, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(e.counted_classes, 1);
  EXPECT_NEAR(e.map_all_points, c.ap_all_points, 1e-12);
}

// The ranking is over all images: the miss in image 2 scores above the hit in image 1.
// Ranked: hit (0.9, img 1), miss (0.85, img 2), hit (0.6, img 2), with 3 boxes in all:
// recall 1/3, 1/3, 2/3; precision 1, 1/2, 2/3. All points: 1/3 * 1 + 1/3 * 2/3 = 5/9.
// 11-point: r >= 0 ... 0.3 -> 1 (4 points), 0.4 ... 0.6 -> 2/3 (3 points), 0.7 ... 1 -> 0: (4 + 2) / 11.
TEST(VocEval, RankingSpansImages) {
  VocEvaluator ev;
  ev.add_image({box(1, 0, 0, 10, 10, 0.9F)}, {box(1, 0, 0, 10, 10), box(1, 40, 40, 50, 50)});
  ev.add_image({box(1, 70, 70, 80, 80, 0.85F), box(1, 0, 0, 10, 10, 0.6F)}, {box(1, 0, 0, 10, 10)});
  const ClassEvaluation c = of(ev.evaluate(), 1);
  EXPECT_EQ(c.positives, 3);
  EXPECT_NEAR(c.ap_all_points, 5.0 / 9.0, 1e-12);
  EXPECT_NEAR(c.ap_voc07, 6.0 / 11.0, 1e-12);
}

TEST(VocEval, DuplicateIsFalsePositive) {
  VocEvaluator ev;
  ev.add_image({box(1, 0, 0, 10, 10, 0.9F), box(1, 1, 0, 11, 10, 0.8F)}, {box(1, 0, 0, 10, 10)});
  const ClassEvaluation c = of(ev.evaluate(), 1);
  EXPECT_EQ(c.true_positives, 1);
  EXPECT_EQ(c.false_positives, 1);
  EXPECT_NEAR(c.ap_all_points, 1.0, 1e-12);  // the hit ranks first: full recall at precision 1
  EXPECT_NEAR(c.precision, 0.5, 1e-12);
}

TEST(VocEval, DifficultBoxesAreIgnored) {
  VocEvaluator ev;
  // A detection on the difficult box is neither hit nor miss; the difficult box is not a positive;
  // the one clean box found: AP 1.
  ev.add_image({box(1, 0, 0, 10, 10, 0.9F), box(1, 20, 0, 30, 10, 0.95F)},
               {box(1, 0, 0, 10, 10), box(1, 20, 0, 30, 10, 1.0F, true)});
  // Missing a difficult box costs nothing.
  ev.add_image({}, {box(1, 0, 0, 10, 10, 1.0F, true)});
  const ClassEvaluation c = of(ev.evaluate(), 1);
  EXPECT_EQ(c.positives, 1);
  EXPECT_EQ(c.difficult, 2);
  EXPECT_EQ(c.ignored, 1);
  EXPECT_EQ(c.false_positives, 0);
  EXPECT_NEAR(c.ap_all_points, 1.0, 1e-12);
  EXPECT_NEAR(c.ap_voc07, 1.0, 1e-12);
}

TEST(VocEval, IouMustBeAboveThreshold) {
  // The box [0,10] x [0,10] against [0,20] x [0,10]: IoU 100 / 200 = 0.5 exactly, not a hit; against
  // [0,15] x [0,10]: 100 / 150 = 0.667, a hit.
  VocEvaluator ev;
  ev.add_image({box(1, 0, 0, 20, 10, 0.9F)}, {box(1, 0, 0, 10, 10)});
  ev.add_image({box(2, 0, 0, 15, 10, 0.9F)}, {box(2, 0, 0, 10, 10)});
  const Evaluation e = ev.evaluate();
  EXPECT_EQ(of(e, 1).true_positives, 0);
  EXPECT_NEAR(of(e, 1).ap_all_points, 0.0, 1e-12);
  EXPECT_EQ(of(e, 2).true_positives, 1);
  EXPECT_NEAR(e.map_all_points, 0.5, 1e-12);

  VocEvaluator loose(0.4);
  loose.add_image({box(1, 0, 0, 20, 10, 0.9F)}, {box(1, 0, 0, 10, 10)});
  EXPECT_EQ(of(loose.evaluate(), 1).true_positives, 1);
}

TEST(VocEval, WrongClassIsAMissAndAFalsePositive) {
  VocEvaluator ev;
  ev.add_image({box(2, 0, 0, 10, 10, 0.9F)}, {box(1, 0, 0, 10, 10)});
  const Evaluation e = ev.evaluate();
  EXPECT_EQ(of(e, 1).true_positives, 0);
  EXPECT_EQ(of(e, 2).false_positives, 1);
  // Class 2 has no ground truth: not in the mean.
  EXPECT_FALSE(of(e, 2).counted());
  EXPECT_EQ(e.counted_classes, 1);
  EXPECT_NEAR(e.map_all_points, 0.0, 1e-12);
}

TEST(VocEval, NamedClassesWithoutDataAreListedNotCounted) {
  VocEvaluator ev;
  ev.set_class_names({"can", "bottle", "box"});
  ev.add_image({box(1, 0, 0, 10, 10, 0.5F)}, {box(1, 0, 0, 10, 10)});
  const Evaluation e = ev.evaluate();
  ASSERT_EQ(e.classes.size(), 3U);
  EXPECT_EQ(e.classes[1].name, "bottle");
  EXPECT_EQ(e.counted_classes, 1);
  EXPECT_NEAR(e.map_voc07, 1.0, 1e-12);
}

TEST(VocEval, ApOfCurves) {
  EXPECT_NEAR(ap_all_points({}, {}), 0.0, 1e-12);
  EXPECT_NEAR(ap_voc07({}, {}), 0.0, 1e-12);
  // Precision rising later lifts the earlier points (the envelope).
  EXPECT_NEAR(ap_all_points({0.25, 0.5, 0.75, 1.0}, {1.0, 0.5, 0.6, 0.8}), 0.25 + 0.75 * 0.8, 1e-12);
}

}  // namespace
}  // namespace pipekit::dataset
