#pragma once
// Conventions the dataset nodes share about the boxes in an AnnotatedImage, and the checks every one
// of them applies to what it receives.

#include <string>

#include "pipekit/types/vision.hpp"

namespace pipekit::dataset {

/// The score `annotate` gives every labelled object: training labels are certain. Whether VOC calls
/// an object "difficult" (partly hidden: its visible fraction below annotate's
/// difficult_visible_fraction) travels in Detection::difficult.
inline constexpr float kClearScore = 1.0F;

[[nodiscard]] inline bool is_difficult(const Detection& d) { return d.difficult; }

/// Why `box` is not a box inside a width x height image (non-finite, inverted, or reaching outside
/// the image by more than `tolerance_px`), or "" when it is.
[[nodiscard]] std::string box_problem(const BoxPx& box, int width, int height, float tolerance_px = 0.0F);

/// "[x1 10, y1 20, x2 30.5, y2 40]" for messages.
[[nodiscard]] std::string box_text(const BoxPx& box);

/// "box 2 (pepsi_can)": how messages name the k-th box of an image.
[[nodiscard]] std::string box_name(std::size_t index, const Detection& d);

/// Why `name` cannot be a class name of a VOC dataset, or "". Class names become file names
/// (ImageSets/Main/<class>_train.txt) and XML text: letters, digits, '_', '-', '.', not starting
/// with '.'.
[[nodiscard]] std::string class_name_problem(const std::string& name);

/// Why `name` cannot be an image name (the file JPEGImages/<name>.jpg and an id in the ImageSets
/// lists), or "". The same characters as class names, plus '+'.
[[nodiscard]] std::string image_name_problem(const std::string& name);

}  // namespace pipekit::dataset
