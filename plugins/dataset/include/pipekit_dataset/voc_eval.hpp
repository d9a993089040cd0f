#pragma once
// Pascal VOC detection evaluation (Everingham et al., "The PASCAL Visual Object Classes (VOC)
// Challenge", IJCV 2010, and the VOC devkit's VOCevaldet), per class:
//
// - Detections are taken in decreasing score. Each is assigned to the ground-truth box of its class in
//   its image that it overlaps most; it is a true positive when that IoU is above the threshold (the
//   devkit's `ovmax > 0.5`) and the box was not taken by a higher-scoring detection, a false
//   positive otherwise (a duplicate counts as a false positive).
// - A detection assigned to a difficult box is ignored: neither a hit nor a false positive. Difficult
//   boxes do not count among the positives either, so missing them costs nothing.
// - Precision/recall over the ranked detections; AP is reported two ways:
//     ap_voc07      VOC2007's 11-point interpolated AP: the mean over recall r in {0, 0.1, ..., 1} of
//                   the highest precision at recall >= r;
//     ap_all_points VOC2010's area under the interpolated curve (precision made monotone from the
//                   right, summed over every change of recall).
// - mAP is the mean over the classes that have at least one (non-difficult) ground-truth box.
//
// IoU is computed on BoxPx (x2, y2 exclusive), i.e. areas width * height: the same as the devkit's
// "+1" areas on its inclusive pixel boxes.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "pipekit/types/vision.hpp"

namespace pipekit::dataset {

/// Intersection over union of two boxes; 0 when either is empty.
[[nodiscard]] double box_iou(const BoxPx& a, const BoxPx& b);

/// 11-point and all-points AP of a precision/recall curve (points in ranking order).
[[nodiscard]] double ap_voc07(const std::vector<double>& recall, const std::vector<double>& precision);
[[nodiscard]] double ap_all_points(const std::vector<double>& recall, const std::vector<double>& precision);

struct ClassEvaluation {
  int class_id = 0;
  std::string name;
  int positives = 0;       ///< ground-truth boxes that count (not difficult)
  int difficult = 0;       ///< difficult ground-truth boxes (ignored)
  int detections = 0;      ///< detections of this class, ignored ones included
  int true_positives = 0;
  int false_positives = 0;
  int ignored = 0;         ///< detections on difficult boxes
  double recall = 0.0;     ///< at the lowest score
  double precision = 0.0;  ///< at the lowest score
  double ap_voc07 = 0.0;
  double ap_all_points = 0.0;
  [[nodiscard]] bool counted() const { return positives > 0; }
};

struct Evaluation {
  std::size_t images = 0;
  std::vector<ClassEvaluation> classes;  ///< by class id
  double map_voc07 = 0.0;                ///< over counted classes
  double map_all_points = 0.0;
  int counted_classes = 0;
};

/// Accumulates images one at a time (the matching needs only one image's boxes); evaluate() at the end.
class VocEvaluator {
 public:
  explicit VocEvaluator(double iou_threshold = 0.5) : iou_threshold_(iou_threshold) {}

  /// Names classes in the report (id -> name); classes seen only in the data are named by their labels.
  void set_class_names(const std::vector<std::string>& names_by_id);

  /// One image: its detections and ground truth (class ids >= 1).
  void add_image(const std::vector<Detection>& detections, const std::vector<Detection>& ground_truth);

  [[nodiscard]] Evaluation evaluate() const;
  [[nodiscard]] std::size_t images() const { return images_; }

 private:
  struct Ranked {
    float score;
    signed char outcome;  ///< 1 true positive, 0 false positive
  };
  struct PerClass {
    std::string name;
    int positives = 0;
    int difficult = 0;
    int detections = 0;
    int ignored = 0;
    std::vector<Ranked> ranked;
  };
  PerClass& per_class(int id, const std::string& label);

  double iou_threshold_;
  std::size_t images_ = 0;
  std::map<int, PerClass> classes_;
};

}  // namespace pipekit::dataset
