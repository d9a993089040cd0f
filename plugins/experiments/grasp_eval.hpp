#pragma once

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "grasp_report.hpp"
#include "grasp_trial.hpp"
#include "pipekit/node.hpp"

namespace pipekit::experiments {

/// grasp_eval: scores the grasping experiment, as the paper's Tables 4 and 5 do. It collects one
/// GraspTrial per trial (grasp_protocol's output) and, at the end of the stream, writes into `folder`:
///   <name>.csv          one row per trial: every field of the record, positions and errors in mm
///   <name>.md           the report: success n / N with its 95 % Wilson interval beside the paper's
///                       582 / 600; Table 4 (per region) and Table 5 (per object) with the paper's rates;
///                       failures grouped by verdict and reason with an example trial; the verdicts; the
///                       picks' localisation error (median, p95, max) and cycle time; the figures
///   <name>_regions.png  the table from above: the regions shaded by success, every placement as a dot
///   <name>_objects.png  success per object as bars, the paper's rates as markers
/// and then fails (the run exits non-zero) when `expected_trials` is set and another number of trials
/// came, or when the success rate is below `min_success_rate`: a CI run asserts its results this way.
///
/// Each record is checked as it comes: numbered from 1 and not twice, its region one of regions_m and
/// its placement inside that region (to 1 mm), the verdict consistent with in_bin (success exactly when
/// the object is in the bin). A record that fails a check stops the run with a message naming the
/// trial: the eval and the protocol disagree about the experiment.
///
/// Inputs:
///   trials   experiments/GraspTrial   one per trial (grasp_protocol.trials)
/// Params:
///   folder             path        required     output folder, created if missing (relative to the YAML file)
///   name               string      "grasping"   file name stem
///   command            string      ""           how the run was made, quoted in the report
///   regions_m          float list  the paper scene's six   x_min, x_max, y_min, y_max per region [m], region 1 first
///   expected_trials    int         0            fail unless exactly this many trials; 0: no check
///   min_success_rate   float       -1           fail below this success rate (0 ... 1); -1: no check
/// Example:
///   eval:
///     type: grasp_eval
///     params: {folder: ../../build/experiments/grasping, expected_trials: 600, min_success_rate: 0.9}
///     inputs: {trials: protocol.trials}
class GraspEval final : public Node {
 public:
  struct Params {
    Path folder;
    std::string name = "grasping";
    std::string command;
    /// configs/scenes/paper.yaml's grasp_regions: 2 x 3 rectangles of 0.125 x 0.12 m, numbered along x first.
    std::vector<double> regions_m = {0.45,  0.575, 0.15, 0.27, 0.575, 0.70,  0.15, 0.27, 0.45,  0.575, 0.27, 0.39,
                                     0.575, 0.70,  0.27, 0.39, 0.45,  0.575, 0.39, 0.51, 0.575, 0.70,  0.39, 0.51};
    std::int64_t expected_trials = 0;
    double min_success_rate = -1;
    void visit(ParamVisitor& v) {
      v.field("folder", folder, "output folder; created if missing").required();
      v.field("name", name, "file name stem of the CSV, report and figures");
      v.field("command", command, "how the run was made, quoted in the report");
      v.field("regions_m", regions_m,
              "the grasp regions: x_min, x_max, y_min, y_max per region in the base frame, region 1 first")
          .unit("m");
      v.field("expected_trials", expected_trials, "fail unless exactly this many trials; 0: no check").min(0);
      v.field("min_success_rate", min_success_rate,
              "fail when the share of successful trials is below this (0 ... 1); -1: no check")
          .range(-1, 1);
    }
  };
  static constexpr auto kTrials = Input<GraspTrial>{"trials", "one record per trial of the grasping experiment"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Grasping experiment: success by region and object, CSV, report, figures")
        .input(kTrials);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;
  Status end_of_stream(Context& ctx) override;

 private:
  Params params_;
  std::filesystem::path folder_;
  GraspReportInput data_;
  std::set<std::uint64_t> seen_;
};

}  // namespace pipekit::experiments
