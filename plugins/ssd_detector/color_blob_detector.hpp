#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "color_blob_core.hpp"
#include "pipekit/node.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::ssd {

/// color_blob_detector: a classical baseline behind the same ports as ssd_detector. The paper covered
/// its table in light blue to make detection easier; this node takes that literally. It finds the
/// table cover by colour (HSV), takes its outline (convex hull), segments whatever inside the outline
/// is not the cover, splits it into connected components, drops those outside the size range, and
/// names each by its colour statistics: mean and spread of L*a*b* and the box's aspect ratio, scored
/// against per-class Gaussians learned from a labelled dataset (color-blob-stats writes them).
///
/// Limits: objects that touch (in the image) form one blob and one box; objects of similar colours
/// (the two water bottles, the cans) are confused; an object the colour of the cover is not seen; parts
/// of an object beyond the table's outline are cut off. Blobs far from every class (the bin, the arm)
/// are dropped by max_distance.
///
/// Inputs:
///   image       pipekit/Image       bgr8 or rgb8
/// Outputs:
///   detections  pipekit/Detections  as ssd_detector's: class id, label, score, box in image pixels
/// Params:
///   stats           path     models/color_blob/class_stats.yaml  class statistics and the table colour
///   roi             [x,y,w,h] []     part of the image searched [px]; empty: all of it
///   min_area_px     int      400     smallest blob (full-resolution pixels)
///   max_area_px     int      150000  largest blob
///   max_distance    float    4       RMS of the per-feature z-scores to the nearest class above which a
///                                    blob is dropped
///   score_threshold float    0       lowest score (the class's posterior among all classes) kept
///   top_k           int      200     most detections kept; 0: all
///   classes         [string] []      class names to keep; empty: all
/// Example:
///   detector:
///     type: color_blob_detector
///     params: {roi: [0, 300, 1920, 700]}
///     inputs: {image: camera.color}
class ColorBlobDetector final : public Node {
 public:
  struct Params {
    Path stats;
    std::vector<std::int64_t> roi;
    std::int64_t min_area_px = 400;
    std::int64_t max_area_px = 150000;
    double max_distance = 4.0;
    double score_threshold = 0.0;
    std::int64_t top_k = 200;
    std::vector<std::string> classes;
    void visit(ParamVisitor& v) {
      v.field("stats", stats, "class statistics file; default: models/color_blob/class_stats.yaml");
      v.field("roi", roi, "crop [x, y, w, h] of the image searched; empty: the whole image").unit("px");
      v.field("min_area_px", min_area_px, "smallest blob, full-resolution pixels").unit("px").min(1);
      v.field("max_area_px", max_area_px, "largest blob, full-resolution pixels").unit("px").min(1);
      v.field("max_distance", max_distance, "RMS z-score to the nearest class above which a blob is dropped").min(0);
      v.field("score_threshold", score_threshold, "lowest score kept").range(0, 1);
      v.field("top_k", top_k, "most detections kept; 0: all").min(0);
      v.field("classes", classes, "class names to keep; empty: all");
    }
  };
  static constexpr auto kImage = Input<Image>{"image", "colour image (bgr8 or rgb8)"};
  static constexpr auto kDetections = Output<Detections>{"detections", "boxes in the image's pixels"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Colour-blob detector: objects against the table cover, named by colour")
        .input(kImage)
        .output(kDetections);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

 private:
  Params params_;
  blob::StatsFile stats_;
  std::vector<std::uint8_t> keep_;  ///< by index into stats_.classes
  blob::Segmentation seg_;
  cv::Mat rgb_to_bgr_;
  cv::Mat lab_;
  cv::Mat component_;
};

}  // namespace pipekit::ssd
