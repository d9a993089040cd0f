#include "pipekit_dataset/voc_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pipekit::dataset {

std::optional<VocBox> to_voc_box(const BoxPx& box, int width, int height) {
  VocBox b;
  b.xmin = std::max(1, static_cast<int>(std::lround(box.x1)) + 1);
  b.ymin = std::max(1, static_cast<int>(std::lround(box.y1)) + 1);
  b.xmax = std::min(width, static_cast<int>(std::lround(box.x2)));
  b.ymax = std::min(height, static_cast<int>(std::lround(box.y2)));
  if (b.xmax < b.xmin || b.ymax < b.ymin) return std::nullopt;
  return b;
}

bool touches_border(const BoxPx& box, int width, int height) {
  return box.x1 <= 0.5F || box.y1 <= 0.5F || box.x2 >= static_cast<float>(width) - 0.5F ||
         box.y2 >= static_cast<float>(height) - 0.5F;
}

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string to_xml(const VocAnnotation& a) {
  std::string x;
  x.reserve(512 + 256 * a.objects.size());
  const auto element = [&x](int indent, const char* name, const std::string& value) {
    x.append(static_cast<std::size_t>(indent), '\t');
    x += '<';
    x += name;
    x += '>';
    x += xml_escape(value);
    x += "</";
    x += name;
    x += ">\n";
  };
  const auto open = [&x](int indent, const char* name) {
    x.append(static_cast<std::size_t>(indent), '\t');
    x += '<';
    x += name;
    x += ">\n";
  };
  const auto close = [&x](int indent, const char* name) {
    x.append(static_cast<std::size_t>(indent), '\t');
    x += "</";
    x += name;
    x += ">\n";
  };
  open(0, "annotation");
  element(1, "folder", a.folder);
  element(1, "filename", a.filename);
  open(1, "source");
  element(2, "database", a.database);
  element(2, "annotation", a.annotation);
  element(2, "image", a.image);
  close(1, "source");
  open(1, "size");
  element(2, "width", std::to_string(a.width));
  element(2, "height", std::to_string(a.height));
  element(2, "depth", std::to_string(a.depth));
  close(1, "size");
  element(1, "segmented", a.segmented ? "1" : "0");
  for (const VocObject& o : a.objects) {
    open(1, "object");
    element(2, "name", o.name);
    element(2, "pose", o.pose);
    element(2, "truncated", o.truncated ? "1" : "0");
    element(2, "difficult", o.difficult ? "1" : "0");
    open(2, "bndbox");
    element(3, "xmin", std::to_string(o.box.xmin));
    element(3, "ymin", std::to_string(o.box.ymin));
    element(3, "xmax", std::to_string(o.box.xmax));
    element(3, "ymax", std::to_string(o.box.ymax));
    close(2, "bndbox");
    close(1, "object");
  }
  close(0, "annotation");
  return x;
}

std::string class_list_line(const std::string& image, int flag) {
  char number[8];
  std::snprintf(number, sizeof number, "%2d", flag);
  return image + " " + number + "\n";
}

}  // namespace pipekit::dataset
