#pragma once

#include <cstdint>
#include <vector>

#include "pipekit/node.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"
#include "pipekit_dataset/augmentation.hpp"

namespace pipekit::dataset {

/// augment: makes the paper's augmented copies of every training sample. With the defaults, nine
/// per input, in this order and with these names: the original "<name>", "<name>_noise",
/// "<name>_blur", then rotated by +10 deg "<name>_r+10", "<name>_r+10_noise", "<name>_r+10_blur", and
/// the same for -10 deg.
///
/// Rotation is about the image centre, counter-clockwise for a positive angle as the image is viewed,
/// same size, black where nothing was. The boxes go with the pixels: with `masks` (from annotate,
/// when the camera gave labels) the masks are rotated with nearest neighbour and each box is the
/// tight box of its rotated pixels; without, the box's rectangle is rotated, cut to the image, and
/// the new box is the bounding box of what is left (exact for a rectangular silhouette, larger for
/// others). A box that keeps less than `min_kept_fraction` of its area (of its pixels, with masks)
/// inside the image or gets narrower or lower than `min_box_px` is dropped. Noise is zero-mean Gaussian, every channel independent, seeded per
/// output by a hash of `seed` and the output's name: the same seed gives the same bytes whatever the
/// order or number of inputs. Blur is a Gaussian kernel.
///
/// Output k of an input stamped t is stamped t + k ns: every packet on the edge has a timestamp of
/// its own (the engine keeps packets of one edge in order either way; unique timestamps keep any
/// later pairing by timestamp unambiguous). Inputs must therefore be at least as many nanoseconds
/// apart as there are outputs per input (a 30 Hz camera: 33 ms).
///
/// Inputs (paired by timestamp):
///   annotated  pipekit/AnnotatedImage  a bgr8 sample and its boxes
///   masks      pipekit/Image           optional: gray16, k + 1 on the pixels of box k (annotate.masks);
///                                      an empty image means "no masks for this sample"
/// Outputs:
///   augmented  pipekit/AnnotatedImage  the variants of every input, in the order above
/// Params:
///   angles_deg         float list  [10, -10] [deg]  rotations besides the original; [] for none
///   noise_sigma        float       8 [grey levels]  noise standard deviation; 0: no noise variants
///   blur_kernel_px     int         5 [px]  odd kernel size; 0: no blur variants
///   blur_sigma_px      float       1.5 [px]  blur standard deviation; 0: from the kernel size
///   seed               int         0       noise seed
///   min_kept_fraction  float       0.3     a rotated box keeping less of its area is dropped
///   min_box_px         float       8 [px]  a rotated box narrower or lower than this is dropped
/// Example:
///   augment:
///     type: augment
///     params: {angles_deg: [10, -10], noise_sigma: 8, blur_kernel_px: 5, seed: 1}
///     inputs: {annotated: annotate.annotated, masks: annotate.masks}
class Augment final : public Node {
 public:
  struct Params {
    std::vector<double> angles_deg = {10.0, -10.0};
    double noise_sigma = 8.0;
    int blur_kernel_px = 5;
    double blur_sigma_px = 1.5;
    std::int64_t seed = 0;
    double min_kept_fraction = 0.3;
    double min_box_px = 8.0;
    void visit(ParamVisitor& v) {
      v.field("angles_deg", angles_deg, "rotations besides the original, counter-clockwise positive").unit("deg");
      v.field("noise_sigma", noise_sigma, "standard deviation of the Gaussian noise; 0: no noise variants")
          .unit("grey levels")
          .range(0, 128);
      v.field("blur_kernel_px", blur_kernel_px, "Gaussian blur kernel size, odd; 0: no blur variants")
          .unit("px")
          .range(0, 99);
      v.field("blur_sigma_px", blur_sigma_px, "Gaussian blur standard deviation; 0: from the kernel size")
          .unit("px")
          .range(0, 50);
      v.field("seed", seed, "seed of the noise");
      v.field("min_kept_fraction", min_kept_fraction,
              "a rotated box that keeps less than this fraction of its area inside the image is dropped")
          .range(0, 1);
      v.field("min_box_px", min_box_px, "a rotated box narrower or lower than this is dropped").unit("px").min(0);
    }
  };
  static constexpr auto kAnnotated = Input<AnnotatedImage>{"annotated", "a bgr8 sample and its boxes"};
  static constexpr auto kMasks =
      Input<Image>{"masks", "gray16: k + 1 on the pixels of box k (annotate.masks); empty: none"}.optional();
  static constexpr auto kAugmented =
      Output<AnnotatedImage>{"augmented", "the original and its rotated, noisy and blurred copies"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Makes rotated, noisy and blurred copies of training samples, boxes included")
        .input(kAnnotated)
        .input(kMasks)
        .output(kAugmented);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

 private:
  Params params_;
  std::vector<Variant> variants_;
};

}  // namespace pipekit::dataset
