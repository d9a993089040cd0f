#pragma once
// Counter-based random numbers: every draw is a hash of (stream key, counter), so a frame's noise does
// not depend on which thread draws which pixel, or in what order.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace pipekit::sim::detail {

/// SplitMix64's finaliser: a bijective mix of 64 bits.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// The key of one stream of draws: (seed, frame, purpose).
constexpr std::uint64_t stream_key(std::uint64_t seed, std::uint64_t frame, std::uint64_t purpose) {
  return mix64(mix64(mix64(seed) ^ (frame * 0xD1B54A32D192ED03ULL)) ^ (purpose * 0xABC98388FB8FAC03ULL));
}

/// Draw number `counter` of a stream: SplitMix64 at position `counter` of the sequence seeded with `key`.
constexpr std::uint64_t draw(std::uint64_t key, std::uint64_t counter) {
  return mix64(key + counter * 0x9E3779B97F4A7C15ULL);
}

/// Uniform in (0, 1) from the top 53 bits.
inline double uniform(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

/// Standard-normal quantiles at (i + 0.5) / 4096: a cheap normal draw from 12 bits, for per-channel
/// colour noise and lateral offsets, where Box-Muller draws would dominate the frame time.
const std::array<float, 4096>& gaussian_table();

/// The same at (i + 0.5) / 65536 (tails to +-4.3 sigma): depth noise, whose statistics are tested.
const std::vector<float>& gaussian_table16();

}  // namespace pipekit::sim::detail
