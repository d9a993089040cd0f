#pragma once
// A checked walk over a yaml-cpp tree: every access verifies the node's kind first and records a
// SceneError at the node's mark instead of throwing, so a load reports every problem of a file.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "pipekit/sim/scene.hpp"

namespace pipekit::sim::detail {

/// The closest of `known` to `key` by edit distance, or "" when none is close (more than half the key).
std::string closest_key(std::string_view key, const std::vector<std::string>& known);

/// Formats a number for messages: up to 4 decimals, no trailing zeros.
std::string num(double value);

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  void error(const YAML::Mark& mark, std::string message);
  [[nodiscard]] const std::vector<SceneError>& errors() const { return errors_; }
  [[nodiscard]] std::vector<SceneError> take_errors() { return std::move(errors_); }
  [[nodiscard]] std::size_t error_count() const { return errors_.size(); }
  [[nodiscard]] const std::string& file() const { return file_; }

  /// Parses text; records a syntax error and returns false when it does not parse.
  bool parse(std::string_view text, YAML::Node& root);

  /// False (with an error) if `node` is not a map; reports every key outside `allowed`, naming the
  /// closest allowed one.
  bool expect_map(const YAML::Node& node, const std::string& context, const std::vector<std::string>& allowed);
  /// map[key]; Undefined when missing (an error when required).
  YAML::Node child(const YAML::Node& map, const char* key, const std::string& context, bool required);

  bool number(const YAML::Node& node, const std::string& what, double& out);
  bool integer(const YAML::Node& node, const std::string& what, std::int64_t& out);
  bool text(const YAML::Node& node, const std::string& what, std::string& out);
  bool boolean(const YAML::Node& node, const std::string& what, bool& out);
  /// A list of exactly n numbers.
  bool numbers(const YAML::Node& node, const std::string& what, std::size_t n, std::vector<double>& out);

  // Optional keys: leave `out` alone when the key is missing.
  bool number_key(const YAML::Node& map, const char* key, const std::string& context, bool required, double& out);
  bool integer_key(const YAML::Node& map, const char* key, const std::string& context, bool required,
                   std::int64_t& out);

 private:
  std::string file_;
  std::vector<SceneError> errors_;
};

}  // namespace pipekit::sim::detail
