#include "pipekit_dataset/voc_eval.hpp"

#include <algorithm>
#include <numeric>

namespace pipekit::dataset {

double box_iou(const BoxPx& a, const BoxPx& b) {
  const double aw = a.x2 - a.x1, ah = a.y2 - a.y1, bw = b.x2 - b.x1, bh = b.y2 - b.y1;
  if (!(aw > 0 && ah > 0 && bw > 0 && bh > 0)) return 0.0;
  const double iw = std::min<double>(a.x2, b.x2) - std::max<double>(a.x1, b.x1);
  const double ih = std::min<double>(a.y2, b.y2) - std::max<double>(a.y1, b.y1);
  if (iw <= 0 || ih <= 0) return 0.0;
  const double inter = iw * ih;
  return inter / (aw * ah + bw * bh - inter);
}

double ap_voc07(const std::vector<double>& recall, const std::vector<double>& precision) {
  double ap = 0.0;
  for (int i = 0; i <= 10; ++i) {
    const double t = i / 10.0;
    double p = 0.0;
    for (std::size_t k = 0; k < recall.size(); ++k)
      if (recall[k] >= t - 1e-12) p = std::max(p, precision[k]);
    ap += p / 11.0;
  }
  return ap;
}

double ap_all_points(const std::vector<double>& recall, const std::vector<double>& precision) {
  std::vector<double> r{0.0};
  std::vector<double> p{0.0};
  r.insert(r.end(), recall.begin(), recall.end());
  p.insert(p.end(), precision.begin(), precision.end());
  r.push_back(1.0);
  p.push_back(0.0);
  for (std::size_t i = p.size() - 1; i > 0; --i) p[i - 1] = std::max(p[i - 1], p[i]);
  double ap = 0.0;
  for (std::size_t i = 1; i < r.size(); ++i)
    if (r[i] != r[i - 1]) ap += (r[i] - r[i - 1]) * p[i];
  return ap;
}

void VocEvaluator::set_class_names(const std::vector<std::string>& names_by_id) {
  for (std::size_t i = 0; i < names_by_id.size(); ++i) per_class(static_cast<int>(i + 1), names_by_id[i]);
}

VocEvaluator::PerClass& VocEvaluator::per_class(int id, const std::string& label) {
  PerClass& c = classes_[id];
  if (c.name.empty()) c.name = label;
  return c;
}

void VocEvaluator::add_image(const std::vector<Detection>& detections, const std::vector<Detection>& ground_truth) {
  ++images_;
  std::map<int, std::vector<std::size_t>> gt_by_class;
  for (std::size_t g = 0; g < ground_truth.size(); ++g) {
    const Detection& t = ground_truth[g];
    PerClass& c = per_class(t.class_id, t.label);
    (t.difficult ? c.difficult : c.positives) += 1;
    gt_by_class[t.class_id].push_back(g);
  }
  std::vector<std::size_t> order(detections.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return detections[a].score > detections[b].score; });
  std::vector<bool> taken(ground_truth.size(), false);
  for (const std::size_t i : order) {
    const Detection& d = detections[i];
    PerClass& c = per_class(d.class_id, d.label);
    ++c.detections;
    double best = -1.0;
    std::size_t best_g = 0;
    if (const auto it = gt_by_class.find(d.class_id); it != gt_by_class.end()) {
      for (const std::size_t g : it->second) {
        const double o = box_iou(d.box, ground_truth[g].box);
        if (o > best) {
          best = o;
          best_g = g;
        }
      }
    }
    if (best > iou_threshold_) {
      if (ground_truth[best_g].difficult) {
        ++c.ignored;
        continue;
      }
      if (!taken[best_g]) {
        taken[best_g] = true;
        c.ranked.push_back({d.score, 1});
      } else {
        c.ranked.push_back({d.score, 0});
      }
    } else {
      c.ranked.push_back({d.score, 0});
    }
  }
}

Evaluation VocEvaluator::evaluate() const {
  Evaluation e;
  e.images = images_;
  double sum07 = 0.0, sum_all = 0.0;
  for (const auto& [id, c] : classes_) {
    ClassEvaluation r;
    r.class_id = id;
    r.name = c.name;
    r.positives = c.positives;
    r.difficult = c.difficult;
    r.detections = c.detections;
    r.ignored = c.ignored;
    std::vector<Ranked> ranked = c.ranked;
    std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) { return a.score > b.score; });
    std::vector<double> rec, prec;
    int tp = 0, fp = 0;
    for (const Ranked& k : ranked) {
      (k.outcome == 1 ? tp : fp) += 1;
      if (c.positives > 0) {
        rec.push_back(static_cast<double>(tp) / c.positives);
        prec.push_back(static_cast<double>(tp) / (tp + fp));
      }
    }
    r.true_positives = tp;
    r.false_positives = fp;
    if (c.positives > 0) {
      r.recall = static_cast<double>(tp) / c.positives;
      r.precision = tp + fp > 0 ? static_cast<double>(tp) / (tp + fp) : 0.0;
      r.ap_voc07 = ap_voc07(rec, prec);
      r.ap_all_points = ap_all_points(rec, prec);
      sum07 += r.ap_voc07;
      sum_all += r.ap_all_points;
      ++e.counted_classes;
    }
    e.classes.push_back(std::move(r));
  }
  if (e.counted_classes > 0) {
    e.map_voc07 = sum07 / e.counted_classes;
    e.map_all_points = sum_all / e.counted_classes;
  }
  return e;
}

}  // namespace pipekit::dataset
