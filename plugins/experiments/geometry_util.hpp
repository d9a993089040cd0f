#pragma once
// Small functions the experiment nodes share: yaw of an upright pose, the paper's positions.

#include <cmath>
#include <string>
#include <vector>

#include "pipekit/types/geometry.hpp"

namespace pipekit::experiments {

/// Yaw about the base's z axis [rad] of an orientation (R = Rz Ry Rx).
[[nodiscard]] inline double yaw_rad(const Quat& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

[[nodiscard]] inline Quat yaw_quat(double yaw) { return {std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)}; }

/// The paper's four localisation positions (x, y) [m], flattened: positions 1 ... 4.
inline const std::vector<double> kPaperPositionsM = {0.8, 0.2, 0.75, 0.35, 0.5, 0.7, 0.6, 0.6};

/// "(0.8, 0.2)" with up to 4 decimals, trailing zeros dropped.
[[nodiscard]] inline std::string xy_text(double x, double y) {
  const auto f = [](double v) {
    std::string s = std::to_string(std::round(v * 1e4) / 1e4);
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  return "(" + f(x) + ", " + f(y) + ")";
}

}  // namespace pipekit::experiments
