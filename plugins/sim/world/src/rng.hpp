#pragma once
// A small seeded generator (splitmix64) with its own uniform mapping, so that a seed gives the same
// scene on every platform and standard library, bit for bit (std:: distributions are not specified
// that tightly).

#include <cstdint>

namespace pipekit::sim::detail {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed ^ 0x5ca1ab1e0ddba11ULL) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  /// Uniform integer in [0, n), n > 0 (rejection keeps it unbiased).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t x = next();
    while (x >= limit) x = next();
    return x % n;
  }

 private:
  std::uint64_t state_;
};

}  // namespace pipekit::sim::detail
