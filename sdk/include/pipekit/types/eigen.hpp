#pragma once
// Conversions between pipekit's plain geometry types and Eigen. Header-only; include it only where
// Eigen is available (Debian: libeigen3-dev).

#include <Eigen/Geometry>

#include "pipekit/types/geometry.hpp"

namespace pipekit {

inline Eigen::Vector3d to_eigen(const Vec3& v) { return {v.x, v.y, v.z}; }
inline Eigen::Quaterniond to_eigen(const Quat& q) { return {q.w, q.x, q.y, q.z}; }
inline Eigen::Isometry3d to_eigen(const Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = to_eigen(p.orientation).normalized().toRotationMatrix();
  X.translation() = to_eigen(p.position_m);
  return X;
}

inline Vec3 to_vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline Quat to_quat(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
inline Pose to_pose(const Eigen::Isometry3d& X) {
  return {to_vec3(X.translation()), to_quat(Eigen::Quaterniond(X.rotation()).normalized())};
}

}  // namespace pipekit
