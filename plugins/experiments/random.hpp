#pragma once
// Seeded, order-independent random numbers for the experiments: every draw is a function of its key
// (seed, frame, object, purpose), so a run repeats bit for bit whatever the thread count.

#include <cmath>
#include <cstdint>
#include <numbers>

namespace pipekit::experiments {

[[nodiscard]] constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

/// Uniform in (0, 1), 53 bits, never 0.
[[nodiscard]] inline double uniform(std::uint64_t key) {
  return (static_cast<double>(splitmix64(key) >> 11U) + 0.5) * (1.0 / 9007199254740992.0);
}

/// A standard normal deviate (Box-Muller) keyed by four integers.
[[nodiscard]] inline double normal(std::uint64_t seed, std::uint64_t frame, std::uint64_t object, std::uint64_t k) {
  const std::uint64_t key = splitmix64(splitmix64(splitmix64(seed) ^ frame) ^ object) ^ (k * 2U);
  const double u1 = uniform(key);
  const double u2 = uniform(key + 1U);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace pipekit::experiments
