#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "pipekit/node.hpp"
#include "pipekit/types/vision.hpp"
#include "pipekit_dataset/voc_eval.hpp"

namespace pipekit::dataset {

/// detection_eval: scores a detector against ground truth the way Pascal VOC does (IoU > 0.5 with
/// a box of the same class, one hit per box, duplicates false positives, difficult boxes ignored;
/// see pipekit_dataset/voc_eval.hpp) and writes the result at the end of the stream:
///
///   <folder>/report.md       a Markdown report: the run, a table of every class (ground-truth boxes,
///                            difficult, detections, true and false positives, recall, AP both ways),
///                            and mAP both ways
///   <folder>/per_class.csv   the same table as CSV
///
/// Both APs are reported: `AP (all points)`, VOC2010's area under the interpolated
/// precision/recall curve, and `AP (VOC07 11-pt)`, VOC2007's 11-point interpolation. mAP is the mean
/// over the classes with ground truth. With min_map > 0 the run fails (after writing the report) when
/// the mAP of `metric` is below it: a pipeline that guards a model in CI.
///
/// Inputs (paired by timestamp, exactly):
///   detections    pipekit/Detections  what the detector found in an image
///   ground_truth  pipekit/Detections  the same image's annotated boxes (voc_source.ground_truth)
/// Params:
///   folder         path    required  where the report goes; created if missing
///   iou_threshold  float   0.5       a detection hits a box when their IoU is above this, 0 < t < 1
///   min_map        float   0         fail the run when the mAP is below this, 0 ... 1; 0 = no check
///   metric         string  "all_points"  the mAP min_map checks: all_points | voc07
///   labels         path    ""        class names in id order for the report; "" = the boxes' labels
///   title          string  "Detector evaluation"  the report's heading
///   notes          string  ""        a paragraph for the report (the model, the data)
/// Example:
///   eval:
///     type: detection_eval
///     params: {folder: ../build/eval, min_map: 0.9}
///     inputs: {detections: detector.detections, ground_truth: data.ground_truth}
class DetectionEval final : public Node {
 public:
  struct Params {
    Path folder;
    double iou_threshold = 0.5;
    double min_map = 0.0;
    std::string metric = "all_points";
    Path labels;
    std::string title = "Detector evaluation";
    std::string notes;
    void visit(ParamVisitor& v) {
      v.field("folder", folder, "folder for report.md and per_class.csv; created if missing").required();
      v.field("iou_threshold", iou_threshold, "IoU above which a detection hits a box").range(0, 1);
      v.field("min_map", min_map, "fail the run when the mAP is below this; 0 = no check").range(0, 1);
      v.field("metric", metric, "mAP that min_map checks: all_points (VOC2010) or voc07 (11-point)")
          .choices({"all_points", "voc07"});
      v.field("labels", labels, "class names in id order for the report; empty: the boxes' labels");
      v.field("title", title, "the report's heading");
      v.field("notes", notes, "a paragraph for the report");
    }
  };
  static constexpr auto kDetections = Input<Detections>{"detections", "the detector's boxes for an image"};
  static constexpr auto kGroundTruth = Input<Detections>{"ground_truth", "the same image's annotated boxes"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("VOC mAP@0.5 of detections against ground truth; a Markdown + CSV report")
        .input(kDetections)
        .input(kGroundTruth);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;
  Status end_of_stream(Context& ctx) override;

 private:
  [[nodiscard]] std::string report_markdown(const Evaluation& e) const;
  [[nodiscard]] static std::string report_csv(const Evaluation& e);

  Params params_;
  std::string node_id_;
  std::filesystem::path folder_;
  std::vector<std::string> class_names_;
  VocEvaluator evaluator_;
  std::uint64_t ground_truth_boxes_ = 0;
  std::uint64_t detections_ = 0;
  std::chrono::steady_clock::time_point started_;
  bool any_ = false;
};

}  // namespace pipekit::dataset
