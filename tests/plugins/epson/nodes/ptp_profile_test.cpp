#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "ptp_profile.hpp"

namespace pipekit::epson::test {
namespace {

constexpr std::array<double, 3> kSpeeds{2.0, 4.0, 1.0};  // rad/s

TEST(PtpProfile, LongMoveCruisesAndTakesTauPlusTheRamp) {
  const std::array<double, 3> from{0, 0, 0}, to{1.0, -3.0, 0.5};
  // tau: 1 / (2 * 0.5) = 1, 3 / (4 * 0.5) = 1.5, 0.5 / (1 * 0.5) = 1 -> 1.5 s (joint 2).
  const PtpProfile p = plan_ptp(from, to, kSpeeds, 0.5, 0.2);
  EXPECT_DOUBLE_EQ(p.duration_s, 1.7);
  EXPECT_DOUBLE_EQ(p.accel_s, 0.2);
  EXPECT_DOUBLE_EQ(p.peak_rate(), 1.0 / 1.5);  // joint 2 cruises at 3 * 2/3 = 2 rad/s = 4 * 0.5
  EXPECT_EQ(p.s_at(0.0), 0.0);
  EXPECT_EQ(p.s_at(1.7), 1.0);
  EXPECT_NEAR(p.s_at(0.85), 0.5, 1e-12);  // symmetric
  double prev = 0;
  for (int k = 1; k <= 1700; ++k) {
    const double s = p.s_at(k * 1e-3);
    EXPECT_GE(s, prev);
    EXPECT_LE(s - prev, p.peak_rate() * 1e-3 + 1e-12);
    prev = s;
  }
}

TEST(PtpProfile, ShortMoveIsATriangle) {
  const std::array<double, 3> from{0, 0, 0}, to{0.01, 0, 0};
  // Joint 1 may run at 2 * 0.5 = 1 rad/s: tau = 0.01 s < ramp 0.2 s, so T = 2 sqrt(0.01 * 0.2).
  const PtpProfile p = plan_ptp(from, to, kSpeeds, 0.5, 0.2);
  EXPECT_NEAR(p.duration_s, 2 * std::sqrt(0.002), 1e-15);
  EXPECT_NEAR(p.accel_s, p.duration_s / 2, 1e-15);
  EXPECT_NEAR(p.s_at(p.duration_s / 2), 0.5, 1e-12);
  // The peak speed stays below 1 rad/s; the acceleration is the joint's own, 1 rad/s / 0.2 s.
  EXPECT_LT(0.01 * p.peak_rate(), 1.0);
  EXPECT_NEAR(0.01 * p.peak_rate() / p.accel_s, 1.0 / 0.2, 1e-9);
}

TEST(PtpProfile, ContinuousAtTheSwitchBetweenTheShapes) {
  const std::array<double, 3> from{0, 0, 0};
  const std::array<double, 3> at{0.2 * 2 * 0.5, 0, 0};  // tau exactly the ramp
  EXPECT_NEAR(plan_ptp(from, at, kSpeeds, 0.5, 0.2).duration_s, 0.4, 1e-12);
}

TEST(PtpProfile, NoMotionTakesNoTime) {
  const std::array<double, 3> q{0.3, 0.2, 0.1};
  const PtpProfile p = plan_ptp(q, q, kSpeeds, 0.5, 0.2);
  EXPECT_EQ(p.duration_s, 0.0);
  EXPECT_EQ(p.s_at(0.0), 1.0);
}

}  // namespace
}  // namespace pipekit::epson::test
