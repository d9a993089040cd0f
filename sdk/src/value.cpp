#include "pipekit/value.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace pipekit {

std::string SourceLocation::str() const {
  if (file.empty()) return {};
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

const char* Value::kind_name(Kind k) {
  switch (k) {
    case Kind::kNull: return "null";
    case Kind::kBool: return "bool";
    case Kind::kInt: return "integer";
    case Kind::kFloat: return "number";
    case Kind::kString: return "string";
    case Kind::kList: return "list";
    case Kind::kMap: return "map";
  }
  return "?";
}

namespace {
[[noreturn]] void wrong_kind(const Value& v, const char* wanted) {
  throw ConfigError(v.where(), std::string("expected ") + wanted + ", got " + Value::kind_name(v.kind()) +
                                   (v.is_null() ? "" : " " + v.to_string()));
}

void quote_into(std::string& out, const std::string& s) {
  out += '"';
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  out += '"';
}

void write(std::string& out, const Value& v) {
  switch (v.kind()) {
    case Value::Kind::kNull: out += "null"; break;
    case Value::Kind::kBool: out += v.as_bool() ? "true" : "false"; break;
    case Value::Kind::kInt: out += std::to_string(v.as_int()); break;
    case Value::Kind::kFloat: {
      const double d = v.as_double();
      if (std::isnan(d)) {
        out += ".nan";
      } else if (std::isinf(d)) {
        out += d > 0 ? ".inf" : "-.inf";
      } else {
        // Shortest text that reads back to the same double, in plain notation where that is shorter
        // than scientific (60.0, not 6e+01).
        char buf[64];
        auto res = std::to_chars(buf, buf + sizeof buf, d);
        char sci[64];
        auto res_sci = std::to_chars(sci, sci + sizeof sci, d, std::chars_format::scientific);
        char fixed[64];
        auto res_fixed = std::to_chars(fixed, fixed + sizeof fixed, d, std::chars_format::fixed);
        *res.ptr = '\0';
        *res_sci.ptr = '\0';
        if (res_fixed.ec == std::errc() && res_fixed.ptr - fixed <= res_sci.ptr - sci + 2) {
          *res_fixed.ptr = '\0';
          std::snprintf(buf, sizeof buf, "%s", fixed);
        }
        std::string s(buf);
        if (s.find_first_of(".eE") == std::string::npos) s += ".0";
        out += s;
      }
      break;
    }
    case Value::Kind::kString: quote_into(out, v.as_string()); break;
    case Value::Kind::kList: {
      out += '[';
      bool first = true;
      for (const Value& e : v.as_list()) {
        if (!first) out += ", ";
        first = false;
        write(out, e);
      }
      out += ']';
      break;
    }
    case Value::Kind::kMap: {
      out += '{';
      bool first = true;
      for (const auto& [k, e] : v.as_map()) {
        if (!first) out += ", ";
        first = false;
        out += k;
        out += ": ";
        write(out, e);
      }
      out += '}';
      break;
    }
  }
}
}  // namespace

bool Value::as_bool() const {
  if (!is_bool()) wrong_kind(*this, "a bool");
  return std::get<bool>(data_);
}
std::int64_t Value::as_int() const {
  if (!is_int()) wrong_kind(*this, "an integer");
  return std::get<std::int64_t>(data_);
}
double Value::as_double() const {
  if (is_int()) return static_cast<double>(std::get<std::int64_t>(data_));
  if (kind() != Kind::kFloat) wrong_kind(*this, "a number");
  return std::get<double>(data_);
}
const std::string& Value::as_string() const {
  if (!is_string()) wrong_kind(*this, "a string");
  return std::get<std::string>(data_);
}
const Value::List& Value::as_list() const {
  if (!is_list()) wrong_kind(*this, "a list");
  return std::get<List>(data_);
}
const Value::Map& Value::as_map() const {
  if (!is_map()) wrong_kind(*this, "a map");
  return std::get<Map>(data_);
}
const Value* Value::find(std::string_view key) const {
  if (!is_map()) return nullptr;
  for (const auto& [k, v] : std::get<Map>(data_))
    if (k == key) return &v;
  return nullptr;
}
const Value& Value::at(std::string_view key) const {
  const Value* v = find(key);
  if (v == nullptr) throw ConfigError(where_, "missing key '" + std::string(key) + "'");
  return *v;
}
std::string Value::to_string() const {
  std::string out;
  write(out, *this);
  return out;
}

}  // namespace pipekit
