#pragma once
// The image operations of the `augment` node, as plain functions on OpenCV matrices: rotation about
// the image centre (colour: bilinear; label masks: nearest neighbour), boxes carried through the
// rotation, seeded Gaussian noise and Gaussian blur.
//
// Pixel convention: a BoxPx covers the pixels x1 <= x < x2, y1 <= y < y2 (pipekit/types/vision.hpp),
// so pixel (i, j) is the unit square [i, i+1) x [j, j+1) and its centre is at (i + 0.5, j + 0.5).
// OpenCV's warps put pixel centres at integer coordinates; the functions here convert between the two.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "pipekit/types/vision.hpp"

namespace pipekit::dataset {

/// One of the images made from an original: rotated by angle_deg (0: not rotated), then plain, with
/// noise or blurred. `suffix` is appended to the original's name ("", "_noise", "_r+10_blur" ...).
struct Variant {
  enum class Effect : std::uint8_t { kPlain, kNoise, kBlur };
  double angle_deg = 0.0;
  Effect effect = Effect::kPlain;
  std::string suffix;
};

/// The variants, in emission order: the unrotated original, then each angle in the order given; for
/// each, plain, then noise (if `noise`), then blur (if `blur`). With angles {10, -10} and both effects
/// that is the paper's nine: "", "_noise", "_blur", "_r+10", "_r+10_noise", "_r+10_blur", "_r-10", ...
[[nodiscard]] std::vector<Variant> make_variants(const std::vector<double>& angles_deg, bool noise, bool blur);

/// "+10", "-10", "+7.5": the angle as it appears in names (shortest form, always signed).
[[nodiscard]] std::string angle_tag(double angle_deg);

/// The 2x3 affine map (OpenCV pixel-centre coordinates) that rotates an image of this size about its
/// centre by angle_deg, counter-clockwise as the image is viewed (OpenCV's getRotationMatrix2D
/// convention), without scaling. The output has the same size; what comes from outside is black.
[[nodiscard]] cv::Matx23d rotation_about_centre(int width, int height, double angle_deg);

/// Warps an 8-bit image with `M`: bilinear, black outside. `dst` is written in place when it already
/// has the size and type of `src` (an image the caller allocated), else allocated.
void rotate_image(const cv::Mat& src, const cv::Matx23d& M, cv::Mat& dst);

/// Warps a CV_16UC1 label image with `M`: nearest neighbour (labels must not be blended), 0 outside.
[[nodiscard]] cv::Mat rotate_labels(const cv::Mat& labels, const cv::Matx23d& M);

/// A box rotated with `M`: the axis-aligned box around its four rotated corners (exact for a
/// rectangular silhouette), before clipping.
[[nodiscard]] BoxPx rotate_box(const BoxPx& box, const cv::Matx23d& M);

/// A box rotated with `M` and cut to a width x height image: the rotated rectangle is clipped to the
/// image (so a corner that leaves the image does not widen the box), `box` is the bounding box of
/// what is left and `kept_fraction` the area left inside over the whole rotated area. nullopt when
/// nothing is left.
struct ClippedBox {
  BoxPx box;
  double kept_fraction = 0.0;
};
[[nodiscard]] std::optional<ClippedBox> rotate_and_clip_box(const BoxPx& box, const cv::Matx23d& M, int width,
                                                            int height);

/// `box` clipped to a width x height image; nullopt when nothing of it is left inside.
[[nodiscard]] std::optional<BoxPx> clip_box(const BoxPx& box, int width, int height);

[[nodiscard]] inline double box_area(const BoxPx& b) {
  return b.x2 > b.x1 && b.y2 > b.y1 ? static_cast<double>(b.x2 - b.x1) * static_cast<double>(b.y2 - b.y1) : 0.0;
}

/// The tight boxes and pixel counts of mask values 1 ... count in a CV_16UC1 image (value k labels
/// box k - 1; 0 is no box). A value with no pixel gets an empty box and a count of 0. Returns false
/// (and sets `bad_value`) when the image holds a value above `count`.
struct MaskBoxes {
  std::vector<BoxPx> boxes;
  std::vector<std::int64_t> pixels;
};
[[nodiscard]] bool boxes_from_mask(const cv::Mat& mask, std::size_t count, MaskBoxes& out, int& bad_value);

/// `src` plus zero-mean Gaussian noise of standard deviation sigma (grey levels, every channel drawn
/// independently), saturated to 0 ... 255, into `dst` (as for rotate_image). The same seed gives the
/// same bytes on every machine (OpenCV's cv::RNG, whose algorithm is fixed).
void add_gaussian_noise(const cv::Mat& src, double sigma, std::uint64_t seed, cv::Mat& dst);

/// Gaussian blur of `src` into `dst` (as for rotate_image) with an odd kernel_px x kernel_px kernel;
/// sigma_px 0 derives sigma from the kernel as OpenCV does (0.3 * ((k - 1) * 0.5 - 1) + 0.8). Borders
/// are reflected.
void gaussian_blur(const cv::Mat& src, int kernel_px, double sigma_px, cv::Mat& dst);

/// The noise seed of one output image: a hash of the node's seed and the image's name, so that an
/// image's noise depends neither on the order images arrive in nor on what else is in the run.
[[nodiscard]] std::uint64_t seed_for(std::uint64_t seed, std::string_view name);

/// 64-bit FNV-1a of a string, then mixed (splitmix64's finaliser).
[[nodiscard]] std::uint64_t hash64(std::string_view text, std::uint64_t seed = 0);

}  // namespace pipekit::dataset
