#include "calibration.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string_view>

namespace pipekit::localiser {

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const YAML::Node& at, const std::string& message) {
  const YAML::Mark m = at.Mark();
  std::string where = file.string();
  if (!at.IsNull() || m.line >= 0) {
    if (m.line >= 0) where += ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  }
  throw CalibrationError(where + ": " + message);
}

double number(const std::filesystem::path& file, const YAML::Node& n, const std::string& what) {
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(file, n, what + " must be a number, got '" + (n.IsScalar() ? n.Scalar() : std::string("a list or map")) + "'");
  }
  if (!std::isfinite(v)) fail(file, n, what + " must be finite");
  return v;
}

void check_keys(const std::filesystem::path& file, const YAML::Node& map, std::initializer_list<std::string_view> known,
                const std::string& where) {
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (std::string_view k : known) ok = ok || key == k;
    if (!ok) {
      std::string list;
      for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      fail(file, kv.first, "unknown key '" + key + "' in " + where + " (known: " + list + ")");
    }
  }
}

}  // namespace

CameraCalibration load_camera_calibration(const std::filesystem::path& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw CalibrationError(file.string() + ": cannot open the calibration file");
  } catch (const YAML::ParserException& e) {
    throw CalibrationError(file.string() + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                           ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw CalibrationError(file.string() + ": a calibration file is a map with at least X_BC");
  check_keys(file, root, {"camera", "X_BC", "depth_offset_mm", "source"}, "the calibration");
  CameraCalibration c;
  if (const YAML::Node cam = root["camera"]) c.camera = cam.as<std::string>();
  if (const YAML::Node src = root["source"]) c.source = src.as<std::string>();
  if (const YAML::Node off = root["depth_offset_mm"]) c.depth_offset_m = number(file, off, "depth_offset_mm") * 1e-3;
  const YAML::Node pose = root["X_BC"];
  if (!pose) throw CalibrationError(file.string() + ": missing X_BC (the camera's pose in the robot base)");
  if (!pose.IsMap()) fail(file, pose, "X_BC must be a map {position_m: [x, y, z], rotation: [[...], [...], [...]]}");
  check_keys(file, pose, {"position_m", "rotation"}, "X_BC");
  const YAML::Node pos = pose["position_m"];
  const YAML::Node rot = pose["rotation"];
  if (!pos) fail(file, pose, "X_BC has no position_m");
  if (!rot) fail(file, pose, "X_BC has no rotation");
  if (!pos.IsSequence() || pos.size() != 3) fail(file, pos, "X_BC.position_m must be a list of 3 numbers [m]");
  if (!rot.IsSequence() || rot.size() != 3) fail(file, rot, "X_BC.rotation must be 3 rows of 3 numbers");
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i) {
    const YAML::Node row = rot[static_cast<std::size_t>(i)];
    if (!row.IsSequence() || row.size() != 3) fail(file, row, "X_BC.rotation row " + std::to_string(i + 1) + " must hold 3 numbers");
    for (int j = 0; j < 3; ++j) R(i, j) = number(file, row[static_cast<std::size_t>(j)], "X_BC.rotation");
  }
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (ortho > 1e-6)
    fail(file, rot, "X_BC.rotation is not orthonormal (|R^T R - I| = " + std::to_string(ortho) + ", at most 1e-6)");
  if (R.determinant() < 0) fail(file, rot, "X_BC.rotation is a reflection (determinant -1), not a rotation");
  Eigen::Vector3d t;
  for (int i = 0; i < 3; ++i) t[i] = number(file, pos[static_cast<std::size_t>(i)], "X_BC.position_m");
  c.X_BC.linear() = R;
  c.X_BC.translation() = t;
  return c;
}

}  // namespace pipekit::localiser
