// bench_samplers: the perception geometry of one frame with 20 detections, from the camera's images to
// a grasp point per detection in the colour camera's frame (before pixel_to_base's 4x4 transform):
//
//   pcl_depth_sampler     raw 512x424 depth -> projection into the colour camera (the registration this
//                         sampler needs) -> per-box organised clouds -> table, clusters, axis, top
//   center_depth_sampler  (the paper's, the baseline) depth_to_color at fill: footprint (the node's
//                         default, 2 threads) -> the median at each box centre
//
// The frame is the simulated cell's paper scene (20 objects on the 4 x 5 grid, sim_kinect with every
// depth error on, seed 1), rendered once at start-up through the plugins; the detections are the
// ground truth's boxes.
//
//   bench_samplers --benchmark_repetitions=10 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "calibration.hpp"
#include "center_depth_sampler.hpp"
#include "pcl_sampling.hpp"
#include "pipekit/testing/harness.hpp"
#include "registration.hpp"

namespace {

using namespace pipekit;

struct Frame {
  Image depth;
  RgbdCameraInfo info;
  Detections detections;
};

const Frame& frame() {
  static const Frame f = [] {
    const std::string src = PIPEKIT_SOURCE_DIR;
    testing::HarnessOptions o;
    o.resources_yaml = "{world: {type: sim_world, params: {scene: " + src + "/configs/scenes/paper.yaml}}}";
    testing::NodeHarness h("sim_kinect", "{camera: " + src + "/configs/cameras/kinect_v2_sim.yaml, frames: 1, seed: 1}", o);
    if (Status s = h.run(); !s.is_ok()) throw std::runtime_error(s.message());
    Frame r;
    r.depth = h.values<Image>("depth").at(0);
    r.info = h.values<RgbdCameraInfo>("info").at(0);
    const GroundTruth gt = h.values<GroundTruth>("ground_truth").at(0);
    r.detections.frame_id = "color";
    r.detections.image_width = r.info.color.width;
    r.detections.image_height = r.info.color.height;
    for (const GroundTruthObject& g : gt.objects) {
      if (!(g.visible_fraction > 0)) continue;
      Detection d;
      d.class_id = g.class_id;
      d.box = g.box;
      d.score = 1;
      r.detections.items.push_back(d);
    }
    // The paper scene hides one object completely; pad to 20 with a copy of the first box.
    while (r.detections.items.size() < 20) r.detections.items.push_back(r.detections.items.front());
    return r;
  }();
  return f;
}

depth::PclSamplingOptions pcl_options(bool ransac) {
  depth::PclSamplingOptions o;
  const auto c = localiser::load_camera_calibration(std::string(PIPEKIT_SOURCE_DIR) + "/configs/calib/sim_cell.yaml");
  o.X_BC = c.X_BC;
  o.table = ransac ? depth::TableSource::kRansac : depth::TableSource::kCalibrated;
  return o;
}

void BM_PclDepthSampler(benchmark::State& state) {
  const Frame& f = frame();
  const depth::PclSamplingOptions o = pcl_options(state.range(0) == 1);
  depth::PclSampling sampling;
  int good = 0;
  for (auto _ : state) {
    const ObjectSamples s = sampling.sample(f.detections, f.depth, f.info, o);
    good = 0;
    for (const ObjectSample& x : s.items) good += has_position(x.quality);
    benchmark::DoNotOptimize(s.items.data());
  }
  state.SetLabel(std::string(state.range(0) == 1 ? "table: ransac" : "table: calibrated") + ", " +
                 std::to_string(f.detections.items.size()) + " detections, " + std::to_string(good) + " measured");
}
BENCHMARK(BM_PclDepthSampler)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CenterDepthSampler(benchmark::State& state) {
  const Frame& f = frame();
  depth::DepthRegistration reg;
  reg.set_cameras(f.info);
  depth::RegistrationOptions ro;
  ro.fill = state.range(0) == 0 ? depth::FillMode::kFootprint : depth::FillMode::kPoint;
  ro.threads = static_cast<int>(state.range(1));
  const depth::CenterDepthSampler::Params p;
  for (auto _ : state) {
    Image registered = Image::allocate(f.info.color.width, f.info.color.height, PixelFormat::kGray16, "color");
    reg.register_depth(f.depth, ro, registered);
    const ObjectSamples s = depth::sample_box_centres(f.detections, registered, f.info, p);
    benchmark::DoNotOptimize(s.items.data());
  }
  state.SetLabel(std::string("depth_to_color fill: ") + (state.range(0) == 0 ? "footprint" : "point") +
                 ", threads " + std::to_string(state.range(1)) + ", 20 detections");
}
BENCHMARK(BM_CenterDepthSampler)->Args({0, 2})->Args({0, 1})->Args({1, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
