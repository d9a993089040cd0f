#pragma once
// Reading a Pascal VOC detection dataset: the ImageSets/Main split lists, the per-image annotation
// XML, the class list. The inverse of voc_format.hpp's conventions: VOC's 1-based inclusive box
// (xmin ... xmax) becomes the BoxPx x1 = xmin - 1, x2 = xmax (0-based, x2 exclusive).
//
// Every function throws VocReadError with a message that names the file (and the line of a list).

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "pipekit/types/vision.hpp"

namespace pipekit::dataset {

class VocReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The image names of a split list (one per line; VOC's per-class lists "name  1" take the first
/// word). Blank lines are skipped; a name listed twice is an error.
[[nodiscard]] std::vector<std::string> read_split_list(const std::filesystem::path& file);

/// Class names in id order from a labels file (line k = class id k, blank lines skipped).
[[nodiscard]] std::vector<std::string> read_class_names(const std::filesystem::path& file);

struct VocImageAnnotation {
  std::string filename;  ///< <filename>, may be empty
  int width = 0;         ///< [px]
  int height = 0;        ///< [px]
  std::vector<Detection> objects;  ///< score 1, class_id from the class list, VOC flags
};

/// Parses one annotation file. `class_ids` maps a class name to its id; an object of another class
/// is an error. Boxes must lie inside the image and hold at least one pixel.
[[nodiscard]] VocImageAnnotation read_annotation(const std::filesystem::path& file,
                                                 const std::map<std::string, int>& class_ids);

}  // namespace pipekit::dataset
