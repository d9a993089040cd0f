#include "intrinsics_calibrator.hpp"

#include <cstdio>

#include "pipekit/calibration/board.hpp"

namespace pipekit::calibration {

void IntrinsicsCalibrator::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  flags_.fix_aspect_ratio = params_.fix_aspect_ratio;
  flags_.fix_principal_point = params_.fix_principal_point;
  flags_.zero_tangent_dist = params_.zero_tangent_dist;
  flags_.fix_k3 = params_.fix_k3;
  if (!params_.reference.value.empty()) {
    try {
      reference_ = load_intrinsics(params_.reference.value, params_.reference_section);
    } catch (const CalibrationInputError& e) {
      cfg.fail("reference", e.what());
    }
  }
}

Status IntrinsicsCalibrator::process(Context& ctx) {
  if (const RgbdCameraInfo* info = ctx.try_get(kInfo)) info_ = params_.info_camera == "depth" ? info->depth : info->color;
  views_.push_back(ctx.get(kView));
  const ChessboardView& v = views_.back();
  if (!v.found) ctx.log(LogLevel::kInfo, v.source + ": skipped: " + v.reason);
  return Status::ok();
}

Status IntrinsicsCalibrator::end_of_stream(Context& ctx) {
  IntrinsicsResult r;
  try {
    r = calibrate_intrinsics(views_, flags_, params_.min_views);
  } catch (const CalibrationInputError& e) {
    return Status::error(std::string("cannot calibrate: ") + e.what());
  }
  std::vector<IntrinsicsComparison> cmp;
  if (reference_) cmp.push_back(compare_intrinsics(r.camera, *reference_, params_.reference.string()));
  if (info_) cmp.push_back(compare_intrinsics(r.camera, *info_, "the camera's published " + params_.info_camera + " intrinsics"));
  try {
    write_intrinsics_report(params_.output.value, r, views_.front().board, flags_, cmp);
  } catch (const CalibrationInputError& e) {
    return Status::error(e.what());
  }
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "%zu views used, %zu skipped: fx %.3f fy %.3f cx %.3f cy %.3f px, k1 %.5f k2 %.5f, RMS %.4f px -> %s",
                r.views.size(), r.skipped.size(), r.camera.fx, r.camera.fy, r.camera.cx, r.camera.cy,
                r.camera.distortion[0], r.camera.distortion[1], r.rms_px, params_.output.string().c_str());
  ctx.log(LogLevel::kInfo, buf);
  for (const IntrinsicsComparison& c : cmp) {
    std::snprintf(buf, sizeof buf, "against %s: fx %+.3f %%, fy %+.3f %%, cx %+.3f %%, cy %+.3f %%", c.reference.c_str(),
                  c.fx_pct, c.fy_pct, c.cx_pct, c.cy_pct);
    ctx.log(LogLevel::kInfo, buf);
    if (params_.max_error_pct > 0 && c.worst_pct() > params_.max_error_pct) {
      std::snprintf(buf, sizeof buf, "the intrinsics differ from %s by %.3f %% (max_error_pct %.3f %%)",
                    c.reference.c_str(), c.worst_pct(), params_.max_error_pct);
      return Status::error(buf);
    }
  }
  ctx.emit(kCamera, r.camera);
  return Status::ok();
}

}  // namespace pipekit::calibration
