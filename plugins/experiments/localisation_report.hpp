#pragma once
// The localisation experiment's records and what is made of them: per-trial results, the paper's
// Table 2 (mean and variance per position) and Table 3 (heights), mean absolute errors, and the
// CSV and Markdown files. Plain data and functions, no node: localisation_eval fills and writes them.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pipekit::experiments {

/// One ground-truth object in one frame, and what the localiser made of it (NaN when nothing).
struct Measurement {
  std::uint64_t frame = 0;
  double time_s = 0.0;
  int trial = 0;     ///< 1-based
  int position = 0;  ///< 1-based index into the positions, 0 = at none of them
  int class_id = 0;
  std::string label;
  double true_x_m = 0, true_y_m = 0, true_height_m = 0;
  double x_m, y_m, z_m, height_m;  ///< measured; NaN when the sample has no position / no height
  std::string quality;             ///< the sample's quality, or "missed"
  int points = 0;
  std::string flag;  ///< empty: a good sample; else why it is flagged
};

/// One trial: one object at one pose over consecutive frames; its measurement is the mean of the
/// frames that have one.
struct TrialResult {
  int index = 0;  ///< 1-based
  int position = 0;
  int class_id = 0;
  std::string label;
  double true_x_m = 0, true_y_m = 0, true_height_m = 0, yaw_deg = 0;
  int frames = 0;         ///< frames of the trial
  int frames_xy = 0;      ///< frames with a position
  int frames_height = 0;  ///< frames with a height
  double sum_x_m = 0, sum_y_m = 0, sum_height_m = 0;
  [[nodiscard]] double x_m() const;  ///< mean; NaN when frames_xy == 0
  [[nodiscard]] double y_m() const;
  [[nodiscard]] double height_m() const;  ///< NaN when frames_height == 0
};

struct ErrorStats {
  int n = 0;
  double mae_mm = 0;   ///< NaN when n == 0
  double max_mm = 0;   ///< largest absolute error, NaN when n == 0
  double mean_mm = 0;  ///< mean signed error (bias)
};

struct PositionStats {
  int position = 0;
  double x_m = 0, y_m = 0;                                            ///< true position
  int trials = 0;                                                     ///< trials with a position
  double mean_x_mm = 0, var_x_mm2 = 0, mean_y_mm = 0, var_y_mm2 = 0;  ///< over the trials (variance n - 1)
  ErrorStats err_x, err_y;
};

struct ObjectStats {
  int class_id = 0;
  std::string label;
  double true_height_mm = 0;
  int trials = 0;             ///< trials with a height
  double mean_height_mm = 0;  ///< NaN when trials == 0
};

struct Summary {
  ErrorStats trial_x, trial_y, trial_height;  ///< over the trials' means
  ErrorStats frame_x, frame_y, frame_height;  ///< over single frames
  std::vector<PositionStats> positions;
  std::vector<ObjectStats> objects;
  std::map<std::string, int> flags;  ///< reason -> frames
  int trials_without_position = 0;
};

struct ReportInput {
  std::string method;               ///< the sampler's name, for titles
  std::string command;              ///< how the run was made, quoted in the report ("" = left out)
  std::vector<double> positions_m;  ///< x, y pairs
  std::vector<Measurement> measurements;
  std::vector<TrialResult> trials;
  std::uint64_t frames = 0;
  int unmatched_detections = 0;     ///< localised objects with no ground-truth object of their class
  double calibration_error_mm = 0;  ///< |X_BC used - true X_BC| translation
  double calibration_error_deg = 0;
  std::string figure_file;  ///< the PNG's file name, beside the report
};

[[nodiscard]] Summary summarise(const ReportInput& in);

/// The paper's Table 2 for position p (1 ... 4), when positions_m's p-th pair is the paper's.
struct PaperPosition {
  double x_mm, y_mm, mean_x_mm, var_x_mm2, mean_y_mm, var_y_mm2;
};
[[nodiscard]] std::optional<PaperPosition> paper_position(int position, double x_m, double y_m);
/// The paper's Table 3 (H_r, H_m) for object k (1 ... 20), when the true height is the paper's.
[[nodiscard]] std::optional<std::pair<double, double>> paper_height(int class_id, double true_height_mm);

void write_measurements_csv(const std::filesystem::path& file, const ReportInput& in);
void write_trials_csv(const std::filesystem::path& file, const ReportInput& in);
void write_markdown(const std::filesystem::path& file, const ReportInput& in, const Summary& s);

}  // namespace pipekit::experiments
