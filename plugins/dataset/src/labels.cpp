#include "pipekit_dataset/labels.hpp"

#include <cmath>
#include <cstdio>

namespace pipekit::dataset {
namespace {

std::string number(float v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", static_cast<double>(v));
  return text;
}

bool plain_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '.';
}

}  // namespace

std::string box_problem(const BoxPx& box, int width, int height, float tolerance_px) {
  if (!std::isfinite(box.x1) || !std::isfinite(box.y1) || !std::isfinite(box.x2) || !std::isfinite(box.y2))
    return "box " + box_text(box) + " is not finite";
  if (box.x2 < box.x1 || box.y2 < box.y1) return "box " + box_text(box) + " is inverted (x2 < x1 or y2 < y1)";
  const float w = static_cast<float>(width);
  const float h = static_cast<float>(height);
  if (box.x1 < -tolerance_px || box.y1 < -tolerance_px || box.x2 > w + tolerance_px || box.y2 > h + tolerance_px)
    return "box " + box_text(box) + " lies outside the " + std::to_string(width) + "x" + std::to_string(height) +
           " image";
  return {};
}

std::string box_text(const BoxPx& box) {
  return "[x1 " + number(box.x1) + ", y1 " + number(box.y1) + ", x2 " + number(box.x2) + ", y2 " + number(box.y2) +
         "]";
}

std::string box_name(std::size_t index, const Detection& d) {
  return "box " + std::to_string(index) + " (" + (d.label.empty() ? "no label" : d.label) + ")";
}

std::string class_name_problem(const std::string& name) {
  if (name.empty()) return "the class label is empty";
  if (name.front() == '.') return "class label '" + name + "' starts with '.'";
  for (const char c : name)
    if (!plain_char(c))
      return "class label '" + name + "' holds '" + std::string(1, c) +
             "'; a class label may hold letters, digits, '_', '-' and '.' (it becomes a file name)";
  return {};
}

std::string image_name_problem(const std::string& name) {
  if (name.empty()) return "the image name is empty";
  if (name.front() == '.') return "image name '" + name + "' starts with '.'";
  for (const char c : name)
    if (!plain_char(c) && c != '+')
      return "image name '" + name + "' holds '" + std::string(1, c) +
             "'; an image name may hold letters, digits, '_', '-', '+' and '.' (it becomes a file name)";
  return {};
}

}  // namespace pipekit::dataset
