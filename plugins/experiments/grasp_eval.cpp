#include "grasp_eval.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <system_error>

#include "grasp_plot.hpp"

namespace pipekit::experiments {
namespace {

/// A tolerance for placements on a region's edge [m].
constexpr double kRegionToleranceM = 0.001;

std::string g4(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string m3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

std::string region_text(int index, const RegionRect& r) {
  return "region " + std::to_string(index) + " (x " + g4(r.x_min_m) + " ... " + g4(r.x_max_m) + ", y " + g4(r.y_min_m) +
         " ... " + g4(r.y_max_m) + " m)";
}

}  // namespace

void GraspEval::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  const std::vector<double>& q = params_.regions_m;
  if (q.size() % 4 != 0)
    cfg.fail("regions_m", "needs x_min, x_max, y_min, y_max per region: got " + std::to_string(q.size()) +
                              " numbers, not a multiple of 4");
  if (q.empty()) cfg.fail("regions_m", "needs at least one region (x_min, x_max, y_min, y_max)");
  for (std::size_t i = 0; i + 3 < q.size(); i += 4) {
    const int k = static_cast<int>(i / 4) + 1;
    for (std::size_t j = i; j < i + 4; ++j)
      if (!std::isfinite(q[j]))
        cfg.fail("regions_m", "region " + std::to_string(k) + " has a value that is not finite");
    const RegionRect r{q[i], q[i + 1], q[i + 2], q[i + 3]};
    if (!(r.x_min_m < r.x_max_m))
      cfg.fail("regions_m", "region " + std::to_string(k) + ": x_min " + g4(r.x_min_m) + " m is not below x_max " +
                                g4(r.x_max_m) + " m");
    if (!(r.y_min_m < r.y_max_m))
      cfg.fail("regions_m", "region " + std::to_string(k) + ": y_min " + g4(r.y_min_m) + " m is not below y_max " +
                                g4(r.y_max_m) + " m");
    data_.regions.push_back(r);
  }
  const double m = params_.min_success_rate;
  if (m != -1 && !(m >= 0 && m <= 1))
    cfg.fail("min_success_rate", "must be a fraction 0 ... 1, or -1 for no check: got " + g4(m));
  if (params_.name.empty() || params_.name.find('/') != std::string::npos)
    cfg.fail("name", "must be a file name stem without '/', got '" + params_.name + "'");
  folder_ = params_.folder.value;
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (ec || !std::filesystem::is_directory(folder_))
    cfg.fail("folder", "cannot create the folder " + folder_.string() + (ec ? ": " + ec.message() : ""));
  data_.command = params_.command;
  data_.regions_figure = params_.name + "_regions.png";
  data_.objects_figure = params_.name + "_objects.png";
}

Status GraspEval::process(Context& ctx) {
  const GraspTrial& t = ctx.get(kTrials);
  const std::string what = "trial " + std::to_string(t.trial) + " (object " + std::to_string(t.class_id) +
                           (t.label.empty() ? std::string() : " " + t.label) + ", region " + std::to_string(t.region) +
                           "): ";
  if (t.trial == 0) return Status::error(what + "trials are numbered from 1");
  if (!seen_.insert(t.trial).second) return Status::error(what + "this trial number came twice");
  if (t.trials > 0 && t.trial > t.trials)
    return Status::error(what + "its number is beyond the " + std::to_string(t.trials) +
                         " trials it says the protocol runs");
  if (!data_.trials.empty() && t.trials != data_.planned_trials)
    return Status::error(what + "says the protocol runs " + std::to_string(t.trials) + " trials; trial " +
                         std::to_string(data_.trials.front().trial) + " said " + std::to_string(data_.planned_trials));
  if (t.class_id < 1) return Status::error(what + "class_id must be an object number >= 1");
  const int regions = static_cast<int>(data_.regions.size());
  if (t.region < 1 || t.region > regions)
    return Status::error(what + "region " + std::to_string(t.region) + " is not one of 1 ... " +
                         std::to_string(regions) + " (regions_m has " + std::to_string(regions) + ")");
  if (!std::isfinite(t.x_m) || !std::isfinite(t.y_m) || !std::isfinite(t.yaw_rad))
    return Status::error(what + "its placement (x_m, y_m, yaw_rad) is not finite");
  const RegionRect& r = data_.regions[static_cast<std::size_t>(t.region - 1)];
  if (!r.contains(t.x_m, t.y_m, kRegionToleranceM))
    return Status::error(what + "placed at (" + m3(t.x_m) + ", " + m3(t.y_m) + ") m, outside " +
                         region_text(t.region, r) + ": give grasp_eval's regions_m the regions the protocol places in");
  const std::string verdict = to_string(t.verdict);
  if (verdict == "?")
    return Status::error(what + "verdict " + std::to_string(static_cast<int>(t.verdict)) + " is not a known verdict");
  if ((t.verdict == GraspVerdict::kSuccess) != t.in_bin)
    return Status::error(what + "verdict " + verdict + " but in_bin is " + (t.in_bin ? "true" : "false") +
                         ": a trial succeeds exactly when its object ends in the bin");
  if (data_.trials.empty()) data_.planned_trials = t.trials;
  data_.trials.push_back(t);
  return Status::ok();
}

Status GraspEval::end_of_stream(Context& ctx) {
  std::sort(data_.trials.begin(), data_.trials.end(),
            [](const GraspTrial& a, const GraspTrial& b) { return a.trial < b.trial; });
  const std::filesystem::path report = folder_ / (params_.name + ".md");
  try {
    write_grasp_csv(folder_ / (params_.name + ".csv"), data_.trials);
    write_regions_png(folder_ / data_.regions_figure, data_);
    write_objects_png(folder_ / data_.objects_figure, data_);
    write_grasp_markdown(report, data_);
  } catch (const std::exception& e) {
    return Status::error(e.what());
  }
  const RateStats all = overall_stats(data_.trials);
  const Interval ci = all.wilson();
  const std::string counts = std::to_string(all.successes) + " of " + std::to_string(all.trials);
  ctx.log(LogLevel::kInfo, "success " + pct_text(all.rate()) + " % (" + counts + ", 95 % interval " + pct_text(ci.low) +
                               " ... " + pct_text(ci.high) + " %; paper 97 %, 582 of 600); report in " +
                               report.string());
  if (data_.planned_trials > 0 && data_.planned_trials != data_.trials.size())
    ctx.log(LogLevel::kWarning, std::to_string(data_.trials.size()) + " of the " +
                                    std::to_string(data_.planned_trials) +
                                    " trials the protocol planned were received");

  std::string failures;
  const auto add = [&](const std::string& f) { failures += (failures.empty() ? "" : "; ") + f; };
  if (params_.expected_trials > 0 && static_cast<std::int64_t>(data_.trials.size()) != params_.expected_trials)
    add(std::to_string(data_.trials.size()) + " trials were received, expected_trials is " +
        std::to_string(params_.expected_trials));
  if (params_.min_success_rate >= 0) {
    if (all.trials == 0)
      add("no trial was received (min_success_rate is " + g4(params_.min_success_rate * 100) + " %)");
    else if (all.rate() < params_.min_success_rate)
      add("success " + pct_text(all.rate()) + " % (" + counts + ") is below min_success_rate " +
          g4(params_.min_success_rate * 100) + " %");
  }
  if (!failures.empty()) return Status::error(failures);
  return Status::ok();
}

}  // namespace pipekit::experiments
