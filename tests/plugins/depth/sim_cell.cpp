#include "sim_cell.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "pipekit/testing/harness.hpp"
#include "pipekit/types/eigen.hpp"

namespace pipekit::depth::test {

using pipekit::testing::HarnessOptions;
using pipekit::testing::NodeHarness;

std::string source_file(const std::string& relative) { return std::string(PIPEKIT_SOURCE_DIR) + "/" + relative; }

namespace {

CellFrame render(const std::string& placement, int seed) {
  HarnessOptions o;
  o.resources_yaml =
      "{world: {type: sim_world, params: {scene: " + source_file("configs/scenes/paper.yaml") + ", " + placement + "}}}";
  NodeHarness h("sim_kinect",
                "{camera: " + source_file("configs/cameras/kinect_v2_sim.yaml") + ", frames: 1, seed: " +
                    std::to_string(seed) + "}",
                o);
  const Status s = h.run();
  if (!s.is_ok()) throw std::runtime_error("sim_kinect: " + s.message());
  CellFrame f;
  f.depth = h.values<Image>("depth").at(0);
  f.info = h.values<RgbdCameraInfo>("info").at(0);
  f.truth = h.values<GroundTruth>("ground_truth").at(0);
  f.detections.frame_id = "color";
  f.detections.image_width = f.info.color.width;
  f.detections.image_height = f.info.color.height;
  for (const GroundTruthObject& g : f.truth.objects) {
    if (!(g.visible_fraction > 0)) continue;
    Detection d;
    d.class_id = g.class_id;
    d.label = g.label;
    d.score = 1.0F;
    d.box = g.box;
    f.detections.items.push_back(d);
  }
  return f;
}

}  // namespace

CellFrame render_cell(int object, int position, int seed) {
  return render("placement: paper_position, object: " + std::to_string(object) + ", position: " + std::to_string(position),
                seed);
}

CellFrame render_cell_in_region(int object, int region, int pose_seed, int seed) {
  return render("placement: grasp_region, object: " + std::to_string(object) + ", region: " + std::to_string(region) +
                    ", seed: " + std::to_string(pose_seed),
                seed);
}

SampleError sample_error(const CellFrame& f, const std::string& type, const std::string& params_yaml) {
  const Timestamp ts(1000);
  ObjectSamples samples;
  if (type == "center_depth_sampler") {
    NodeHarness reg("depth_to_color", "{}");
    reg.push("depth", f.depth, ts);
    reg.push("info", f.info, ts);
    if (Status s = reg.run(); !s.is_ok()) throw std::runtime_error("depth_to_color: " + s.message());
    NodeHarness h(type, params_yaml);
    h.push("detections", f.detections, ts);
    h.push("depth", reg.values<Image>("registered").at(0), ts);
    h.push("info", f.info, ts);
    if (Status s = h.run(); !s.is_ok()) throw std::runtime_error(type + ": " + s.message());
    samples = h.values<ObjectSamples>("samples").at(0);
  } else {
    NodeHarness h(type, params_yaml);
    h.push("detections", f.detections, ts);
    h.push("depth", f.depth, ts);
    h.push("info", f.info, ts);
    if (Status s = h.run(); !s.is_ok()) throw std::runtime_error(type + ": " + s.message());
    samples = h.values<ObjectSamples>("samples").at(0);
  }
  SampleError e;
  if (samples.items.empty() || f.truth.objects.empty()) {
    e.reason = "no object";
    return e;
  }
  const ObjectSample& s = samples.items.at(0);
  const GroundTruthObject& g = f.truth.objects.at(0);
  e.reason = s.reason;
  if (!has_position(s.quality)) return e;
  e.has_position = true;
  const Eigen::Vector3d p_B = to_eigen(f.truth.X_BC) * to_eigen(s.p_C);
  e.dx_mm = (p_B.x() - g.X_BO.position_m.x) * 1e3;
  e.dy_mm = (p_B.y() - g.X_BO.position_m.y) * 1e3;
  e.dh_mm = std::isfinite(s.top_height_m) ? (s.top_height_m - g.height_m) * 1e3 : std::numeric_limits<double>::quiet_NaN();
  return e;
}

}  // namespace pipekit::depth::test
