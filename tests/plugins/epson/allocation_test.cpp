// The solve must not allocate: this test binary links allocation_counter.cpp, which replaces the
// global operator new and counts the calls made while a counter is armed.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "allocation_counter.hpp"
#include "test_support.hpp"

namespace pipekit::epson::test {
namespace {

TEST(RealTime, ForwardAndInverseAllocateNothing) {
  const RobotModel model = c4_model();
  const Kinematics kin(model);
  std::mt19937_64 rng(3);
  std::vector<Joints> samples;
  for (int n = 0; n < 2000; ++n) samples.push_back(random_joints(model, rng));
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0.0, 0.0);
  auto sol = std::make_unique<IkSolutions>();

  pipekit::test::AllocationCounter allocations;
  int ok = 0;
  for (const Joints& phi : samples) {
    const Eigen::Isometry3d X = kin.forward(phi);
    ok += kin.inverse(X, phi, *sol) == IkStatus::kOk ? 1 : 0;
    ok += kin.inverse(far, phi, *sol) == IkStatus::kOutOfReach ? 1 : 0;
  }
  EXPECT_EQ(allocations.stop(), 0);
  EXPECT_EQ(ok, 4000);
}

TEST(RealTime, SolveIsNoexcept) {
  const Kinematics kin(c4_model());
  const Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Joints phi = Joints::Zero();
  IkSolutions sol;
  IkBranches raw;
  static_assert(noexcept(kin.inverse(X, phi, sol)));
  static_assert(noexcept(kin.branches(X, phi, raw)));
  static_assert(noexcept(kin.forward(phi)));
  static_assert(noexcept(kin.forward_flange(phi)));
}

}  // namespace
}  // namespace pipekit::epson::test
