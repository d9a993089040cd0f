// bench_depth: depth_to_color's registration of one Kinect v2 depth frame (512x424) into the colour
// camera (1920x1080), on a table-top-like scene: a tilted plane ~1.2 m away with 20 boxes on it and
// 3 % missing returns. The Kinect v2 cameras and distortion of configs/cameras/kinect_v2_sim.yaml.
//
//   bench_depth --benchmark_repetitions=10 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "registration.hpp"

namespace {

using pipekit::Image;
using pipekit::PixelFormat;
using pipekit::RgbdCameraInfo;

RgbdCameraInfo kinect() {
  RgbdCameraInfo info;
  info.color = {"color", 1920, 1080, 1059.4, 1068.3, 965.24, 523.77, {0.0, 0.0, 0.0, 0.0, 0.0}};
  info.depth = {"depth", 512, 424, 365.5, 365.5, 254.9, 205.4, {0.0905, -0.268, 0.0, 0.0, 0.0951}};
  info.X_CD.position_m = {-0.052, 0.0002, 0.0006};
  info.X_CD.orientation = {0.9999981, 0.000873, 0.001745, 0.0};
  return info;
}

// Depth along the depth camera's axis of a plane tilted 30 degrees about x (a table seen from above
// and in front), with raised rectangles (objects) and random holes.
Image scene(const RgbdCameraInfo& info) {
  Image im = Image::allocate(info.depth.width, info.depth.height, PixelFormat::kGray16, "depth");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double tilt = 0.5;  // rad
  for (int v = 0; v < im.height; ++v) {
    auto* row = reinterpret_cast<std::uint16_t*>(im.mutable_row(v));
    for (int u = 0; u < im.width; ++u) {
      const double y = (v - info.depth.cy) / info.depth.fy;
      double z = 1200.0 / (1.0 + y * std::tan(tilt));  // plane through (0, 0, 1.2 m)
      const int cell_u = u / 80;
      const int cell_v = v / 70;
      if ((cell_u + cell_v) % 2 == 0 && u % 80 > 20 && v % 70 > 20) z -= 120.0;  // 20-odd objects
      row[u] = uni(rng) < 0.03 ? 0 : static_cast<std::uint16_t>(std::lround(z));
    }
  }
  return im;
}

void BM_RegisterKinectFrame(benchmark::State& state) {
  const RgbdCameraInfo info = kinect();
  const Image depth = scene(info);
  pipekit::depth::DepthRegistration reg;
  reg.set_cameras(info);
  pipekit::depth::RegistrationOptions options;
  options.fill = state.range(0) == 0 ? pipekit::depth::FillMode::kFootprint : pipekit::depth::FillMode::kPoint;
  options.threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    // What the node does per frame: a zero-filled colour-sized output, then the registration.
    Image out = Image::allocate(1920, 1080, PixelFormat::kGray16, "color");
    reg.register_depth(depth, options, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetLabel(std::string(state.range(0) == 0 ? "fill=footprint" : "fill=point") + " threads=" +
                 std::to_string(state.range(1)));
}
BENCHMARK(BM_RegisterKinectFrame)->Args({0, 1})->Args({0, 2})->Args({1, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BuildRayTable(benchmark::State& state) {
  RgbdCameraInfo info = kinect();
  pipekit::depth::DepthRegistration reg;
  for (auto _ : state) {
    info.depth.cx += 1e-9;  // a different camera each time: the table is rebuilt
    reg.set_cameras(info);
  }
}
BENCHMARK(BM_BuildRayTable)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
