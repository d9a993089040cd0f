#include "detection_eval.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>

#include "pipekit_dataset/atomic_file.hpp"
#include "pipekit_dataset/voc_reader.hpp"

namespace pipekit::dataset {
namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string check_boxes(const Detections& d, const char* what, std::uint64_t frame) {
  for (std::size_t k = 0; k < d.items.size(); ++k) {
    const Detection& x = d.items[k];
    const std::string who = std::string(what) + " of image " + std::to_string(frame) + ", box " + std::to_string(k);
    if (x.class_id < 1) return who + " has class id " + std::to_string(x.class_id) + " (ids start at 1)";
    const BoxPx& b = x.box;
    if (!std::isfinite(b.x1) || !std::isfinite(b.y1) || !std::isfinite(b.x2) || !std::isfinite(b.y2))
      return who + " (" + x.label + ") has a coordinate that is not a finite number";
    if (!std::isfinite(x.score)) return who + " (" + x.label + ") has a score that is not a finite number";
  }
  return {};
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

void DetectionEval::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  node_id_ = cfg.node_id();
  folder_ = params_.folder.value;
  if (folder_.empty()) cfg.fail("folder", "is empty");
  if (!(params_.iou_threshold > 0.0 && params_.iou_threshold < 1.0))
    cfg.fail("iou_threshold", "must be between 0 and 1 (exclusive)");
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (ec) cfg.fail("folder", "cannot create folder '" + folder_.string() + "': " + ec.message());
  if (!params_.labels.value.empty()) {
    try {
      class_names_ = read_class_names(params_.labels.value);
    } catch (const VocReadError& e) {
      cfg.fail("labels", e.what());
    }
  }
  evaluator_ = VocEvaluator(params_.iou_threshold);
  evaluator_.set_class_names(class_names_);
  started_ = std::chrono::steady_clock::now();
}

Status DetectionEval::process(Context& ctx) {
  const Detections& det = ctx.get(kDetections);
  const Detections& gt = ctx.get(kGroundTruth);
  const std::uint64_t frame = evaluator_.images();
  if (std::string why = check_boxes(gt, "ground truth", frame); !why.empty()) return Status::error(why);
  if (std::string why = check_boxes(det, "detection", frame); !why.empty()) return Status::error(why);
  if (det.image_width > 0 && gt.image_width > 0 &&
      (det.image_width != gt.image_width || det.image_height != gt.image_height))
    return Status::error("image " + std::to_string(frame) + ": the detections are for a " +
                         std::to_string(det.image_width) + "x" + std::to_string(det.image_height) +
                         " image, the ground truth for a " + std::to_string(gt.image_width) + "x" +
                         std::to_string(gt.image_height) + " one");
  if (!class_names_.empty()) {
    for (const Detections* d : {&det, &gt})
      for (const Detection& x : d->items)
        if (x.class_id > static_cast<int>(class_names_.size()))
          return Status::error("image " + std::to_string(frame) + ": class id " + std::to_string(x.class_id) + " (" +
                               x.label + ") is beyond the " + std::to_string(class_names_.size()) +
                               " classes of " + params_.labels.string());
  }
  evaluator_.add_image(det.items, gt.items);
  ground_truth_boxes_ += gt.items.size();
  detections_ += det.items.size();
  any_ = true;
  return Status::ok();
}

std::string DetectionEval::report_markdown(const Evaluation& e) const {
  std::ostringstream o;
  o << "# " << params_.title << "\n\n";
  if (!params_.notes.empty()) o << params_.notes << "\n\n";
  int positives = 0, difficult = 0;
  for (const ClassEvaluation& c : e.classes) {
    positives += c.positives;
    difficult += c.difficult;
  }
  o << "| | |\n|---|---|\n";
  o << "| images | " << e.images << " |\n";
  o << "| ground-truth boxes | " << positives << " (+ " << difficult << " difficult, ignored) |\n";
  o << "| detections | " << detections_ << " |\n";
  o << "| IoU threshold | > " << fixed(params_.iou_threshold, 2) << " |\n";
  o << "| **mAP (all points, VOC2010)** | **" << fixed(e.map_all_points, 4) << "** |\n";
  o << "| **mAP (11-point, VOC2007)** | **" << fixed(e.map_voc07, 4) << "** |\n";
  o << "| classes in the mean | " << e.counted_classes << " |\n\n";
  o << "| id | class | GT | difficult | detections | TP | FP | recall | precision | AP (all points) | AP (VOC07 11-pt) |\n";
  o << "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const ClassEvaluation& c : e.classes) {
    o << "| " << c.class_id << " | " << (c.name.empty() ? "?" : c.name) << " | " << c.positives << " | "
      << c.difficult << " | " << c.detections << " | " << c.true_positives << " | " << c.false_positives << " | ";
    if (c.counted())
      o << fixed(c.recall, 4) << " | " << fixed(c.precision, 4) << " | " << fixed(c.ap_all_points, 4) << " | "
        << fixed(c.ap_voc07, 4) << " |\n";
    else
      o << "– | – | – (no ground truth) | – |\n";
  }
  o << "\nVOC rules: detections in decreasing score; a detection is a true positive when its IoU with the "
       "best-overlapping box of its class is above the threshold and that box was not already taken, a "
       "false positive otherwise; detections on difficult boxes are ignored and difficult boxes are not "
       "counted as positives. AP (all points) is the area under the interpolated precision/recall "
       "curve (VOC2010 onwards); AP (VOC07 11-pt) the mean interpolated precision at recall 0, 0.1, …, 1. "
       "Recall and precision are at the lowest score the detector reported.\n";
  return o.str();
}

std::string DetectionEval::report_csv(const Evaluation& e) {
  std::ostringstream o;
  o << "class_id,class,gt,difficult,detections,tp,fp,ignored,recall,precision,ap_all_points,ap_voc07\n";
  for (const ClassEvaluation& c : e.classes) {
    o << c.class_id << "," << csv_field(c.name) << "," << c.positives << "," << c.difficult << "," << c.detections
      << "," << c.true_positives << "," << c.false_positives << "," << c.ignored << ",";
    if (c.counted())
      o << fixed(c.recall, 6) << "," << fixed(c.precision, 6) << "," << fixed(c.ap_all_points, 6) << ","
        << fixed(c.ap_voc07, 6) << "\n";
    else
      o << ",,,\n";
  }
  o << "0,mAP,,,,,,,,," << fixed(e.map_all_points, 6) << "," << fixed(e.map_voc07, 6) << "\n";
  return o.str();
}

Status DetectionEval::end_of_stream(Context& ctx) {
  if (!any_) return Status::error("no image was evaluated (the inputs ended without a pair)");
  const Evaluation e = evaluator_.evaluate();
  const std::filesystem::path md = folder_ / "report.md";
  const std::filesystem::path csv = folder_ / "per_class.csv";
  if (std::string why = write_file_atomically(md, report_markdown(e)); !why.empty()) return Status::error(why);
  if (std::string why = write_file_atomically(csv, report_csv(e)); !why.empty()) return Status::error(why);
  const double map = params_.metric == "voc07" ? e.map_voc07 : e.map_all_points;
  ctx.log(LogLevel::kInfo, "mAP@" + fixed(params_.iou_threshold, 2) + " over " + std::to_string(e.images) +
                               " images, " + std::to_string(e.counted_classes) + " classes: " +
                               fixed(e.map_all_points, 4) + " (all points), " + fixed(e.map_voc07, 4) +
                               " (VOC07 11-point); report " + md.string());
  if (params_.min_map > 0.0 && map < params_.min_map)
    return Status::error("mAP " + fixed(map, 4) + " (" + params_.metric + ") is below min_map " +
                         fixed(params_.min_map, 4) + "; see " + md.string());
  return Status::ok();
}

}  // namespace pipekit::dataset
