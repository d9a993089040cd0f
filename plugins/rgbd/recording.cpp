#include "recording.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

namespace pipekit::rgbd {
namespace {

namespace fs = std::filesystem;

std::string errno_message(int err) { return std::error_code(err, std::generic_category()).message(); }

/// The shortest text that reads back as exactly `v`, in a form every YAML reader takes for a number
/// ("0.0002", "1.0e-05": YAML 1.1 readers such as PyYAML want a '.' before an exponent).
std::string number(double v) {
  char buf[48];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general);
  std::string s(buf, r.ptr);
  const std::size_t e = s.find('e');
  if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
  return s;
}

// --- text lists ---

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

/// Calls `row(fields, line)` for every data line of a list file with exactly `columns` fields.
template <class F>
void read_rows(const fs::path& file, std::size_t columns, const char* layout, F&& row) {
  std::ifstream in(file);
  if (!in) {
    std::error_code ec;
    if (!fs::exists(file, ec))
      throw FormatError(file.string() + ": missing (a recording has " + file.filename().string() + ")");
    throw FormatError(file.string() + ": cannot open: " + errno_message(errno));
  }
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const std::string_view s = trim(text);
    if (s.empty() || s.front() == '#') continue;
    const std::vector<std::string_view> f = split_ws(s);
    const std::string where = file.string() + ":" + std::to_string(line) + ": ";
    if (f.size() != columns)
      throw FormatError(where + "expected '" + layout + "' (" + std::to_string(columns) + " fields), got " +
                        std::to_string(f.size()) + " field" + (f.size() == 1 ? "" : "s") + ": '" + std::string(s) +
                        "'");
    row(f, line, where);
  }
  if (in.bad()) throw FormatError(file.string() + ": read failed: " + errno_message(errno));
}

Timestamp timestamp_field(std::string_view text, const std::string& where) {
  const std::optional<Timestamp> t = parse_timestamp(text);
  if (!t) throw FormatError(where + "bad timestamp '" + std::string(text) + "' (seconds, at most 9 decimals)");
  return *t;
}

void check_increasing(Timestamp t, const std::optional<Timestamp>& previous, const std::string& where) {
  if (previous && t <= *previous)
    throw FormatError(where + "timestamp " + format_timestamp(t) + " is not after the previous line's " +
                      format_timestamp(*previous) + " (timestamps must increase)");
}

// --- YAML ---

class YamlFile {
 public:
  explicit YamlFile(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const YAML::Mark& m, const std::string& message) const {
    if (m.line < 0) throw FormatError(file_ + ": " + message);
    throw FormatError(file_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": " + message);
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& message) const { fail(n.Mark(), message); }

  const YAML::Node& map(const YAML::Node& n, const std::string& what) const {
    if (!n.IsMap()) fail(n, what + " must be a map");
    return n;
  }
  void keys(const YAML::Node& n, std::initializer_list<const char*> allowed, const std::string& what) const {
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      bool ok = false;
      for (const char* a : allowed) ok = ok || k == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(kv.first, "unknown key '" + k + "' in " + what + " (known: " + list + ")");
      }
    }
  }
  YAML::Node need(const YAML::Node& map, const char* key, const std::string& what) const {
    YAML::Node v = map[key];
    if (!v) fail(map, what + " has no '" + key + "'");
    return v;
  }
  double real(const YAML::Node& v, const std::string& what) const {
    if (!v.IsScalar()) fail(v, what + " must be a number");
    double d = 0;
    try {
      d = v.as<double>();
    } catch (const YAML::Exception&) {
      fail(v, what + " must be a number, got '" + v.Scalar() + "'");
    }
    if (!std::isfinite(d)) fail(v, what + " must be finite, got '" + v.Scalar() + "'");
    return d;
  }
  std::int64_t integer(const YAML::Node& v, const std::string& what) const {
    if (!v.IsScalar()) fail(v, what + " must be an integer");
    try {
      return v.as<std::int64_t>();
    } catch (const YAML::Exception&) {
      fail(v, what + " must be an integer, got '" + v.Scalar() + "'");
    }
  }
  std::string text(const YAML::Node& v, const std::string& what) const {
    if (!v.IsScalar()) fail(v, what + " must be a string");
    return v.Scalar();
  }
  bool boolean(const YAML::Node& v, const std::string& what) const {
    if (!v.IsScalar()) fail(v, what + " must be true or false");
    try {
      return v.as<bool>();
    } catch (const YAML::Exception&) {
      fail(v, what + " must be true or false, got '" + v.Scalar() + "'");
    }
  }
  std::vector<double> reals(const YAML::Node& v, std::size_t n, const std::string& what) const {
    if (!v.IsSequence() || v.size() != n) fail(v, what + " must be a list of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back(real(v[i], what + "[" + std::to_string(i) + "]"));
    return out;
  }
  /// A value that may be null in JSON (a non-finite number was written as null).
  double real_or_nan(const YAML::Node& v, const std::string& what) const {
    if (v.IsNull()) return std::numeric_limits<double>::quiet_NaN();
    return real(v, what);
  }

  Pose pose(const YAML::Node& n, const std::string& what) const {
    map(n, what);
    keys(n, {"position_m", "orientation_wxyz"}, what);
    const std::vector<double> p = reals(need(n, "position_m", what), 3, what + ".position_m");
    const YAML::Node qn = need(n, "orientation_wxyz", what);
    const std::vector<double> q = reals(qn, 4, what + ".orientation_wxyz");
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::abs(norm - 1.0) > 1e-6)
      fail(qn, what + ".orientation_wxyz must be a unit quaternion, its norm is " + number(norm));
    return Pose{{p[0], p[1], p[2]}, {q[0], q[1], q[2], q[3]}};
  }

 private:
  std::string file_;
};

YAML::Node load_yaml(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw FormatError(file.string() + ": missing");
  try {
    return YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw FormatError(file.string() + ": cannot open: " + errno_message(errno));
  } catch (const YAML::Exception& e) {
    throw FormatError(file.string() + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": not valid YAML: " + e.msg);
  }
}

CameraInfo camera(const YamlFile& y, const YAML::Node& root, const char* key) {
  const std::string what = key;
  const YAML::Node n = y.need(root, key, "camera.yaml");
  y.map(n, what);
  y.keys(n, {"frame_id", "width", "height", "fx", "fy", "cx", "cy", "distortion"}, what);
  CameraInfo c;
  c.frame_id = n["frame_id"] ? y.text(n["frame_id"], what + ".frame_id") : std::string(key);
  const auto size = [&](const char* k, int& out) {
    const YAML::Node v = y.need(n, k, what);
    const std::int64_t s = y.integer(v, what + "." + k);
    if (s < 1 || s > 16384) y.fail(v, what + "." + k + " must be 1 ... 16384 px, got " + std::to_string(s));
    out = static_cast<int>(s);
  };
  size("width", c.width);
  size("height", c.height);
  const auto focal = [&](const char* k, double& out) {
    const YAML::Node v = y.need(n, k, what);
    out = y.real(v, what + "." + k);
    if (out <= 0) y.fail(v, what + "." + k + " must be > 0 px, got " + v.Scalar());
  };
  focal("fx", c.fx);
  focal("fy", c.fy);
  c.cx = y.real(y.need(n, "cx", what), what + ".cx");
  c.cy = y.real(y.need(n, "cy", what), what + ".cy");
  if (const YAML::Node d = n["distortion"]) {
    const std::vector<double> k = y.reals(d, 5, what + ".distortion (k1, k2, p1, p2, k3)");
    for (std::size_t i = 0; i < 5; ++i) c.distortion[i] = k[i];
  }
  return c;
}

// --- JSON (ground truth) ---

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string json_number(double v) { return std::isfinite(v) ? number(v) : std::string("null"); }

std::string json_pose(const Pose& p) {
  return "{\"position_m\": [" + json_number(p.position_m.x) + ", " + json_number(p.position_m.y) + ", " +
         json_number(p.position_m.z) + "], \"orientation_wxyz\": [" + json_number(p.orientation.w) + ", " +
         json_number(p.orientation.x) + ", " + json_number(p.orientation.y) + ", " + json_number(p.orientation.z) +
         "]}";
}

/// Like YamlFile::pose, but any numbers (ground truth is written as the scene knew it, not checked).
Pose json_pose_of(const YamlFile& y, const YAML::Node& n, const std::string& what) {
  y.map(n, what);
  y.keys(n, {"position_m", "orientation_wxyz"}, what);
  const YAML::Node p = y.need(n, "position_m", what);
  const YAML::Node q = y.need(n, "orientation_wxyz", what);
  if (!p.IsSequence() || p.size() != 3) y.fail(p, what + ".position_m must be a list of 3 numbers");
  if (!q.IsSequence() || q.size() != 4) y.fail(q, what + ".orientation_wxyz must be a list of 4 numbers");
  const auto r = [&](const YAML::Node& v, const std::string& w) { return y.real_or_nan(v, w); };
  return Pose{{r(p[0], what), r(p[1], what), r(p[2], what)},
              {r(q[0], what), r(q[1], what), r(q[2], what), r(q[3], what)}};
}

}  // namespace

std::string format_timestamp(Timestamp t) {
  const bool negative = t.ns < 0;
  // Magnitude as unsigned: |INT64_MIN| does not fit in int64.
  const std::uint64_t m = negative ? ~static_cast<std::uint64_t>(t.ns) + 1 : static_cast<std::uint64_t>(t.ns);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%s%llu.%09llu", negative ? "-" : "",
                static_cast<unsigned long long>(m / 1'000'000'000ULL),
                static_cast<unsigned long long>(m % 1'000'000'000ULL));
  return buf;
}

std::optional<Timestamp> parse_timestamp(std::string_view text) {
  bool negative = false;
  if (!text.empty() && (text.front() == '-' || text.front() == '+')) {
    negative = text.front() == '-';
    text.remove_prefix(1);
  }
  const std::size_t dot = text.find('.');
  const std::string_view whole = text.substr(0, dot);
  const std::string_view frac = dot == std::string_view::npos ? std::string_view() : text.substr(dot + 1);
  if (whole.empty() && frac.empty()) return std::nullopt;
  if (frac.size() > 9) return std::nullopt;
  for (const char c : whole)
    if (c < '0' || c > '9') return std::nullopt;
  for (const char c : frac)
    if (c < '0' || c > '9') return std::nullopt;
  if (dot != std::string_view::npos && frac.empty() && whole.empty()) return std::nullopt;
  std::uint64_t s = 0;
  if (!whole.empty()) {
    const auto r = std::from_chars(whole.data(), whole.data() + whole.size(), s);
    if (r.ec != std::errc()) return std::nullopt;
  }
  std::uint64_t ns = 0;
  for (std::size_t i = 0; i < 9; ++i) ns = ns * 10 + (i < frac.size() ? static_cast<std::uint64_t>(frac[i] - '0') : 0);
  constexpr std::uint64_t kMax = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (s > kMax / 1'000'000'000ULL) return std::nullopt;
  const std::uint64_t total = s * 1'000'000'000ULL + ns;
  if (total > kMax) return std::nullopt;
  const auto v = static_cast<std::int64_t>(total);
  return Timestamp(negative ? -v : v);
}

std::vector<ListEntry> read_list(const fs::path& file) {
  std::vector<ListEntry> out;
  std::optional<Timestamp> previous;
  read_rows(file, 2, "timestamp filename",
            [&](const std::vector<std::string_view>& f, int line, const std::string& where) {
              const Timestamp t = timestamp_field(f[0], where);
              check_increasing(t, previous, where);
              previous = t;
              out.push_back({t, std::string(f[1]), line});
            });
  return out;
}

std::vector<Association> read_associations(const fs::path& file) {
  std::vector<Association> out;
  std::optional<Timestamp> previous;
  read_rows(file, 4, "timestamp rgb_file timestamp depth_file",
            [&](const std::vector<std::string_view>& f, int line, const std::string& where) {
              const Timestamp tc = timestamp_field(f[0], where);
              const Timestamp td = timestamp_field(f[2], where);
              check_increasing(tc, previous, where);
              previous = tc;
              out.push_back({tc, std::string(f[1]), td, std::string(f[3]), line});
            });
  return out;
}

std::string camera_yaml(const RgbdCameraInfo& info) {
  std::ostringstream o;
  o << "# The cameras of this recording (pipekit rgbd, docs/rgbd.md). Pixels [px], metres [m].\n";
  o << "pipekit_rgbd: " << kFormatVersion << "\n";
  o << "depth_unit_m: " << number(info.depth_unit_m) << "   # metres per depth count\n";
  const auto cam = [&](const char* key, const CameraInfo& c) {
    o << key << ":\n";
    o << "  frame_id: " << json_string(c.frame_id) << "\n";
    o << "  width: " << c.width << "\n";
    o << "  height: " << c.height << "\n";
    o << "  fx: " << number(c.fx) << "\n";
    o << "  fy: " << number(c.fy) << "\n";
    o << "  cx: " << number(c.cx) << "\n";
    o << "  cy: " << number(c.cy) << "\n";
    o << "  distortion: [" << number(c.distortion[0]) << ", " << number(c.distortion[1]) << ", "
      << number(c.distortion[2]) << ", " << number(c.distortion[3]) << ", " << number(c.distortion[4])
      << "]   # k1, k2, p1, p2, k3\n";
  };
  cam("color", info.color);
  cam("depth", info.depth);
  const Pose& p = info.X_CD;
  o << "X_CD:   # the depth camera's frame in the colour camera's frame\n";
  o << "  position_m: [" << number(p.position_m.x) << ", " << number(p.position_m.y) << ", " << number(p.position_m.z)
    << "]\n";
  o << "  orientation_wxyz: [" << number(p.orientation.w) << ", " << number(p.orientation.x) << ", "
    << number(p.orientation.y) << ", " << number(p.orientation.z) << "]\n";
  return o.str();
}

RgbdCameraInfo read_camera_yaml(const fs::path& file) {
  const YAML::Node root = load_yaml(file);
  const YamlFile y(file.string());
  if (!root.IsMap()) y.fail(root, "must be a map with color, depth, X_CD and depth_unit_m");
  y.keys(root, {"pipekit_rgbd", "depth_unit_m", "color", "depth", "X_CD"}, "camera.yaml");
  if (const YAML::Node v = root["pipekit_rgbd"]) {
    const std::int64_t version = y.integer(v, "pipekit_rgbd");
    if (version != kFormatVersion)
      y.fail(v, "pipekit_rgbd: " + std::to_string(version) + " is not a version this build reads (" +
                    std::to_string(kFormatVersion) + ")");
  }
  RgbdCameraInfo info;
  const YAML::Node unit = y.need(root, "depth_unit_m", "camera.yaml");
  info.depth_unit_m = y.real(unit, "depth_unit_m");
  if (info.depth_unit_m <= 0 || info.depth_unit_m > 1)
    y.fail(unit, "depth_unit_m must be > 0 and <= 1 m per count, got " + unit.Scalar());
  info.color = camera(y, root, "color");
  info.depth = camera(y, root, "depth");
  info.X_CD = y.pose(y.need(root, "X_CD", "camera.yaml"), "X_CD");
  return info;
}

std::string ground_truth_json(Timestamp t, const GroundTruth& gt) {
  std::string s = "{\"timestamp\": \"" + format_timestamp(t) + "\", \"frame\": " + std::to_string(gt.frame) +
                  ", \"X_BC\": " + json_pose(gt.X_BC) + ", \"objects\": [";
  for (std::size_t i = 0; i < gt.objects.size(); ++i) {
    const GroundTruthObject& o = gt.objects[i];
    if (i > 0) s += ", ";
    s += "{\"id\": " + std::to_string(o.id) + ", \"class_id\": " + std::to_string(o.class_id) +
         ", \"label\": " + json_string(o.label) + ", \"X_BO\": " + json_pose(o.X_BO) +
         ", \"height_m\": " + json_number(o.height_m) + ", \"box\": [" + json_number(o.box.x1) + ", " +
         json_number(o.box.y1) + ", " + json_number(o.box.x2) + ", " + json_number(o.box.y2) +
         "], \"visible_fraction\": " + json_number(o.visible_fraction) +
         ", \"attached\": " + (o.attached ? "true" : "false") + "}";
  }
  return s + "]}";
}

std::map<std::int64_t, GroundTruth> read_ground_truth(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw FormatError(file.string() + ": cannot open: " + errno_message(errno));
  std::map<std::int64_t, GroundTruth> out;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const std::string_view s = trim(text);
    if (s.empty()) continue;
    const std::string at = file.string() + ":" + std::to_string(line);
    YAML::Node n;
    try {
      n = YAML::Load(std::string(s));
    } catch (const YAML::Exception& e) {
      throw FormatError(at + ":" + std::to_string(e.mark.column + 1) + ": not a JSON object: " + e.msg);
    }
    // Errors inside the line: YamlFile names "at:1:COL" (yaml-cpp's line in this one-line document);
    // the catch below turns that into the file's "FILE:LINE:COL".
    const YamlFile y(at);
    const auto col_fail = [&](const YAML::Node& v, const std::string& m) -> void {
      throw FormatError(at + ":1:" + std::to_string(std::max(v.Mark().column, 0) + 1) + ": " + m);
    };
    try {
      if (!n.IsMap()) col_fail(n, "not a JSON object");
      y.keys(n, {"timestamp", "frame", "X_BC", "objects"}, "a ground-truth line");
      const YAML::Node tn = y.need(n, "timestamp", "the line");
      const std::optional<Timestamp> t = parse_timestamp(tn.IsScalar() ? tn.Scalar() : std::string());
      if (!t) col_fail(tn, "bad timestamp '" + (tn.IsScalar() ? tn.Scalar() : std::string()) + "'");
      GroundTruth gt;
      const std::int64_t frame = y.integer(y.need(n, "frame", "the line"), "frame");
      if (frame < 0) col_fail(n["frame"], "frame must be >= 0");
      gt.frame = static_cast<std::uint64_t>(frame);
      gt.X_BC = json_pose_of(y, y.need(n, "X_BC", "the line"), "X_BC");
      const YAML::Node objs = y.need(n, "objects", "the line");
      if (!objs.IsSequence()) col_fail(objs, "objects must be a list");
      for (std::size_t i = 0; i < objs.size(); ++i) {
        const YAML::Node o = objs[i];
        const std::string w = "objects[" + std::to_string(i) + "]";
        y.map(o, w);
        y.keys(o, {"id", "class_id", "label", "X_BO", "height_m", "box", "visible_fraction", "attached"}, w);
        GroundTruthObject g;
        g.id = static_cast<int>(y.integer(y.need(o, "id", w), w + ".id"));
        g.class_id = static_cast<int>(y.integer(y.need(o, "class_id", w), w + ".class_id"));
        g.label = y.text(y.need(o, "label", w), w + ".label");
        g.X_BO = json_pose_of(y, y.need(o, "X_BO", w), w + ".X_BO");
        g.height_m = y.real_or_nan(y.need(o, "height_m", w), w + ".height_m");
        const YAML::Node b = y.need(o, "box", w);
        if (!b.IsSequence() || b.size() != 4) col_fail(b, w + ".box must be [x1, y1, x2, y2]");
        g.box = BoxPx{
            static_cast<float>(y.real_or_nan(b[0], w + ".box")), static_cast<float>(y.real_or_nan(b[1], w + ".box")),
            static_cast<float>(y.real_or_nan(b[2], w + ".box")), static_cast<float>(y.real_or_nan(b[3], w + ".box"))};
        g.visible_fraction = y.real_or_nan(y.need(o, "visible_fraction", w), w + ".visible_fraction");
        g.attached = y.boolean(y.need(o, "attached", w), w + ".attached");
        gt.objects.push_back(std::move(g));
      }
      if (!out.emplace(t->ns, std::move(gt)).second)
        col_fail(tn, "a second line for timestamp " + format_timestamp(*t));
    } catch (const FormatError& e) {
      const std::string m = e.what();
      const std::string prefix = at + ":1:";
      if (m.rfind(prefix, 0) == 0) throw FormatError(at + ":" + m.substr(prefix.size()));
      throw;
    }
  }
  return out;
}

bool same_camera(const RgbdCameraInfo& a, const RgbdCameraInfo& b) {
  const auto cam = [](const CameraInfo& x, const CameraInfo& y) {
    return x.frame_id == y.frame_id && x.width == y.width && x.height == y.height && x.fx == y.fx && x.fy == y.fy &&
           x.cx == y.cx && x.cy == y.cy && x.distortion == y.distortion;
  };
  const Pose& p = a.X_CD;
  const Pose& q = b.X_CD;
  return cam(a.color, b.color) && cam(a.depth, b.depth) && a.depth_unit_m == b.depth_unit_m &&
         p.position_m.x == q.position_m.x && p.position_m.y == q.position_m.y && p.position_m.z == q.position_m.z &&
         p.orientation.w == q.orientation.w && p.orientation.x == q.orientation.x &&
         p.orientation.y == q.orientation.y && p.orientation.z == q.orientation.z;
}

cv::Mat as_mat(const Image& image) {
  int type = CV_8UC3;
  switch (image.format) {
    case PixelFormat::kGray8:
      type = CV_8UC1;
      break;
    case PixelFormat::kGray16:
      type = CV_16UC1;
      break;
    case PixelFormat::kBgr8:
    case PixelFormat::kRgb8:
      type = CV_8UC3;
      break;
    case PixelFormat::kBgra8:
      type = CV_8UC4;
      break;
    case PixelFormat::kFloat32:
      type = CV_32FC1;
      break;
  }
  // OpenCV takes a non-const pointer; the Mat is only read.
  return cv::Mat(image.height, image.width, type, const_cast<std::uint8_t*>(image.data()), image.stride);
}

Image to_image(const cv::Mat& mat, PixelFormat format, std::string frame_id) {
  Image im;
  im.width = mat.cols;
  im.height = mat.rows;
  im.format = format;
  im.stride = mat.step[0];
  im.frame_id = std::move(frame_id);
  // The buffer's owner is the Mat itself (reference-counted by OpenCV): no copy of the pixels.
  im.buffer = std::shared_ptr<std::uint8_t[]>(mat.data, [keep = mat](std::uint8_t*) mutable { keep.release(); });
  return im;
}

namespace {

void write_bytes_atomically(const fs::path& file, const void* data, std::size_t size) {
  const fs::path temp = file.parent_path() / ("." + file.filename().string() + ".tmp");
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0)
    throw FormatError("cannot write '" + file.string() + "': cannot create '" + temp.string() +
                      "': " + errno_message(errno));
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::size_t left = size;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      ::unlink(temp.c_str());
      throw FormatError("cannot write '" + file.string() + "': " + errno_message(err));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw FormatError("cannot write '" + file.string() + "': " + errno_message(err));
  }
  if (::rename(temp.c_str(), file.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw FormatError("cannot write '" + file.string() + "': rename failed: " + errno_message(err));
  }
}

std::string mat_kind(const cv::Mat& m) {
  const int depth = m.depth();
  const char* bits = depth == CV_8U    ? "8-bit"
                     : depth == CV_16U ? "16-bit"
                     : depth == CV_32F ? "32-bit float"
                                       : "non-8/16-bit";
  return std::string(bits) + " " + std::to_string(m.channels()) + "-channel";
}

cv::Mat read_checked(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw FormatError(file.string() + ": missing");
  cv::Mat m;
  try {
    m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw FormatError(file.string() + ": cannot decode: " + e.what());
  }
  if (m.empty()) throw FormatError(file.string() + ": cannot decode (not a PNG or JPEG image, or truncated)");
  return m;
}

void check_size(const fs::path& file, const cv::Mat& m, int width, int height, const char* which) {
  if (m.cols != width || m.rows != height)
    throw FormatError(file.string() + ": " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                      " px, but camera.yaml gives the " + which + " camera " + std::to_string(width) + "x" +
                      std::to_string(height));
}

}  // namespace

void write_image_file(const fs::path& file, const cv::Mat& mat, const std::vector<int>& params) {
  std::vector<std::uint8_t> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(file.extension().string(), mat, bytes, params);
  } catch (const cv::Exception& e) {
    throw FormatError("cannot write '" + file.string() + "': cannot encode: " + e.what());
  }
  if (!ok) throw FormatError("cannot write '" + file.string() + "': cannot encode");
  write_bytes_atomically(file, bytes.data(), bytes.size());
}

void write_text_file(const fs::path& file, const std::string& text) {
  write_bytes_atomically(file, text.data(), text.size());
}

Image read_color_image(const fs::path& file, int width, int height) {
  const cv::Mat m = read_checked(file);
  if (m.depth() != CV_8U || m.channels() != 3)
    throw FormatError(file.string() + ": a " + mat_kind(m) + " image; colour images must be 8-bit 3-channel (bgr8)");
  check_size(file, m, width, height, "color");
  return to_image(m, PixelFormat::kBgr8, "color");
}

Image read_depth_image(const fs::path& file, int width, int height) {
  const cv::Mat m = read_checked(file);
  if (m.depth() != CV_16U || m.channels() != 1)
    throw FormatError(file.string() + ": a " + mat_kind(m) + " image; depth images must be 16-bit 1-channel PNG");
  check_size(file, m, width, height, "depth");
  return to_image(m, PixelFormat::kGray16, "depth");
}

}  // namespace pipekit::rgbd
