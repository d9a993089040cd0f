#include "pcl_depth_sampler.hpp"

#include <filesystem>
#include <stdexcept>

#include "calibration.hpp"
#include "pipekit/data.hpp"

namespace pipekit::depth {

void PclDepthSampler::configure(Config& cfg) {
  const Params p = cfg.params<Params>();
  if (p.max_depth_mm <= p.min_depth_mm) cfg.fail("max_depth_mm", "must be above min_depth_mm");
  PclSamplingOptions o;
  o.table = p.table == "ransac" ? TableSource::kRansac : TableSource::kCalibrated;
  std::filesystem::path file = p.calibration.value;
  if (file.empty()) {
    file = find_data_file("configs/calib/sim_cell.yaml");
    if (file.empty())
      cfg.fail("calibration", "no calibration file given, and the shipped configs/calib/sim_cell.yaml is not in " +
                                  data_dirs_text());
  }
  try {
    const localiser::CameraCalibration c = localiser::load_camera_calibration(file);
    if (c.camera != "color")
      cfg.fail("calibration", file.string() + ": the calibration is of camera '" + c.camera +
                                  "', the sampler's points are in the colour camera's frame 'color'");
    o.X_BC = c.X_BC;
    o.depth_offset_m = c.depth_offset_m;
  } catch (const localiser::CalibrationError& e) {
    cfg.fail("calibration", e.what());
  }
  o.table_z_m = p.table_z_m;
  o.range_correction = p.range_correction;
  o.table_margin_mm = p.table_margin_mm;
  o.cluster_tolerance_mm = p.cluster_tolerance_mm;
  o.min_cluster_points = static_cast<int>(p.min_cluster_points);
  o.top_band_mm = p.top_band_mm;
  o.min_top_points = static_cast<int>(p.min_top_points);
  o.extent_percentile = p.extent_percentile;
  o.min_elongation = p.min_elongation;
  o.box_labels = p.box_labels;
  o.ring_px = static_cast<int>(p.ring_px);
  o.ransac_threshold_mm = p.ransac_threshold_mm;
  o.ransac_iterations = static_cast<int>(p.ransac_iterations);
  o.min_table_points = static_cast<int>(p.min_table_points);
  o.min_depth_mm = p.min_depth_mm;
  o.max_depth_mm = p.max_depth_mm;
  o.registered_step_px = static_cast<int>(p.registered_step_px);
  options_ = o;
}

Status PclDepthSampler::process(Context& ctx) {
  const Detections& dets = ctx.get(kDetections);
  const Image& depth = ctx.get(kDepth);
  const RgbdCameraInfo& info = ctx.get(kInfo);
  try {
    ctx.emit(kSamples, sampling_.sample(dets, depth, info, options_));
  } catch (const std::invalid_argument& e) {
    return Status::error(e.what());
  }
  return Status::ok();
}

}  // namespace pipekit::depth
