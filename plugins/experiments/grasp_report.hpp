#pragma once
// The grasping experiment's figures and files: success per region (the paper's Table 4) and per object
// (its Table 5), the Wilson score interval of a success rate, failures grouped by reason, the
// localisation error and cycle time of the picks, and the CSV and Markdown files. Plain data and
// functions, no node: grasp_eval collects the trials and calls them.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "grasp_trial.hpp"

namespace pipekit::experiments {

/// A rectangle of the table in the base frame {0} [m]: a grasp region.
struct RegionRect {
  double x_min_m = 0, x_max_m = 0, y_min_m = 0, y_max_m = 0;
  [[nodiscard]] bool contains(double x_m, double y_m, double tolerance_m = 0.0) const {
    return x_m >= x_min_m - tolerance_m && x_m <= x_max_m + tolerance_m && y_m >= y_min_m - tolerance_m &&
           y_m <= y_max_m + tolerance_m;
  }
};

/// The 95 % (or other) Wilson score interval of a binomial proportion, as fractions 0 ... 1.
struct Interval {
  double low = 0, high = 0;
};
/// z = 1.959964: the two-sided 95 % interval. n == 0 gives [0, 1]; successes must be in 0 ... n.
[[nodiscard]] Interval wilson_interval(int successes, int n, double z = 1.959963984540054);

/// Trials, their verdicts and the success rate of one group (a region, an object, all trials).
struct RateStats {
  int key = 0;        ///< the region or class number; 0 for all trials
  std::string label;  ///< the object's label (objects only)
  int trials = 0;
  int successes = 0, failed = 0, skipped = 0, not_detected = 0;
  int knocked_over = 0;
  [[nodiscard]] double rate() const;  ///< successes / trials; NaN when trials == 0
  [[nodiscard]] Interval wilson() const { return wilson_interval(successes, trials); }
};

/// All trials together.
[[nodiscard]] RateStats overall_stats(const std::vector<GraspTrial>& trials);
/// One entry per region 1 ... regions (also those without trials), in order. Trials of other regions
/// are not counted.
[[nodiscard]] std::vector<RateStats> stats_by_region(const std::vector<GraspTrial>& trials, int regions);
/// One entry per class id that has trials, ascending; the label is the first trial's.
[[nodiscard]] std::vector<RateStats> stats_by_object(const std::vector<GraspTrial>& trials);

/// A reason with every number in it replaced by '#': "released 12.5 mm off; 3 frames" ->
/// "released # mm off; # frames". Trials whose reasons differ only in their figures group together.
[[nodiscard]] std::string reason_kind(const std::string& reason);

/// Trials that did not succeed with the same verdict and kind of reason.
struct FailureGroup {
  GraspVerdict verdict = GraspVerdict::kFailed;
  std::string reason;  ///< reason_kind() of their reasons ("" when the protocol gave none)
  int count = 0;
  GraspTrial example;  ///< the first such trial (lowest trial number), with its full reason
};
/// Most frequent first (then by verdict, then by reason).
[[nodiscard]] std::vector<FailureGroup> failures_by_reason(const std::vector<GraspTrial>& trials);

/// Order statistics of the finite values of a sample.
struct SampleStats {
  int n = 0;
  double median = 0, p95 = 0, max = 0;  ///< NaN when n == 0
};
/// The median (the mean of the two middle values for an even n), the 95th percentile (linear between
/// the closest ranks: rank 0.95 (n - 1) of the sorted values) and the maximum; NaN values are ignored.
[[nodiscard]] SampleStats sample_stats(std::vector<double> values);

/// The paper's figures (Huang et al. 2019): 582 of 600 trials, Table 4 (regions 1 ... 6) and Table 5
/// (objects 1 ... 20), in percent as printed.
inline constexpr int kPaperGraspTrials = 600;
inline constexpr int kPaperGraspSuccesses = 582;
[[nodiscard]] std::optional<double> paper_region_rate_pct(int region);
[[nodiscard]] std::optional<double> paper_object_rate_pct(int class_id);
/// The paper's true height [m] of object 1 ... 20 (its Table 3).
[[nodiscard]] std::optional<double> paper_object_height_m(int class_id);
/// Whether `t`'s object is the paper's object of its class: class 1 ... 20 with the paper's height
/// (to 0.5 mm), or any height when true_height_m is not given (<= 0 or NaN).
[[nodiscard]] bool is_paper_object(const GraspTrial& t);

/// What the report is made of.
struct GraspReportInput {
  std::string command;  ///< how the run was made, quoted in the report ("" = left out)
  std::vector<RegionRect> regions;
  std::vector<GraspTrial> trials;    ///< in trial order
  std::uint64_t planned_trials = 0;  ///< GraspTrial::trials of the records (0: not given)
  std::string regions_figure;        ///< file names of the figures beside the report ("" = none)
  std::string objects_figure;
};

/// "97.0" (one decimal); "—" for NaN.
[[nodiscard]] std::string pct_text(double fraction);

/// One row per trial, every field of GraspTrial; positions, errors and heights in mm, the yaw in
/// degrees, the verdict as text; text fields quoted when they hold a comma, quote or line break.
void write_grasp_csv(const std::filesystem::path& file, const std::vector<GraspTrial>& trials);
[[nodiscard]] std::string grasp_csv_header();
[[nodiscard]] std::string grasp_csv_row(const GraspTrial& t);
/// A CSV field: as is, or quoted with its quotes doubled when it holds a comma, quote, CR or LF.
[[nodiscard]] std::string csv_field(const std::string& s);

void write_grasp_markdown(const std::filesystem::path& file, const GraspReportInput& in);
[[nodiscard]] std::string grasp_markdown(const GraspReportInput& in);

}  // namespace pipekit::experiments
