#pragma once
// Shared pieces of the Epson node tests: the shipped model and its kinematics, and poses and joints in
// the units the nodes take.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "pipekit/epson/kinematics.hpp"
#include "pipekit/epson/robot_model.hpp"
#include "pipekit/types/eigen.hpp"
#include "pipekit/types/robot.hpp"

namespace pipekit::epson::test {

inline constexpr double kDeg = std::numbers::pi / 180.0;

inline std::string robot_file() { return std::string(PIPEKIT_ROBOT_CONFIG_DIR) + "/epson_c4_a901s.yaml"; }

inline const Kinematics& kinematics() {
  static const Kinematics kin = [] {
    const ModelLoad load = load_robot_model(robot_file());
    if (!load.ok()) throw std::runtime_error(load.error_text());
    return Kinematics(*load.model);
  }();
  return kin;
}

inline Joints deg(std::vector<double> d) {
  Joints q;
  for (int i = 0; i < 6; ++i) q[i] = d[static_cast<std::size_t>(i)] * kDeg;
  return q;
}

inline std::vector<double> vec(const Joints& q) { return {q.data(), q.data() + 6}; }

inline Joints home() { return deg({0, 0, 0, 0, -90, 0}); }

/// The tool pointing straight down at (x, y, z) in the base.
inline Eigen::Isometry3d tool_down(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

/// The IK solution nearest home for a tool-down pose (the test's own call of the library).
inline Joints joints_for(const Eigen::Isometry3d& X_BT) {
  IkSolutions sol;
  EXPECT_EQ(kinematics().inverse(X_BT, home(), sol), IkStatus::kOk);
  return sol.count > 0 ? sol.chosen().phi : home();
}

inline JointTarget joint_target(std::uint64_t id, const Joints& q, double speed = 0.5, std::string label = "move") {
  return JointTarget{id, vec(q), speed, std::move(label)};
}

inline double max_abs_diff(const std::vector<double>& a, const Joints& b) {
  double m = 0;
  for (int i = 0; i < 6; ++i) m = std::max(m, std::abs(a[static_cast<std::size_t>(i)] - b[i]));
  return m;
}

}  // namespace pipekit::epson::test
