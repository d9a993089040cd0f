#include "yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace pipekit::sim {

std::string SceneError::str() const {
  if (line <= 0) return file + ": " + message;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message;
}

std::string error_text(const std::vector<SceneError>& errors) {
  std::string out;
  for (const SceneError& e : errors) {
    if (!out.empty()) out += '\n';
    out += e.str();
  }
  return out;
}

namespace detail {

std::string closest_key(std::string_view key, const std::vector<std::string>& known) {
  // A key written without its unit or with a wrong one ("yaw" for "yaw_deg"): the one it begins.
  if (key.size() >= 2) {
    for (const std::string& candidate : known) {
      if (candidate.size() > key.size() && candidate.compare(0, key.size(), key) == 0 &&
          candidate[key.size()] == '_') {
        return candidate;
      }
    }
  }
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string& candidate : known) {
    // Levenshtein distance, one row at a time.
    std::vector<std::size_t> row(candidate.size() + 1);
    for (std::size_t j = 0; j <= candidate.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= key.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= candidate.size(); ++j) {
        const std::size_t above = row[j];
        const std::size_t cost = key[i - 1] == candidate[j - 1] ? 0 : 1;
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
        diagonal = above;
      }
    }
    if (row.back() < best_distance) {
      best_distance = row.back();
      best = candidate;
    }
  }
  if (best_distance > std::max<std::size_t>(2, key.size() / 2)) return "";
  return best;
}

std::string num(double value) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", value);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

void YamlReader::error(const YAML::Mark& mark, std::string message) {
  SceneError e;
  e.file = file_;
  if (mark.line >= 0) {
    e.line = mark.line + 1;
    e.column = mark.column + 1;
  }
  e.message = std::move(message);
  errors_.push_back(std::move(e));
}

bool YamlReader::parse(std::string_view text, YAML::Node& root) {
  try {
    root = YAML::Load(std::string(text));
    return true;
  } catch (const YAML::Exception& e) {
    error(e.mark, "YAML syntax error: " + e.msg);
    return false;
  }
}

bool YamlReader::expect_map(const YAML::Node& node, const std::string& context,
                            const std::vector<std::string>& allowed) {
  if (!node.IsMap()) {
    error(node.Mark(), context + "expected a mapping");
    return false;
  }
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string message = context + "unknown key '" + key + "'";
    if (const std::string near = closest_key(key, allowed); !near.empty()) {
      message += " (closest known key: '" + near + "')";
    } else {
      message += " (known keys:";
      for (const std::string& k : allowed) message += " " + k;
      message += ")";
    }
    error(kv.first.Mark(), message);
  }
  return true;
}

YAML::Node YamlReader::child(const YAML::Node& map, const char* key, const std::string& context, bool required) {
  if (!map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  YAML::Node value = map[key];
  if (!value.IsDefined() || value.IsNull()) {
    if (required) error(map.Mark(), context + "missing key '" + key + "'");
    return YAML::Node(YAML::NodeType::Undefined);
  }
  return value;
}

bool YamlReader::number(const YAML::Node& node, const std::string& what, double& out) {
  if (node.IsScalar()) {
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) {
        error(node.Mark(), what + ": expected a finite number, got '" + node.Scalar() + "'");
        return false;
      }
      out = v;
      return true;
    } catch (const YAML::Exception&) {
    }
    error(node.Mark(), what + ": expected a number, got '" + node.Scalar() + "'");
  } else {
    error(node.Mark(), what + ": expected a number");
  }
  return false;
}

bool YamlReader::integer(const YAML::Node& node, const std::string& what, std::int64_t& out) {
  if (node.IsScalar()) {
    try {
      out = node.as<std::int64_t>();
      return true;
    } catch (const YAML::Exception&) {
    }
    error(node.Mark(), what + ": expected an integer, got '" + node.Scalar() + "'");
  } else {
    error(node.Mark(), what + ": expected an integer");
  }
  return false;
}

bool YamlReader::text(const YAML::Node& node, const std::string& what, std::string& out) {
  if (node.IsScalar()) {
    out = node.Scalar();
    return true;
  }
  error(node.Mark(), what + ": expected a string");
  return false;
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& what, bool& out) {
  if (node.IsScalar()) {
    try {
      out = node.as<bool>();
      return true;
    } catch (const YAML::Exception&) {
    }
    error(node.Mark(), what + ": expected true or false, got '" + node.Scalar() + "'");
  } else {
    error(node.Mark(), what + ": expected true or false");
  }
  return false;
}

bool YamlReader::numbers(const YAML::Node& node, const std::string& what, std::size_t n, std::vector<double>& out) {
  if (!node.IsSequence() || node.size() != n) {
    error(node.Mark(), what + ": expected a list of " + std::to_string(n) + " numbers");
    return false;
  }
  out.assign(n, 0.0);
  bool ok = true;
  for (std::size_t i = 0; i < n; ++i) ok = number(node[i], what, out[i]) && ok;
  return ok;
}

bool YamlReader::number_key(const YAML::Node& map, const char* key, const std::string& context, bool required,
                            double& out) {
  const YAML::Node value = child(map, key, context, required);
  if (!value.IsDefined()) return false;
  return number(value, context + key, out);
}

bool YamlReader::integer_key(const YAML::Node& map, const char* key, const std::string& context, bool required,
                             std::int64_t& out) {
  const YAML::Node value = child(map, key, context, required);
  if (!value.IsDefined()) return false;
  return integer(value, context + key, out);
}

}  // namespace detail
}  // namespace pipekit::sim
