#pragma once
// The `name_pattern` of annotate: literal text with placeholders {frame} (the ground truth's frame
// number) and {seq} (the image packet's sequence number), each optionally zero-padded to a width:
// "{frame:06}" -> "000042", "cell_{seq}" -> "cell_42".

#include <cstdint>
#include <string>
#include <vector>

namespace pipekit::dataset {

class NamePattern {
 public:
  /// Parses `pattern`; on failure returns false and says why in `error`.
  bool parse(const std::string& pattern, std::string& error);
  [[nodiscard]] std::string format(std::uint64_t frame, std::uint64_t seq) const;

 private:
  struct Piece {
    enum class Kind : std::uint8_t { kText, kFrame, kSeq };
    Kind kind = Kind::kText;
    std::string text;
    int width = 0;
  };
  std::vector<Piece> pieces_;
};

}  // namespace pipekit::dataset
