#include "ssd_core.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace pipekit::ssd {

namespace {
std::string head_name(std::size_t k) { return "head " + std::to_string(k); }
}  // namespace

std::string check_priors(const PriorConfig& c) {
  const std::size_t n = c.steps.size();
  if (n == 0) return "priors: steps is empty (one step per output head)";
  if (c.feature_maps.size() != n)
    return "priors: feature_maps has " + std::to_string(c.feature_maps.size()) + " entries, steps has " +
           std::to_string(n) + " (one per head)";
  if (c.min_sizes.size() != n)
    return "priors: min_sizes has " + std::to_string(c.min_sizes.size()) + " entries, steps has " + std::to_string(n);
  if (!c.max_sizes.empty() && c.max_sizes.size() != n)
    return "priors: max_sizes has " + std::to_string(c.max_sizes.size()) + " entries, steps has " + std::to_string(n);
  if (!c.aspect_ratios.empty() && c.aspect_ratios.size() != n)
    return "priors: aspect_ratios has " + std::to_string(c.aspect_ratios.size()) + " entries, steps has " +
           std::to_string(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (!(c.steps[k] > 0)) return "priors: " + head_name(k) + ": step must be > 0";
    if (c.feature_maps[k][0] < 1 || c.feature_maps[k][1] < 1)
      return "priors: " + head_name(k) + ": feature map [w, h] must be at least [1, 1]";
    if (c.min_sizes[k].empty()) return "priors: " + head_name(k) + ": min_sizes is empty";
    for (double s : c.min_sizes[k])
      if (!(s > 0)) return "priors: " + head_name(k) + ": min sizes must be > 0";
    if (!c.max_sizes.empty()) {
      if (c.max_sizes[k].size() != c.min_sizes[k].size())
        return "priors: " + head_name(k) + ": max_sizes has " + std::to_string(c.max_sizes[k].size()) +
               " sizes, min_sizes " + std::to_string(c.min_sizes[k].size()) + " (they pair up)";
      for (double s : c.max_sizes[k])
        if (!(s > 0)) return "priors: " + head_name(k) + ": max sizes must be > 0";
    }
    if (!c.aspect_ratios.empty())
      for (double ar : c.aspect_ratios[k])
        if (!(ar > 0)) return "priors: " + head_name(k) + ": aspect ratios must be > 0";
  }
  return {};
}

int priors_per_cell(const PriorConfig& c, std::size_t k) {
  const int per_size = 1 + (c.max_sizes.empty() ? 0 : 1) +
                       (c.flip ? 2 : 1) * (c.aspect_ratios.empty() ? 0 : static_cast<int>(c.aspect_ratios[k].size()));
  return static_cast<int>(c.min_sizes[k].size()) * per_size;
}

std::vector<Prior> make_priors(const PriorConfig& c, int width, int height) {
  if (const std::string why = check_priors(c); !why.empty()) throw std::invalid_argument(why);
  if (width < 1 || height < 1) throw std::invalid_argument("priors: the input size must be at least 1 x 1");
  const double W = width;
  const double H = height;
  std::size_t total = 0;
  for (std::size_t k = 0; k < c.steps.size(); ++k)
    total += static_cast<std::size_t>(c.feature_maps[k][0]) * static_cast<std::size_t>(c.feature_maps[k][1]) *
             static_cast<std::size_t>(priors_per_cell(c, k));
  std::vector<Prior> out;
  out.reserve(total);
  const auto add = [&](double cx, double cy, double w, double h) {
    if (c.clip) {
      cx = std::clamp(cx, 0.0, 1.0);
      cy = std::clamp(cy, 0.0, 1.0);
      w = std::clamp(w, 0.0, 1.0);
      h = std::clamp(h, 0.0, 1.0);
    }
    out.push_back({static_cast<float>(cx), static_cast<float>(cy), static_cast<float>(w), static_cast<float>(h)});
  };
  for (std::size_t k = 0; k < c.steps.size(); ++k) {
    const int fw = c.feature_maps[k][0];
    const int fh = c.feature_maps[k][1];
    const double step = c.steps[k];
    for (int y = 0; y < fh; ++y) {
      for (int x = 0; x < fw; ++x) {
        const double cx = (x + 0.5) * step / W;
        const double cy = (y + 0.5) * step / H;
        for (std::size_t i = 0; i < c.min_sizes[k].size(); ++i) {
          const double s = c.min_sizes[k][i];
          add(cx, cy, s / W, s / H);
          if (!c.max_sizes.empty()) {
            const double sm = std::sqrt(s * c.max_sizes[k][i]);
            add(cx, cy, sm / W, sm / H);
          }
          if (!c.aspect_ratios.empty()) {
            for (double ar : c.aspect_ratios[k]) {
              const double r = std::sqrt(ar);
              add(cx, cy, s * r / W, s / r / H);
              if (c.flip) add(cx, cy, s / r / W, s * r / H);
            }
          }
        }
      }
    }
  }
  return out;
}

Candidate decode_box(const Prior& p, const float* d, float v0, float v1) {
  const float cx = p.cx + d[0] * v0 * p.w;
  const float cy = p.cy + d[1] * v0 * p.h;
  const float w = p.w * std::exp(d[2] * v1);
  const float h = p.h * std::exp(d[3] * v1);
  Candidate c;
  c.x1 = cx - 0.5F * w;
  c.y1 = cy - 0.5F * h;
  c.x2 = cx + 0.5F * w;
  c.y2 = cy + 0.5F * h;
  return c;
}

void decode_raw_heads(const float* loc, const float* conf, int num_priors, int num_classes_with_bg,
                      const std::vector<Prior>& priors, float v0, float v1, float score_threshold,
                      const ClassMask& keep, std::vector<Candidate>& out) {
  const int C1 = num_classes_with_bg;
  const bool all = keep.empty();
  for (int p = 0; p < num_priors; ++p) {
    const float* row = conf + static_cast<std::ptrdiff_t>(p) * C1;
    bool decoded = false;
    Candidate box;
    for (int c = 1; c < C1; ++c) {
      if (row[c] < score_threshold) continue;
      if (!all && (static_cast<std::size_t>(c) >= keep.size() || keep[static_cast<std::size_t>(c)] == 0)) continue;
      if (!decoded) {
        box = decode_box(priors[static_cast<std::size_t>(p)], loc + static_cast<std::ptrdiff_t>(p) * 4, v0, v1);
        decoded = true;
      }
      box.class_id = c;
      box.score = row[c];
      out.push_back(box);
    }
  }
}

float iou(const Candidate& a, const Candidate& b) {
  const float aw = a.x2 - a.x1;
  const float ah = a.y2 - a.y1;
  const float bw = b.x2 - b.x1;
  const float bh = b.y2 - b.y1;
  if (aw <= 0 || ah <= 0 || bw <= 0 || bh <= 0) return 0.0F;
  const float iw = std::min(a.x2, b.x2) - std::max(a.x1, b.x1);
  const float ih = std::min(a.y2, b.y2) - std::max(a.y1, b.y1);
  if (iw <= 0 || ih <= 0) return 0.0F;
  const float inter = iw * ih;
  return inter / (aw * ah + bw * bh - inter);
}

std::vector<Candidate> nms_per_class(std::vector<Candidate>& cands, float nms_threshold, int top_k,
                                     int per_class_limit) {
  // Class ascending, then score descending; stable so equal scores keep their input order.
  std::stable_sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) {
    if (a.class_id != b.class_id) return a.class_id < b.class_id;
    return a.score > b.score;
  });
  std::vector<Candidate> kept;
  std::size_t begin = 0;
  while (begin < cands.size()) {
    std::size_t end = begin;
    while (end < cands.size() && cands[end].class_id == cands[begin].class_id) ++end;
    std::size_t stop = end;
    if (per_class_limit > 0) stop = std::min(end, begin + static_cast<std::size_t>(per_class_limit));
    const std::size_t first_kept = kept.size();
    for (std::size_t i = begin; i < stop; ++i) {
      bool suppressed = false;
      for (std::size_t j = first_kept; j < kept.size(); ++j) {
        if (iou(cands[i], kept[j]) > nms_threshold) {
          suppressed = true;
          break;
        }
      }
      if (!suppressed) kept.push_back(cands[i]);
    }
    begin = end;
  }
  std::stable_sort(kept.begin(), kept.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  if (top_k > 0 && kept.size() > static_cast<std::size_t>(top_k)) kept.resize(static_cast<std::size_t>(top_k));
  return kept;
}

void suppress_across_classes(std::vector<Candidate>& dets, float threshold) {
  if (threshold >= 1.0F) return;
  std::size_t n = 0;  // dets[0, n) are kept
  for (std::size_t i = 0; i < dets.size(); ++i) {
    bool suppressed = false;
    for (std::size_t j = 0; j < n && !suppressed; ++j) suppressed = iou(dets[i], dets[j]) > threshold;
    if (!suppressed) dets[n++] = dets[i];
  }
  dets.resize(n);
}

BoxImg to_image(const Candidate& c, const RoiPx& roi) {
  const auto fx = static_cast<float>(roi.w);
  const auto fy = static_cast<float>(roi.h);
  return {static_cast<float>(roi.x) + c.x1 * fx, static_cast<float>(roi.y) + c.y1 * fy,
          static_cast<float>(roi.x) + c.x2 * fx, static_cast<float>(roi.y) + c.y2 * fy};
}

}  // namespace pipekit::ssd
