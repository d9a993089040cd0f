// sampler_accuracy: the samplers over the paper's localisation protocol on the simulated cell (every
// depth error on): each of the 20 objects at each of the 4 positions, its ground-truth box as the
// detection; the mean absolute error of x, y (robot base) and of the top height, per sampler.
//
//   sampler_accuracy [pcl params YAML] [seed]     e.g. sampler_accuracy "{top_band_mm: 5}" 1

#include <cmath>
#include <cstdio>
#include <string>

#include "sim_cell.hpp"

int main(int argc, char** argv) {
  using namespace pipekit::depth::test;
  const std::string pcl_params = argc > 1 ? argv[1] : "{}";
  const int seed = argc > 2 ? std::stoi(argv[2]) : 1;
  const bool verbose = argc > 3;
  struct Sum {
    double x = 0, y = 0, h = 0;
    int n = 0, nh = 0, missing = 0;
    double max_x = 0, max_y = 0, max_h = 0;
  };
  Sum pcl, centre;
  auto add = [](Sum& s, const SampleError& e) {
    if (!e.has_position) {
      ++s.missing;
      return;
    }
    ++s.n;
    s.x += std::fabs(e.dx_mm);
    s.y += std::fabs(e.dy_mm);
    s.max_x = std::max(s.max_x, std::fabs(e.dx_mm));
    s.max_y = std::max(s.max_y, std::fabs(e.dy_mm));
    if (std::isfinite(e.dh_mm)) {
      ++s.nh;
      s.h += std::fabs(e.dh_mm);
      s.max_h = std::max(s.max_h, std::fabs(e.dh_mm));
    }
  };
  for (int object = 1; object <= 20; ++object)
    for (int position = 1; position <= 4; ++position) {
      const CellFrame f = render_cell(object, position, seed + 100 * object + position);
      const SampleError p = sample_error(f, "pcl_depth_sampler", pcl_params);
      const SampleError c = sample_error(f, "center_depth_sampler", "{}");
      add(pcl, p);
      add(centre, c);
      if (verbose)
        std::printf("object %2d position %d  pcl dx %6.2f dy %6.2f dh %6.2f %s | centre dx %6.2f dy %6.2f\n", object,
                    position, p.dx_mm, p.dy_mm, p.dh_mm, p.reason.c_str(), c.dx_mm, c.dy_mm);
    }
  auto print = [](const char* name, const Sum& s) {
    std::printf("%-22s n %d (no position %d)  MAE x %.2f mm  y %.2f mm  height %s  (max %.1f, %.1f, %.1f mm)\n", name,
                s.n, s.missing, s.n ? s.x / s.n : NAN, s.n ? s.y / s.n : NAN,
                s.nh ? (std::to_string(s.h / s.nh) + " mm").c_str() : "-", s.max_x, s.max_y, s.max_h);
  };
  print("pcl_depth_sampler", pcl);
  print("center_depth_sampler", centre);
  return 0;
}
