#pragma once
// Measures of an object's parts in its own frame O: how far they reach along a horizontal direction
// within a band of heights (the jaws' contact), and the narrowest width at a height.

#include <vector>

#include "pipekit/sim/world.hpp"

namespace pipekit::sim::detail {

struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  bool empty = true;
  [[nodiscard]] double width() const { return empty ? 0.0 : hi - lo; }
};

/// The projection onto the horizontal unit direction (ux, uy) of O of every part that has material in
/// the height band [z_lo, z_hi] (O's z).
[[nodiscard]] Interval extent_along(const std::vector<Primitive>& parts, double ux, double uy, double z_lo,
                                    double z_hi);

/// The smallest width of the parts at height z over all horizontal directions (0.5 degree steps), and
/// the direction's angle from O's x.
[[nodiscard]] double narrowest_width(const std::vector<Primitive>& parts, double z, double* angle_rad = nullptr);

/// Lowest and highest z of the parts in O.
[[nodiscard]] Interval z_range(const std::vector<Primitive>& parts);

}  // namespace pipekit::sim::detail
