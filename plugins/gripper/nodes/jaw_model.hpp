#pragma once
// JawModel: the gripper's finger opening as a function of its servo angle, piecewise linear through
// measured calibration points (docs/gripper.md, "The angle-opening model").
//
// Two points give a linear map, which is what a rack or a parallel linkage driven by the servo gives.
// A gear-and-lever gripper moves its fingertips on arcs, so its opening is closer to a sine of the
// angle; measure the opening at a few more angles and the model follows the curve between them. The
// model never extrapolates: the nodes refuse angle limits the points do not cover.
//
//   auto model = JawModel::make({10, 170}, {0.0, 0.10}, &problem);  // 10 deg closed, 170 deg 0.10 m
//   model->opening_m(90);                                           // 0.05

#include <optional>
#include <string>
#include <vector>

namespace pipekit::gripper {

class JawModel {
 public:
  /// What is wrong with a calibration table: the parameter to blame and why.
  struct Problem {
    std::string param;  ///< "angles_deg" or "openings_m"
    std::string message;
  };

  /// A model through the points (angles_deg[i], openings_m[i]). The table needs at least two points,
  /// as many angles as openings, angles in 0...180 deg strictly increasing, openings in 0...1 m and
  /// strictly monotonic (either way: which way the opening grows depends on how the horn is mounted).
  /// Returns nothing, with *problem filled in, otherwise.
  [[nodiscard]] static std::optional<JawModel> make(std::vector<double> angles_deg, std::vector<double> openings_m,
                                                    Problem* problem);

  /// The opening between the fingers' inner faces at a servo angle [m]; held at the end points
  /// outside the table.
  [[nodiscard]] double opening_m(double angle_deg) const noexcept;

  [[nodiscard]] double min_angle_deg() const noexcept { return angles_deg_.front(); }
  [[nodiscard]] double max_angle_deg() const noexcept { return angles_deg_.back(); }
  /// Whether the table spans [lo_deg, hi_deg].
  [[nodiscard]] bool covers(double lo_deg, double hi_deg) const noexcept {
    return lo_deg >= min_angle_deg() && hi_deg <= max_angle_deg();
  }
  /// The widest opening anywhere in the table [m].
  [[nodiscard]] double max_opening_m() const noexcept;

 private:
  JawModel(std::vector<double> angles_deg, std::vector<double> openings_m)
      : angles_deg_(std::move(angles_deg)), openings_m_(std::move(openings_m)) {}

  std::vector<double> angles_deg_;
  std::vector<double> openings_m_;
};

}  // namespace pipekit::gripper
