#pragma once
// The timing of a synchronised point-to-point joint move: every joint starts and arrives together,
// following one normalised trapezoidal profile s(t) from 0 to 1 (a triangle for short moves).
//
// Each joint i may run at v_i = rated_i * speed_fraction and accelerates to it in ramp_s, so
// a_i = v_i / ramp_s. With tau_i = |dq_i| / v_i and tau = max_i tau_i (the slowest joint):
//   tau >= ramp_s:  T = tau + ramp_s            (accelerate for ramp_s, cruise, brake for ramp_s)
//   tau <  ramp_s:  T = 2 * sqrt(tau * ramp_s)  (accelerate for T/2, brake for T/2)
// Every joint then moves q_i(t) = q0_i + dq_i * s(t); none exceeds its speed or acceleration.

#include <algorithm>
#include <cmath>
#include <span>

namespace pipekit::epson {

struct PtpProfile {
  double duration_s = 0.0;  ///< T
  double accel_s = 0.0;     ///< time spent accelerating (and braking)

  /// Peak of ds/dt [1/s].
  [[nodiscard]] double peak_rate() const noexcept {
    return duration_s > accel_s ? 1.0 / (duration_s - accel_s) : 0.0;
  }
  /// The path parameter at time t, 0 ... 1.
  [[nodiscard]] double s_at(double t) const noexcept {
    if (!(duration_s > 0.0) || t >= duration_s) return 1.0;
    if (t <= 0.0) return 0.0;
    const double v = peak_rate();
    if (t < accel_s) return 0.5 * v / accel_s * t * t;
    if (t <= duration_s - accel_s) return 0.5 * v * accel_s + v * (t - accel_s);
    const double left = duration_s - t;
    return 1.0 - 0.5 * v / accel_s * left * left;
  }
};

/// Plans the move. speeds_rad_s are the rated speeds; speed_fraction in (0, 1]; ramp_s > 0.
[[nodiscard]] inline PtpProfile plan_ptp(std::span<const double> from_rad, std::span<const double> to_rad,
                                         std::span<const double> speeds_rad_s, double speed_fraction,
                                         double ramp_s) noexcept {
  double tau = 0.0;
  const std::size_t n = std::min({from_rad.size(), to_rad.size(), speeds_rad_s.size()});
  for (std::size_t i = 0; i < n; ++i) tau = std::max(tau, std::abs(to_rad[i] - from_rad[i]) / (speeds_rad_s[i] * speed_fraction));
  PtpProfile p;
  if (!(tau > 0.0)) return p;
  if (tau >= ramp_s) {
    p.duration_s = tau + ramp_s;
    p.accel_s = ramp_s;
  } else {
    p.duration_s = 2.0 * std::sqrt(tau * ramp_s);
    p.accel_s = 0.5 * p.duration_s;
  }
  return p;
}

}  // namespace pipekit::epson
