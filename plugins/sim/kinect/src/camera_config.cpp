#include "pipekit/sim/kinect/camera_config.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string_view>

#include "pipekit/types/eigen.hpp"

namespace pipekit::sim {
namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const {
    std::ostringstream s;
    s << file_;
    if (at.IsDefined() && at.Mark().line >= 0) s << ':' << at.Mark().line + 1 << ':' << at.Mark().column + 1;
    s << ": " << message;
    throw CameraConfigError(s.str());
  }

  /// `map` must be a map whose keys are all in `allowed`.
  void keys(const YAML::Node& map, const std::string& where, std::initializer_list<std::string_view> allowed) const {
    if (!map.IsMap()) fail(map, where + " must be a map");
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      bool known = false;
      for (std::string_view a : allowed) known = known || key == a;
      if (!known) {
        std::string list;
        for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(kv.first, "unknown key '" + key + "' in " + where + " (expected one of: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + " must be a number");
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail(n, what + " must be finite");
      return v;
    } catch (const YAML::Exception&) {
      fail(n, what + " must be a number, not '" + n.Scalar() + "'");
    }
  }
  /// An optional number `key` of `map`, range-checked.
  void number(const YAML::Node& map, const char* key, const std::string& where, double& out, double lo,
              double hi) const {
    const YAML::Node n = map[key];
    if (!n) return;
    const std::string what = where + "." + key;
    const double v = number(n, what);
    if (v < lo || v > hi) {
      std::ostringstream s;
      s << what << " = " << v << " is out of range [" << lo << ", " << hi << "]";
      fail(n, s.str());
    }
    out = v;
  }
  int integer(const YAML::Node& map, const char* key, const std::string& where, int lo, int hi) const {
    const YAML::Node n = map[key];
    const std::string what = where + "." + key;
    if (!n) fail(map, what + " is missing");
    int v = 0;
    try {
      v = n.as<int>();
    } catch (const YAML::Exception&) {
      fail(n, what + " must be an integer, not '" + (n.IsScalar() ? n.Scalar() : std::string("a list or map")) + "'");
    }
    if (v < lo || v > hi) {
      std::ostringstream s;
      s << what << " = " << v << " is out of range [" << lo << ", " << hi << "]";
      fail(n, s.str());
    }
    return v;
  }
  std::vector<double> list(const YAML::Node& n, const std::string& what, std::size_t size) const {
    if (!n.IsSequence() || n.size() != size) fail(n, what + " must be a list of " + std::to_string(size) + " numbers");
    std::vector<double> v;
    for (std::size_t i = 0; i < size; ++i) v.push_back(number(n[i], what + "[" + std::to_string(i) + "]"));
    return v;
  }
  Rgb rgb(const YAML::Node& n, const std::string& what) const {
    const auto v = list(n, what, 3);
    for (double c : v)
      if (c < 0 || c > 255) fail(n, what + " components must be 0 ... 255");
    return {static_cast<std::uint8_t>(v[0]), static_cast<std::uint8_t>(v[1]), static_cast<std::uint8_t>(v[2])};
  }

  CameraInfo camera(const YAML::Node& n, const std::string& name) const {
    if (!n) fail(root_, "'" + name + "' camera is missing");
    keys(n, name, {"width", "height", "fx", "fy", "cx", "cy", "distortion"});
    CameraInfo c;
    c.frame_id = name;
    c.width = integer(n, "width", name, 1, 8192);
    c.height = integer(n, "height", name, 1, 8192);
    for (const char* k : {"fx", "fy", "cx", "cy"})
      if (!n[k]) fail(n, name + "." + k + " is missing");
    c.fx = number(n["fx"], name + ".fx");
    c.fy = number(n["fy"], name + ".fy");
    c.cx = number(n["cx"], name + ".cx");
    c.cy = number(n["cy"], name + ".cy");
    if (c.fx <= 0) fail(n["fx"], name + ".fx must be > 0");
    if (c.fy <= 0) fail(n["fy"], name + ".fy must be > 0");
    if (c.cx < 0 || c.cx > c.width) fail(n["cx"], name + ".cx must lie in the image (0 ... width)");
    if (c.cy < 0 || c.cy > c.height) fail(n["cy"], name + ".cy must lie in the image (0 ... height)");
    if (n["distortion"]) {
      const auto d = list(n["distortion"], name + ".distortion (k1, k2, p1, p2, k3)", 5);
      for (std::size_t i = 0; i < 5; ++i) {
        if (std::abs(d[i]) > 2.0) fail(n["distortion"], name + ".distortion coefficients must be within +-2");
        c.distortion[i] = d[i];
      }
    }
    return c;
  }

  Pose pose(const YAML::Node& n, const std::string& name) const {
    if (!n) fail(root_, "'" + name + "' is missing");
    keys(n, name, {"position_m", "rotation", "quaternion_wxyz"});
    Pose p;
    if (!n["position_m"]) fail(n, name + ".position_m is missing");
    const auto t = list(n["position_m"], name + ".position_m", 3);
    p.position_m = {t[0], t[1], t[2]};
    if (n["rotation"] && n["quaternion_wxyz"]) fail(n, name + ": give either rotation or quaternion_wxyz, not both");
    if (n["rotation"]) {
      const YAML::Node r = n["rotation"];
      if (!r.IsSequence() || r.size() != 3) fail(r, name + ".rotation must be a 3x3 matrix (3 rows of 3 numbers)");
      Eigen::Matrix3d R;
      for (int i = 0; i < 3; ++i) {
        const auto row = list(r[i], name + ".rotation row " + std::to_string(i + 1), 3);
        for (int j = 0; j < 3; ++j) R(i, j) = row[static_cast<std::size_t>(j)];
      }
      const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
      if (orth > 1e-3 || R.determinant() < 0) {
        std::ostringstream s;
        s << name << ".rotation is not a rotation matrix (|R^T R - I| = " << orth << ", det = " << R.determinant()
          << ")";
        fail(r, s.str());
      }
      // Printed matrices carry a few decimals: use the nearest rotation.
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
      const Eigen::Matrix3d Rn = svd.matrixU() * svd.matrixV().transpose();
      p.orientation = to_quat(Eigen::Quaterniond(Rn).normalized());
    } else if (n["quaternion_wxyz"]) {
      const auto q = list(n["quaternion_wxyz"], name + ".quaternion_wxyz", 4);
      const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (std::abs(norm - 1.0) > 1e-3) fail(n["quaternion_wxyz"], name + ".quaternion_wxyz is not a unit quaternion");
      p.orientation = {q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm};
    } else {
      fail(n, name + " needs a rotation (3x3 matrix) or a quaternion_wxyz");
    }
    return p;
  }

  KinectConfig parse(const YAML::Node& root) {
    root_ = root;
    if (!root.IsMap()) fail(root, "a camera file must be a map");
    keys(root, "the camera file",
         {"color", "depth", "X_CD", "X_BC", "depth_unit_m", "depth_noise", "color_model", "background"});
    KinectConfig k;
    k.file = file_;
    k.info.color = camera(root["color"], "color");
    k.info.depth = camera(root["depth"], "depth");
    k.info.X_CD = pose(root["X_CD"], "X_CD");
    k.X_BC = pose(root["X_BC"], "X_BC");
    number(root, "depth_unit_m", "camera", k.info.depth_unit_m, 1e-5, 0.01);
    if (k.info.depth_unit_m != 0.001 && root["depth_unit_m"])
      fail(root["depth_unit_m"], "depth_unit_m: the simulated Kinect writes millimetres (0.001)");
    if (const YAML::Node n = root["depth_noise"]) {
      const std::string w = "depth_noise";
      keys(n, w,
           {"axial_a0_mm", "axial_a1_mm_per_m", "axial_a2_mm_per_m2", "axial_angle_mm", "lateral_sigma_px",
            "flying_edge_mm", "flying_probability", "grazing_start_deg", "grazing_end_deg", "min_signal",
            "specular_saturation_cos", "bias_mm", "bias_mm_per_m", "multipath_max_mm", "multipath_range_m",
            "min_range_m", "max_range_m"});
      DepthNoiseModel& d = k.depth_noise;
      number(n, "axial_a0_mm", w, d.axial_a0_mm, -50, 50);
      number(n, "axial_a1_mm_per_m", w, d.axial_a1_mm_per_m, -50, 50);
      number(n, "axial_a2_mm_per_m2", w, d.axial_a2_mm_per_m2, -50, 50);
      number(n, "axial_angle_mm", w, d.axial_angle_mm, 0, 50);
      number(n, "lateral_sigma_px", w, d.lateral_sigma_px, 0, 5);
      number(n, "flying_edge_mm", w, d.flying_edge_mm, 1, 10000);
      number(n, "flying_probability", w, d.flying_probability, 0, 1);
      number(n, "grazing_start_deg", w, d.grazing_start_deg, 0, 90);
      number(n, "grazing_end_deg", w, d.grazing_end_deg, 0, 90);
      number(n, "min_signal", w, d.min_signal, 0, 100);
      number(n, "specular_saturation_cos", w, d.specular_saturation_cos, 0, 1);
      number(n, "bias_mm", w, d.bias_mm, -100, 100);
      number(n, "bias_mm_per_m", w, d.bias_mm_per_m, -100, 100);
      number(n, "multipath_max_mm", w, d.multipath_max_mm, 0, 200);
      number(n, "multipath_range_m", w, d.multipath_range_m, 0, 1);
      number(n, "min_range_m", w, d.min_range_m, 0.05, 20);
      number(n, "max_range_m", w, d.max_range_m, 0.05, 20);
      if (d.grazing_end_deg <= d.grazing_start_deg)
        fail(n, "depth_noise.grazing_end_deg must be greater than grazing_start_deg");
      if (d.max_range_m <= d.min_range_m) fail(n, "depth_noise.max_range_m must be greater than min_range_m");
      if (d.max_range_m * 1000.0 > 65535.0) fail(n, "depth_noise.max_range_m must fit a 16-bit millimetre image");
    }
    if (const YAML::Node n = root["color_model"]) {
      const std::string w = "color_model";
      keys(n, w,
           {"light_direction_B", "ambient", "diffuse", "specular_exponent", "specular_strength", "noise_sigma",
            "blur_sigma_px"});
      ColorModel& c = k.color;
      if (n["light_direction_B"]) {
        const auto l = list(n["light_direction_B"], w + ".light_direction_B", 3);
        if (std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]) < 1e-9)
          fail(n["light_direction_B"], w + ".light_direction_B must not be zero");
        c.light_direction_B = {l[0], l[1], l[2]};
      }
      number(n, "ambient", w, c.ambient, 0, 1);
      number(n, "diffuse", w, c.diffuse, 0, 2);
      number(n, "specular_exponent", w, c.specular_exponent, 1, 10000);
      number(n, "specular_strength", w, c.specular_strength, 0, 1);
      number(n, "noise_sigma", w, c.noise_sigma, 0, 100);
      number(n, "blur_sigma_px", w, c.blur_sigma_px, 0, 10);
    }
    if (const YAML::Node n = root["background"]) {
      const std::string w = "background";
      keys(n, w, {"floor_below_table_m", "wall_x_m", "floor", "wall", "ir_reflectivity"});
      Background& b = k.background;
      number(n, "floor_below_table_m", w, b.floor_below_table_m, 0.01, 10);
      number(n, "wall_x_m", w, b.wall_x_m, -100, 100);
      number(n, "ir_reflectivity", w, b.ir_reflectivity, 0, 1);
      if (n["floor"]) b.floor = rgb(n["floor"], w + ".floor");
      if (n["wall"]) b.wall = rgb(n["wall"], w + ".wall");
    }
    return k;
  }

 private:
  std::string file_;
  YAML::Node root_;
};

}  // namespace

KinectConfig parse_kinect_config(const std::string& yaml_text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    std::ostringstream s;
    s << name;
    if (e.mark.line >= 0) s << ':' << e.mark.line + 1 << ':' << e.mark.column + 1;
    s << ": malformed YAML: " << e.msg;
    throw CameraConfigError(s.str());
  }
  try {
    return Reader(name).parse(root);
  } catch (const YAML::Exception& e) {  // a conversion the checks above did not foresee
    std::ostringstream s;
    s << name;
    if (e.mark.line >= 0) s << ':' << e.mark.line + 1 << ':' << e.mark.column + 1;
    s << ": " << e.msg;
    throw CameraConfigError(s.str());
  }
}

KinectConfig load_kinect_config(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CameraConfigError(file.string() + ": cannot open the camera file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_kinect_config(text.str(), file.string());
}

}  // namespace pipekit::sim
