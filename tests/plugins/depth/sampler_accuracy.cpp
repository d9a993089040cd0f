// sampler_accuracy: the samplers over the paper's localisation protocol on the simulated cell (every
// depth error on): each of the 20 objects at each of the 4 positions, its ground-truth box as the
// detection; the mean absolute error of x, y (robot base) and of the top height, per sampler.
//
//   sampler_accuracy [pcl params YAML] [seed] [v]      e.g. sampler_accuracy "{top_band_mm: 5}" 1
//
// With --regions N, the grasping experiment's scenes instead: each object at N seeded poses (position
// and yaw) in each of the 6 grasp regions, through pcl_depth_sampler; --objects limits the objects
// (10,11,12,19 are the boxes), --params gives the sampler's parameters.
//
//   sampler_accuracy --regions 10 --objects 10,11,12,19 --params "{calibration: configs/calib/sim_cell.yaml}"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "pipekit/types/eigen.hpp"
#include "sim_cell.hpp"

namespace {

double yaw_deg(const pipekit::Pose& X) {
  const Eigen::Matrix3d R = pipekit::to_eigen(X).linear();
  return std::atan2(R(1, 0), R(0, 0)) * 180.0 / M_PI;
}

/// The grasp-region sweep: per object, the MAE, mean and worst error of x and y.
int regions_sweep(int repeats, const std::vector<int>& objects, const std::string& params, bool verbose) {
  using namespace pipekit::depth::test;
  double all_x = 0, all_y = 0;
  int all_n = 0, all_missing = 0;
  for (int object : objects) {
    double sx = 0, sy = 0, mx = 0, my = 0, bias_x = 0;
    int n = 0, missing = 0;
    for (int region = 1; region <= 6; ++region)
      for (int k = 1; k <= repeats; ++k) {
        const int pose_seed = 1000 * object + 100 * region + k;
        const CellFrame f = render_cell_in_region(object, region, pose_seed, pose_seed);
        const SampleError e = sample_error(f, "pcl_depth_sampler", params);
        if (verbose)
          std::printf("object %2d region %d seed %6d yaw %7.1f  dx %6.2f dy %6.2f dh %6.2f %s\n", object, region,
                      pose_seed, f.truth.objects.empty() ? NAN : yaw_deg(f.truth.objects[0].X_BO), e.dx_mm, e.dy_mm,
                      e.dh_mm, e.reason.c_str());
        if (!e.has_position) {
          ++missing;
          continue;
        }
        ++n;
        sx += std::fabs(e.dx_mm);
        sy += std::fabs(e.dy_mm);
        bias_x += e.dx_mm;
        mx = std::max(mx, std::fabs(e.dx_mm));
        my = std::max(my, std::fabs(e.dy_mm));
      }
    std::printf("object %2d  n %3d (no position %d)  x: MAE %5.2f mean %+5.2f worst %5.2f mm  y: MAE %5.2f worst %5.2f mm\n",
                object, n, missing, n ? sx / n : NAN, n ? bias_x / n : NAN, mx, n ? sy / n : NAN, my);
    all_x += sx;
    all_y += sy;
    all_n += n;
    all_missing += missing;
  }
  std::printf("all        n %3d (no position %d)  x: MAE %5.2f mm  y: MAE %5.2f mm\n", all_n, all_missing,
              all_n ? all_x / all_n : NAN, all_n ? all_y / all_n : NAN);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pipekit::depth::test;
  if (argc > 1 && std::strcmp(argv[1], "--regions") == 0) {
    int repeats = 0;
    std::vector<int> objects;
    std::string params = "{}";
    bool verbose = false;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      const bool has_value = i + 1 < argc;
      if (a == "--regions" && has_value) {
        repeats = std::atoi(argv[++i]);
      } else if (a == "--objects" && has_value) {
        std::stringstream list(argv[++i]);
        for (std::string id; std::getline(list, id, ',');) objects.push_back(std::atoi(id.c_str()));
      } else if (a == "--params" && has_value) {
        params = argv[++i];
      } else if (a == "--verbose") {
        verbose = true;
      } else {
        std::fprintf(stderr, "sampler_accuracy: unknown or incomplete argument '%s'\n", a.c_str());
        return 2;
      }
    }
    if (repeats < 1) {
      std::fprintf(stderr, "sampler_accuracy: --regions needs a number of poses per region, at least 1\n");
      return 2;
    }
    for (int id = 1; objects.empty() && id <= 20; ++id) objects.push_back(id);
    for (int id : objects)
      if (id < 1 || id > 20) {
        std::fprintf(stderr, "sampler_accuracy: --objects: %d is not an object of the paper's 20\n", id);
        return 2;
      }
    return regions_sweep(repeats, objects, params, verbose);
  }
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
