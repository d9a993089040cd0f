#pragma once

#include <string>

#include "pipekit/node.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"
#include "pipekit_dataset/name_pattern.hpp"

namespace pipekit::dataset {

/// annotate: turns a colour frame and the scene's ground truth into a labelled training sample.
///
/// Every ground-truth object becomes a box (class_id, label, score 1) unless it is too hidden or too
/// small to be learnt from: objects whose visible fraction is below `min_visible_fraction`, or whose
/// box is narrower or lower than `min_box_px`, are left out of the labels. Objects kept with a visible
/// fraction below `difficult_visible_fraction` are marked Detection::difficult, which voc_writer writes
/// as VOC's <difficult>1</difficult> (evaluation ignores them, as VOC's does). <truncated> is decided by
/// voc_writer from the box: a box that reaches the image border is truncated.
///
/// With `labels` connected (the camera's per-pixel object ids), each box is the tight box of the
/// object's pixels there, an object with no pixel is left out, and `masks` carries the kept objects'
/// pixels for augment, which can then rotate the silhouettes instead of the boxes.
///
/// Inputs (paired by timestamp):
///   image         pipekit/Image        bgr8 colour frame
///   ground_truth  pipekit/GroundTruth  the objects of that frame (box in the colour image, visibility)
///   labels        pipekit/Image        optional: gray16, the object id of each colour pixel, 0 = none;
///                                      an empty image means "no labels for this frame"
/// Outputs:
///   annotated     pipekit/AnnotatedImage  the frame, its name and its boxes
///   masks         pipekit/Image        gray16: k + 1 where box k's object is, 0 elsewhere; an empty
///                                      image when `labels` is not connected
/// Params:
///   min_visible_fraction        float   0.25   objects less visible than this are not labelled, 0..1
///   difficult_visible_fraction  float   0.5    kept objects less visible than this are "difficult"
///   min_box_px                  float   8 [px] objects with a narrower or lower box are not labelled
///   name_pattern                string  "{frame:06}"  the sample's name: {frame} (ground truth frame
///                                       number), {seq} (image sequence), optional width {frame:06}
/// Example:
///   annotate:
///     type: annotate
///     params: {min_visible_fraction: 0.3, name_pattern: "cell_{frame:06}"}
///     inputs: {image: camera.color, ground_truth: camera.ground_truth, labels: camera.labels}
class Annotate final : public Node {
 public:
  struct Params {
    double min_visible_fraction = 0.25;
    double difficult_visible_fraction = 0.5;
    double min_box_px = 8.0;
    std::string name_pattern = "{frame:06}";
    void visit(ParamVisitor& v) {
      v.field("min_visible_fraction", min_visible_fraction,
              "objects whose visible fraction is below this are left out of the labels")
          .range(0, 1);
      v.field("difficult_visible_fraction", difficult_visible_fraction,
              "kept objects whose visible fraction is below this are marked difficult")
          .range(0, 1);
      v.field("min_box_px", min_box_px, "objects whose box is narrower or lower than this are left out")
          .unit("px")
          .min(0);
      v.field("name_pattern", name_pattern,
              "sample name: text with {frame} (ground-truth frame number) or {seq} (image sequence number), "
              "optionally zero-padded as {frame:06}");
    }
  };
  static constexpr auto kImage = Input<Image>{"image", "bgr8 colour frame"};
  static constexpr auto kGroundTruth = Input<GroundTruth>{"ground_truth", "the objects of that frame"};
  static constexpr auto kLabels =
      Input<Image>{"labels", "gray16 object id of every colour pixel, 0 = none"}.optional();
  static constexpr auto kAnnotated = Output<AnnotatedImage>{"annotated", "the frame with its name and boxes"};
  static constexpr auto kMasks =
      Output<Image>{"masks", "gray16: k + 1 on the pixels of box k, 0 elsewhere; empty without labels"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Labels colour frames with the ground-truth boxes of their objects")
        .input(kImage)
        .input(kGroundTruth)
        .input(kLabels)
        .output(kAnnotated)
        .output(kMasks);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

 private:
  Params params_;
  NamePattern pattern_;
};

}  // namespace pipekit::dataset
