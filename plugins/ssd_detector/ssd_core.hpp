#pragma once
// The SSD maths shared by the ssd_detector node, its tests and its benchmark: prior boxes, decoding of
// raw SSD heads, per-class non-maximum suppression, and the mapping of boxes from the network input
// back to colour-image pixels. Nothing here depends on OpenCV's DNN module.
//
// The rules are those of the model contract in docs/detector.md, which the trainer (tools/ssd)
// implements too.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pipekit::ssd {

/// The prior-box layout of a model: one entry per output head, in output order.
struct PriorConfig {
  std::vector<double> steps;                       ///< network-input px per feature-map cell
  std::vector<std::array<int, 2>> feature_maps;    ///< [w, h] cells
  std::vector<std::vector<double>> min_sizes;      ///< px of the network input
  std::vector<std::vector<double>> max_sizes;      ///< empty, or one list per head (same lengths as min_sizes)
  std::vector<std::vector<double>> aspect_ratios;  ///< per head, width / height; each ar adds a prior
  bool clip = false;                               ///< clip the priors to [0, 1]
  bool flip = true;                                ///< each ar also adds its transpose (1 / ar), as Caffe's PriorBox
};

/// A prior (or a decoded box) as centre and size, normalised to the network input's width and height.
struct Prior {
  float cx = 0.0F;
  float cy = 0.0F;
  float w = 0.0F;
  float h = 0.0F;
};

/// Why `c` cannot give priors ("" when it can): list lengths that disagree, sizes not positive ...
[[nodiscard]] std::string check_priors(const PriorConfig& c);

/// Priors per feature-map cell of head k.
[[nodiscard]] int priors_per_cell(const PriorConfig& c, std::size_t k);

/// The priors of a network whose input is `width` x `height` px, in the contract's order: head, row,
/// column, min size (square, then the max-size square, then the aspect-ratio pairs). Throws
/// std::invalid_argument with check_priors()'s text on a bad config.
[[nodiscard]] std::vector<Prior> make_priors(const PriorConfig& c, int width, int height);

/// A detection in normalised network-input coordinates (corners, 0 ... 1 inside the input).
struct Candidate {
  int class_id = 0;  ///< 1 ... C
  float score = 0.0F;
  float x1 = 0.0F;
  float y1 = 0.0F;
  float x2 = 0.0F;
  float y2 = 0.0F;
};

/// Decodes one set of offsets (dcx, dcy, dw, dh) against a prior with variances [v0, v1].
[[nodiscard]] Candidate decode_box(const Prior& p, const float* offsets, float v0, float v1);

/// Which classes to keep: keep[c] for c = 0 ... C (index 0, background, is ignored). Empty: all.
using ClassMask = std::vector<std::uint8_t>;

/// Decodes raw heads: `loc` is P x 4 offsets, `conf` P x (C + 1) probabilities (row-major, index 0 =
/// background). Appends to `out` every (prior, class >= 1) with score >= score_threshold whose class
/// `keep` lets through; boxes are decoded only for priors that have such a class.
void decode_raw_heads(const float* loc, const float* conf, int num_priors, int num_classes_with_bg,
                      const std::vector<Prior>& priors, float v0, float v1, float score_threshold,
                      const ClassMask& keep, std::vector<Candidate>& out);

/// Intersection over union of two boxes given by corners; 0 when either is empty.
[[nodiscard]] float iou(const Candidate& a, const Candidate& b);

/// Greedy NMS per class: within each class, in descending score, a candidate whose IoU with a kept
/// one of the same class is > nms_threshold is dropped. Candidates of different classes never suppress
/// each other. Then the top_k best overall are kept (top_k <= 0: all), sorted by descending score
/// (ties: lower class id, then input order). `per_class_limit` > 0 keeps only that many best
/// candidates of each class before the NMS (0: no limit). `candidates` is reordered.
[[nodiscard]] std::vector<Candidate> nms_per_class(std::vector<Candidate>& candidates, float nms_threshold,
                                                   int top_k, int per_class_limit = 0);

/// Greedy suppression across classes, after the per-class NMS: in descending score, a detection whose
/// IoU with an already kept one of any class is > `threshold` is dropped (threshold >= 1: none is).
/// It removes a second class's label on one object; it also drops one of two different objects
/// overlapping that much in the image. `detections` must be sorted by descending score (as
/// nms_per_class returns them); the order is kept.
void suppress_across_classes(std::vector<Candidate>& detections, float threshold);

/// Where the network's input came from: the crop of the colour image that was resized to it.
struct RoiPx {
  int x = 0;
  int y = 0;
  int w = 0;
  int h = 0;
};

/// A normalised network-input coordinate pair mapped into colour-image pixels:
/// x_img = roi.x + x_n * roi.w (the same as roi.x + x_net * roi.w / W with x_net = x_n * W).
struct BoxImg {
  float x1, y1, x2, y2;
};
[[nodiscard]] BoxImg to_image(const Candidate& c, const RoiPx& roi);

}  // namespace pipekit::ssd
