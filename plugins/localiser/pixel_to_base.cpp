#include "pixel_to_base.hpp"

#include <cmath>
#include <limits>

#include "pipekit/data.hpp"
#include "pipekit/types/eigen.hpp"

namespace pipekit::localiser {

void PixelToBase::configure(Config& cfg) {
  const Params p = cfg.params<Params>();
  std::filesystem::path file = p.calibration.value;
  if (file.empty()) {
    file = find_data_file("configs/calib/sim_cell.yaml");
    if (file.empty())
      cfg.fail("calibration", "no calibration file given, and the shipped configs/calib/sim_cell.yaml is not in " +
                                  data_dirs_text());
  }
  try {
    calibration_ = load_camera_calibration(file);
  } catch (const CalibrationError& e) {
    cfg.fail("calibration", e.what());
  }
}

Status PixelToBase::process(Context& ctx) {
  const ObjectSamples& in = ctx.get(kSamples);
  if (in.frame_id != calibration_.camera)
    return Status::error("samples are in frame '" + in.frame_id + "', but the calibration is of camera '" +
                         calibration_.camera + "'");
  LocalisedObjects out;
  out.X_BC = to_pose(calibration_.X_BC);
  out.items.reserve(in.items.size());
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (const ObjectSample& s : in.items) {
    LocalisedObject o;
    o.detection = s.detection;
    o.points = s.points;
    o.quality = s.quality;
    o.reason = s.reason;
    o.height_m = s.top_height_m;
    o.p_B = {kNaN, kNaN, kNaN};
    if (has_position(s.quality)) {
      Eigen::Vector3d p_C = to_eigen(s.p_C);
      const double range = p_C.norm();
      if (!p_C.allFinite() || range <= 0.0) {
        o.quality = SampleQuality::kNoDepth;
        o.reason = "the sampler gave no finite point in front of the camera";
      } else {
        p_C *= (range + calibration_.depth_offset_m) / range;
        o.p_B = to_vec3(calibration_.X_BC * p_C);
        // The closing direction turns with the camera; kept horizontal in the base.
        Eigen::Vector3d a_B = calibration_.X_BC.linear() * to_eigen(s.grasp_axis_C);
        a_B.z() = 0.0;
        if (a_B.allFinite() && a_B.norm() > 1e-6) o.grasp_axis_B = to_vec3(a_B.normalized());
      }
    }
    out.items.push_back(std::move(o));
  }
  ctx.emit(kObjects, std::move(out));
  return Status::ok();
}

}  // namespace pipekit::localiser
