#include "jaw_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>

namespace pipekit::gripper {
namespace {

constexpr double kMaxOpeningM = 1.0;  // beyond this the value is almost certainly in mm, not m

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

}  // namespace

std::optional<JawModel> JawModel::make(std::vector<double> angles_deg, std::vector<double> openings_m,
                                       Problem* problem) {
  const auto fail = [&](std::string param, std::string message) -> std::optional<JawModel> {
    if (problem != nullptr) *problem = Problem{std::move(param), std::move(message)};
    return std::nullopt;
  };
  if (angles_deg.size() < 2) {
    return fail("angles_deg",
                "the calibration needs at least two points (angle, opening); got " + std::to_string(angles_deg.size()));
  }
  if (openings_m.size() != angles_deg.size()) {
    return fail("openings_m", "has " + std::to_string(openings_m.size()) + " openings for " +
                                  std::to_string(angles_deg.size()) + " angles in angles_deg; give one per angle");
  }
  for (std::size_t i = 0; i < angles_deg.size(); ++i) {
    const double a = angles_deg[i];
    if (!std::isfinite(a) || a < 0.0 || a > 180.0) {
      return fail("angles_deg",
                  "angle " + number(a) + " (point " + std::to_string(i + 1) + ") is not a servo angle in 0...180 deg");
    }
    if (i > 0 && !(a > angles_deg[i - 1])) {
      return fail("angles_deg", "angles must increase strictly; " + number(a) + " follows " +
                                    number(angles_deg[i - 1]) + " (point " + std::to_string(i + 1) + ")");
    }
  }
  for (std::size_t i = 0; i < openings_m.size(); ++i) {
    const double w = openings_m[i];
    if (!std::isfinite(w) || w < 0.0 || w > kMaxOpeningM) {
      return fail("openings_m", "opening " + number(w) + " m (point " + std::to_string(i + 1) +
                                    ") is not in 0...1 m (openings are in metres)");
    }
  }
  const bool increasing = openings_m[1] > openings_m[0];
  for (std::size_t i = 1; i < openings_m.size(); ++i) {
    const bool up = openings_m[i] > openings_m[i - 1];
    const bool down = openings_m[i] < openings_m[i - 1];
    if ((increasing && !up) || (!increasing && !down)) {
      return fail("openings_m", "openings must grow or shrink strictly with the angle; " + number(openings_m[i]) +
                                    " m at " + number(angles_deg[i]) + " deg follows " + number(openings_m[i - 1]) +
                                    " m at " + number(angles_deg[i - 1]) + " deg");
    }
  }
  return JawModel(std::move(angles_deg), std::move(openings_m));
}

double JawModel::opening_m(double angle_deg) const noexcept {
  if (!(angle_deg > angles_deg_.front())) return openings_m_.front();  // also NaN
  if (angle_deg >= angles_deg_.back()) return openings_m_.back();
  const auto upper = std::upper_bound(angles_deg_.begin(), angles_deg_.end(), angle_deg);
  const std::size_t i = static_cast<std::size_t>(upper - angles_deg_.begin());  // 1 ... size-1
  const double t = (angle_deg - angles_deg_[i - 1]) / (angles_deg_[i] - angles_deg_[i - 1]);
  return openings_m_[i - 1] + t * (openings_m_[i] - openings_m_[i - 1]);
}

double JawModel::max_opening_m() const noexcept { return std::max(openings_m_.front(), openings_m_.back()); }

}  // namespace pipekit::gripper
