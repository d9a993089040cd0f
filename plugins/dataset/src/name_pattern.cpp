#include "pipekit_dataset/name_pattern.hpp"

#include <cstdio>

namespace pipekit::dataset {
namespace {

bool allowed_literal(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '.' || c == '+';
}

}  // namespace

bool NamePattern::parse(const std::string& pattern, std::string& error) {
  pieces_.clear();
  bool numbered = false;
  std::size_t i = 0;
  while (i < pattern.size()) {
    const char c = pattern[i];
    if (c == '{') {
      const std::size_t end = pattern.find('}', i);
      if (end == std::string::npos) {
        error = "unclosed '{' at position " + std::to_string(i);
        return false;
      }
      const std::string body = pattern.substr(i + 1, end - i - 1);
      const std::size_t colon = body.find(':');
      const std::string key = body.substr(0, colon);
      Piece p;
      if (key == "frame") {
        p.kind = Piece::Kind::kFrame;
      } else if (key == "seq") {
        p.kind = Piece::Kind::kSeq;
      } else {
        error = "unknown placeholder '{" + body + "}'; known: {frame}, {seq}, with an optional width as in {frame:06}";
        return false;
      }
      if (colon != std::string::npos) {
        const std::string spec = body.substr(colon + 1);
        bool digits = !spec.empty() && spec.size() <= 2;
        for (const char d : spec) digits = digits && d >= '0' && d <= '9';
        if (!digits) {
          error = "bad width '" + spec + "' in '{" + body + "}'; write a width of 1 to 20 digits as in {frame:06}";
          return false;
        }
        p.width = std::stoi(spec);
        if (p.width < 1 || p.width > 20) {
          error = "bad width '" + spec + "' in '{" + body + "}'; write a width of 1 to 20 digits as in {frame:06}";
          return false;
        }
      }
      numbered = true;
      pieces_.push_back(p);
      i = end + 1;
      continue;
    }
    if (!allowed_literal(c)) {
      error = "'" + std::string(1, c) +
              "' cannot be part of an image name; use letters, digits, '_', '-', '+' and '.'";
      return false;
    }
    if (pieces_.empty() || pieces_.back().kind != Piece::Kind::kText) pieces_.push_back({});
    pieces_.back().text += c;
    ++i;
  }
  if (!numbered) {
    error = "holds neither {frame} nor {seq}, so every image would get the same name";
    return false;
  }
  if (pattern.front() == '.') {
    error = "starts with '.', which would hide the files";
    return false;
  }
  return true;
}

std::string NamePattern::format(std::uint64_t frame, std::uint64_t seq) const {
  std::string out;
  for (const Piece& p : pieces_) {
    if (p.kind == Piece::Kind::kText) {
      out += p.text;
      continue;
    }
    char number[48];
    std::snprintf(number, sizeof number, "%0*llu", p.width, static_cast<unsigned long long>(p.kind == Piece::Kind::kFrame ? frame : seq));
    out += number;
  }
  return out;
}

}  // namespace pipekit::dataset
