#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "pipekit/node.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"
#include "ssd_core.hpp"

namespace pipekit::ssd {

/// ssd_detector: an SSD object detector run with OpenCV's DNN module. Takes the models users bring:
/// Caffe (.prototxt + .caffemodel, e.g. MobileNet-SSD), the TensorFlow Object Detection API (.pb +
/// .pbtxt) and ONNX. Two output layouts, found from the model's output shapes (or forced with
/// output_layout): a DetectionOutput tensor [1, 1, N, 7] (image id, label, score, x1, y1, x2, y2,
/// normalised), or raw SSD heads `loc` [1, P, 4] and `conf` [1, P, C + 1], decoded here against the
/// priors given by `priors` with `variances` and filtered with per-class NMS.
///
/// Pre-processing (the model contract, docs/detector.md): crop to roi → resize to input_size with
/// INTER_AREA → BGR→RGB if swap_rb → (pixel − mean[c]) · scale → NCHW float. Boxes come back in
/// colour-image pixels through the same crop and resize, clipped to the image.
///
/// The model is loaded once in configure() and run once on a blank input there, which checks its
/// output shapes against the layout, the priors and the labels, and makes the first frame as fast as
/// the others.
///
/// Inputs:
///   image       pipekit/Image       bgr8, rgb8, bgra8 (alpha ignored) or gray8 (as three equal channels)
/// Outputs:
///   detections  pipekit/Detections  class id (1-based), label, score, box in image pixels; the image's
///                                   timestamp, frame_id and size
/// Params (any of them may come from model_config; those set in the pipeline override the file's):
///   model_config     path      ""       a detector.yaml holding these parameters for one model;
///                                       paths in it are relative to it
///   model            path      required .onnx, .caffemodel or .pb
///   config           path      ""       .prototxt (Caffe, required) or .pbtxt (TensorFlow)
///   format           string    auto     auto (from the extension) | onnx | caffe | tensorflow
///   labels           path      ""       one class name per line, line i = class id i
///   input_size       [W, H]    required network input [px]
///   mean             [3]       [0,0,0]  subtracted per channel, in the network's channel order
///   scale            float     1        multiplies (pixel − mean)
///   swap_rb          bool      false    feed RGB instead of BGR
///   roi              [x,y,w,h] []       crop of the image the network sees [px]; empty: all of it
///   output_layout    string    auto     auto | detection_output | raw_heads
///   priors           map       —        raw heads: steps, feature_maps, min_sizes, max_sizes,
///                                       aspect_ratios, clip, flip (docs/detector.md)
///   variances        [2]       [0.1, 0.2]
///   score_threshold  float     0.5
///   nms_threshold    float     0.45     IoU above this suppresses (raw heads)
///   top_k            int       200      most detections kept per image; 0: all
///   candidates_per_class int   0        raw heads: best candidates per class entering NMS; 0: all
///   cross_class_nms_threshold float 1   then a box overlapping a better one of any class by
///                                       more is dropped; 1: off
///   classes          [string]  []       class names (or ids) to keep; empty: all
///   backend          string    default  default | opencv | openvino | halide | vulkan | cuda | webnn | timvx
///   target           string    cpu      cpu | opencl | opencl_fp16 | myriad | vulkan | fpga | cuda |
///                                       cuda_fp16 | hddl | npu
/// Example:
///   detector:
///     type: ssd_detector
///     params: {model_config: ../models/tabletop20_ssd/detector.yaml, score_threshold: 0.6}
///     inputs: {image: camera.color}
class SsdDetector final : public Node {
 public:
  struct Params {
    Path model_config;
    Path model;
    Path config;
    std::string format = "auto";
    Path labels;
    std::vector<std::int64_t> input_size;
    std::vector<double> mean{0.0, 0.0, 0.0};
    double scale = 1.0;
    bool swap_rb = false;
    std::vector<std::int64_t> roi;
    std::string output_layout = "auto";
    Value priors;
    std::vector<double> variances{0.1, 0.2};
    double score_threshold = 0.5;
    double nms_threshold = 0.45;
    double cross_class_nms_threshold = 1.0;
    std::int64_t top_k = 200;
    std::int64_t candidates_per_class = 0;
    std::vector<std::string> classes;
    std::string backend = "default";
    std::string target = "cpu";
    void visit(ParamVisitor& v) {
      v.field("model_config", model_config, "detector.yaml with this model's parameters; pipeline values override it");
      v.field("model", model, "model weights: .onnx, .caffemodel or .pb (required here or in model_config)");
      v.field("config", config, "network description: .prototxt (Caffe) or .pbtxt (TensorFlow)");
      v.field("format", format, "model format; auto: from the file extension")
          .choices({"auto", "onnx", "caffe", "tensorflow"});
      v.field("labels", labels, "class names, one per line; line i is class id i");
      v.field("input_size", input_size, "network input [W, H] (required here or in model_config)").unit("px");
      v.field("mean", mean, "subtracted per channel, in the network's channel order");
      v.field("scale", scale, "multiplies (pixel - mean)");
      v.field("swap_rb", swap_rb, "feed the network RGB instead of BGR");
      v.field("roi", roi, "crop [x, y, w, h] of the image the network sees; empty: the whole image").unit("px");
      v.field("output_layout", output_layout, "how to read the outputs; auto: from their shapes")
          .choices({"auto", "detection_output", "raw_heads"});
      v.field("priors", priors, "prior boxes of a raw-heads model: steps, feature_maps, min_sizes, max_sizes, "
                                "aspect_ratios, clip, flip");
      v.field("variances", variances, "box-offset variances [v0 (centre), v1 (size)] of a raw-heads model");
      v.field("score_threshold", score_threshold, "lowest score kept").range(0, 1);
      v.field("nms_threshold", nms_threshold, "IoU above which a lower-scored box of a class is suppressed")
          .range(0, 1);
      v.field("cross_class_nms_threshold", cross_class_nms_threshold,
              "after the per-class NMS, IoU above which a lower-scored box of any class is dropped; 1: off")
          .range(0, 1);
      v.field("top_k", top_k, "most detections kept per image; 0: all").min(0);
      v.field("candidates_per_class", candidates_per_class, "best candidates per class entering NMS; 0: all")
          .min(0);
      v.field("classes", classes, "class names (or ids) to keep; empty: all");
      v.field("backend", backend, "OpenCV DNN backend")
          .choices({"default", "opencv", "openvino", "halide", "vulkan", "cuda", "webnn", "timvx"});
      v.field("target", target, "OpenCV DNN target device")
          .choices({"cpu", "opencl", "opencl_fp16", "myriad", "vulkan", "fpga", "cuda", "cuda_fp16", "hddl", "npu"});
    }
  };
  static constexpr auto kImage = Input<Image>{"image", "colour image (bgr8, rgb8, bgra8 or gray8)"};
  static constexpr auto kDetections = Output<Detections>{"detections", "boxes in the image's pixels"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("SSD detector on OpenCV DNN (Caffe, TensorFlow, ONNX models)")
        .input(kImage)
        .output(kDetections);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

  enum class Layout { kDetectionOutput, kRawHeads };

  /// After configure(): the priors a raw-heads model is decoded against, checked against its outputs
  /// (empty for a DetectionOutput model). For benchmarks that decode the same outputs themselves.
  [[nodiscard]] const std::vector<Prior>& priors() const { return priors_; }
  /// After configure(): the parameters in force, model_config's merged with the pipeline's and the
  /// paths resolved. For benchmarks that run the same model outside the node.
  [[nodiscard]] const Params& params() const { return params_; }

 private:
  /// Fills blob_ from the roi of `image`; "" or why the image cannot be used.
  std::string preprocess(const Image& image, const RoiPx& roi);
  void collect_detection_output(const cv::Mat& out, std::vector<Candidate>& cands) const;

  Params params_;
  int width_ = 0;   ///< network input [px]
  int height_ = 0;
  std::vector<std::string> labels_;
  Layout layout_ = Layout::kRawHeads;
  std::vector<Prior> priors_;
  int num_classes_with_bg_ = 0;  ///< 0: unknown (a DetectionOutput model whose class count could not be read)
  ClassMask keep_;
  float mean_[3] = {0, 0, 0};
  cv::dnn::Net net_;
  std::vector<std::string> out_names_;
  int loc_index_ = 0;   ///< raw heads: which of outs_ is loc
  int conf_index_ = 1;
  // Reused from frame to frame.
  cv::Mat resized_;
  cv::Mat blob_;
  std::vector<cv::Mat> outs_;
  std::vector<Candidate> cands_;
};

}  // namespace pipekit::ssd
