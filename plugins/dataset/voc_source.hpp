#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "pipekit/node.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"
#include "pipekit_dataset/voc_reader.hpp"

namespace pipekit::dataset {

/// voc_source: plays a Pascal VOC detection dataset split: for each image of
/// <folder>/ImageSets/Main/<split>.txt, in list order, its JPEG (<folder>/JPEGImages/<name>.jpg) and
/// its ground truth (<folder>/Annotations/<name>.xml) as Detections with score 1 and VOC's difficult
/// and truncated flags, both stamped with the same timestamp. The list, the class list and every
/// annotation are read and checked in configure(), so a broken dataset fails before the run starts;
/// an image is decoded when it is sent (and must have the size its annotation states).
///
/// Timestamps: image k (0-based, counted from `first`) is stamped start + k * frame_period_s, where
/// start is the clock when the node starts (0 in a deterministic run). With rate_hz > 0 the node
/// also waits so as to send at that rate; otherwise it sends as fast as downstream accepts.
///
/// Outputs:
///   image         pipekit/Image       bgr8, the dataset's JPEG
///   ground_truth  pipekit/Detections  the annotation's objects: class_id (line of the class list),
///                                     label, box (BoxPx: x1 = xmin - 1, x2 = xmax), difficult, truncated
/// Params:
///   folder          path    required   the dataset root holding Annotations/, JPEGImages/, ImageSets/Main/
///                                      (for make_dataset.yaml's output: datasets/sim_voc/VOCdevkit/VOC2007)
///   split           string  "val"      the list ImageSets/Main/<split>.txt
///   labels          path    ""         class names in id order; "" = <folder>/labels.txt
///   first           int     0          skip this many images of the list
///   max_images      int     0          send at most this many; 0 = to the end of the list
///   frame_period_s  float   0.0333 [s] timestamp step between two images, > 0
///   rate_hz         float   0 [Hz]     pace the images; 0 = as fast as downstream accepts
///   frame_id        string  "kinect_color"  frame_id of the images and ground truth
/// Example:
///   data:
///     type: voc_source
///     params: {folder: ../datasets/sim_voc/VOCdevkit/VOC2007, split: val, max_images: 100}
class VocSource final : public Node {
 public:
  struct Params {
    Path folder;
    std::string split = "val";
    Path labels;
    std::int64_t first = 0;
    std::int64_t max_images = 0;
    double frame_period_s = 1.0 / 30.0;
    double rate_hz = 0.0;
    std::string frame_id = "kinect_color";
    void visit(ParamVisitor& v) {
      v.field("folder", folder, "dataset root with Annotations/, JPEGImages/, ImageSets/Main/").required();
      v.field("split", split, "split list ImageSets/Main/<split>.txt");
      v.field("labels", labels, "class names in id order; empty: <folder>/labels.txt");
      v.field("first", first, "images of the list to skip").min(0);
      v.field("max_images", max_images, "images to send at most; 0 = all").min(0);
      v.field("frame_period_s", frame_period_s, "timestamp step between two images").unit("s");
      v.field("rate_hz", rate_hz, "pace the images; 0 = as fast as downstream accepts").unit("Hz").min(0);
      v.field("frame_id", frame_id, "frame of the images and the ground truth");
    }
  };
  static constexpr auto kImage = Output<Image>{"image", "bgr8, the dataset's image"};
  static constexpr auto kGroundTruth = Output<Detections>{"ground_truth", "the image's annotated boxes, VOC flags"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Plays a Pascal VOC split: images and their ground-truth boxes")
        .output(kImage)
        .output(kGroundTruth);
  }
  void configure(Config& cfg) override;
  Status start(Context& ctx) override;
  Status process(Context& ctx) override;

 private:
  struct Entry {
    std::string name;
    VocImageAnnotation annotation;
  };
  Params params_;
  std::filesystem::path root_;
  std::vector<Entry> entries_;
  std::size_t next_ = 0;
  Timestamp start_;
};

}  // namespace pipekit::dataset
