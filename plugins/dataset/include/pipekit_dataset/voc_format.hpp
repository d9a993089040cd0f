#pragma once
// The Pascal VOC 2007/2012 annotation format: one XML file per image, and the ImageSets/Main lists.
//
// Coordinates: VOC numbers pixels from 1 and its boxes are inclusive: a box from the first column to
// the tenth is xmin 1, xmax 10. A pipekit BoxPx from x1 to x2 (x2 exclusive, 0-based) covers the
// columns round(x1) ... round(x2) - 1, which VOC writes as xmin = round(x1) + 1, xmax = round(x2).

#include <optional>
#include <string>
#include <vector>

#include "pipekit/types/vision.hpp"

namespace pipekit::dataset {

struct VocBox {
  int xmin = 0;  ///< 1-based, inclusive
  int ymin = 0;
  int xmax = 0;
  int ymax = 0;
};

/// The VOC box of `box` in a width x height image, clamped to 1 ... width / height; nullopt when it
/// covers no whole pixel after rounding.
[[nodiscard]] std::optional<VocBox> to_voc_box(const BoxPx& box, int width, int height);

/// A box that reaches the image border (within half a pixel): the object may go on outside the
/// picture, which VOC calls "truncated".
[[nodiscard]] bool touches_border(const BoxPx& box, int width, int height);

struct VocObject {
  std::string name;
  std::string pose = "Unspecified";
  bool truncated = false;
  bool difficult = false;
  VocBox box;
};

struct VocAnnotation {
  std::string folder;     ///< "VOC2007" in the devkit layout, else the dataset folder's name
  std::string filename;   ///< "000123.jpg"
  std::string database;   ///< <source><database>
  std::string annotation = "pipekit";
  std::string image = "pipekit";
  int width = 0;
  int height = 0;
  int depth = 3;
  bool segmented = false;
  std::vector<VocObject> objects;
};

/// The annotation as VOC's XML (tab-indented like the VOC files, text escaped).
[[nodiscard]] std::string to_xml(const VocAnnotation& a);

/// Escapes &, <, >, " and ' for XML text.
[[nodiscard]] std::string xml_escape(const std::string& text);

/// One line of a per-class ImageSets list as the VOC devkit writes it ("%s %2d"): "000005 -1",
/// "000007  1", "000009  0" (1: the image holds the class, 0: only as difficult objects, -1: not).
[[nodiscard]] std::string class_list_line(const std::string& image, int flag);

}  // namespace pipekit::dataset
