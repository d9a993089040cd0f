#include "localisation_report.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>

#include "geometry_util.hpp"
#include "report_files.hpp"

namespace pipekit::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The paper's Table 2 [mm]: true x, y, then mean and variance of x and of y over its 20 objects. Its
// first y row (200 mm) prints 496.3 and 11.7, a copy of the third x row; it is reproduced as printed.
constexpr std::array<PaperPosition, 4> kPaperTable2 = {{
    {800, 200, 794.5, 3.5, 496.3, 11.7},
    {750, 350, 745.4, 3.1, 350.3, 6.4},
    {500, 700, 496.3, 11.7, 695.7, 3.8},
    {600, 600, 600.4, 2.6, 600.1, 3.0},
}};
// The paper's Table 3 [mm]: true height H_r and measured mean H_m of objects 1 ... 20.
constexpr std::array<std::array<double, 2>, 20> kPaperTable3 = {{
    {115.5, 116.9}, {127.5, 133.3}, {133.2, 138.1}, {115.5, 114.6}, {218.5, 211.1}, {227.7, 221.1}, {227.5, 225.4},
    {178.6, 174.5}, {220.5, 213.8}, {146.5, 147.3}, {137.5, 139.6}, {180.0, 167.8}, {162.2, 159.7}, {196.2, 191.1},
    {232.1, 233.6}, {209.3, 200.4}, {182.2, 193.3}, {235.5, 230.7}, {115.6, 117.2}, {121.4, 122.6},
}};
constexpr double kPaperMaeX = 5.2, kPaperMaeY = 2.8, kPaperMaeHeight = 4.5;

struct Acc {
  int n = 0;
  double sum_abs = 0, max_abs = 0, sum = 0;
  void add(double e_mm) {
    if (!std::isfinite(e_mm)) return;
    ++n;
    sum_abs += std::abs(e_mm);
    sum += e_mm;
    max_abs = std::max(max_abs, std::abs(e_mm));
  }
  [[nodiscard]] ErrorStats stats() const {
    if (n == 0) return {0, kNaN, kNaN, kNaN};
    return {n, sum_abs / n, max_abs, sum / n};
  }
};

void mean_var(const std::vector<double>& v, double& mean, double& var) {
  mean = kNaN;
  var = kNaN;
  if (v.empty()) return;
  double s = 0;
  for (double x : v) s += x;
  mean = s / static_cast<double>(v.size());
  if (v.size() < 2) return;
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  var = ss / static_cast<double>(v.size() - 1);
}

}  // namespace

double TrialResult::x_m() const { return frames_xy > 0 ? sum_x_m / frames_xy : kNaN; }
double TrialResult::y_m() const { return frames_xy > 0 ? sum_y_m / frames_xy : kNaN; }
double TrialResult::height_m() const { return frames_height > 0 ? sum_height_m / frames_height : kNaN; }

std::optional<PaperPosition> paper_position(int position, double x_m, double y_m) {
  if (position < 1 || position > 4) return std::nullopt;
  const PaperPosition& p = kPaperTable2[static_cast<std::size_t>(position - 1)];
  if (std::abs(p.x_mm - x_m * 1000) > 0.5 || std::abs(p.y_mm - y_m * 1000) > 0.5) return std::nullopt;
  return p;
}

std::optional<std::pair<double, double>> paper_height(int class_id, double true_height_mm) {
  if (class_id < 1 || class_id > 20) return std::nullopt;
  const auto& h = kPaperTable3[static_cast<std::size_t>(class_id - 1)];
  if (std::abs(h[0] - true_height_mm) > 0.05) return std::nullopt;
  return std::pair{h[0], h[1]};
}

Summary summarise(const ReportInput& in) {
  Summary s;
  Acc tx, ty, th, fx, fy, fh;
  for (const Measurement& m : in.measurements) {
    fx.add((m.x_m - m.true_x_m) * 1000);
    fy.add((m.y_m - m.true_y_m) * 1000);
    fh.add((m.height_m - m.true_height_m) * 1000);
    if (!m.flag.empty()) ++s.flags[m.flag];
  }
  std::set<int> positions, classes;
  for (const TrialResult& t : in.trials) {
    tx.add((t.x_m() - t.true_x_m) * 1000);
    ty.add((t.y_m() - t.true_y_m) * 1000);
    th.add((t.height_m() - t.true_height_m) * 1000);
    if (t.frames_xy == 0) ++s.trials_without_position;
    positions.insert(t.position);
    classes.insert(t.class_id);
  }
  s.trial_x = tx.stats();
  s.trial_y = ty.stats();
  s.trial_height = th.stats();
  s.frame_x = fx.stats();
  s.frame_y = fy.stats();
  s.frame_height = fh.stats();
  for (int p : positions) {
    PositionStats ps;
    ps.position = p;
    std::vector<double> xs, ys;
    Acc ex, ey;
    for (const TrialResult& t : in.trials) {
      if (t.position != p) continue;
      ps.x_m = t.true_x_m;
      ps.y_m = t.true_y_m;
      if (t.frames_xy == 0) continue;
      xs.push_back(t.x_m() * 1000);
      ys.push_back(t.y_m() * 1000);
      ex.add((t.x_m() - t.true_x_m) * 1000);
      ey.add((t.y_m() - t.true_y_m) * 1000);
    }
    if (p > 0 && p * 2 <= static_cast<int>(in.positions_m.size())) {
      ps.x_m = in.positions_m[static_cast<std::size_t>(2 * p - 2)];
      ps.y_m = in.positions_m[static_cast<std::size_t>(2 * p - 1)];
    }
    ps.trials = static_cast<int>(xs.size());
    mean_var(xs, ps.mean_x_mm, ps.var_x_mm2);
    mean_var(ys, ps.mean_y_mm, ps.var_y_mm2);
    ps.err_x = ex.stats();
    ps.err_y = ey.stats();
    s.positions.push_back(ps);
  }
  for (int c : classes) {
    ObjectStats os;
    os.class_id = c;
    std::vector<double> hs;
    for (const TrialResult& t : in.trials) {
      if (t.class_id != c) continue;
      os.label = t.label;
      os.true_height_mm = t.true_height_m * 1000;
      if (t.frames_height > 0) hs.push_back(t.height_m() * 1000);
    }
    double var = 0;
    os.trials = static_cast<int>(hs.size());
    mean_var(hs, os.mean_height_mm, var);
    s.objects.push_back(os);
  }
  return s;
}

void write_measurements_csv(const std::filesystem::path& file, const ReportInput& in) {
  std::ostringstream o;
  o << "method,frame,time_s,trial,position,class_id,label,true_x_m,true_y_m,true_height_m,x_m,y_m,z_m,height_m,"
       "err_x_mm,err_y_mm,err_height_mm,quality,points,flag\n";
  for (const Measurement& m : in.measurements) {
    o << csv_text(in.method) << ',' << m.frame << ',' << csv_num(m.time_s, 6) << ',' << m.trial << ',' << m.position
      << ',' << m.class_id << ',' << csv_text(m.label) << ',' << csv_num(m.true_x_m, 6) << ',' << csv_num(m.true_y_m, 6)
      << ',' << csv_num(m.true_height_m, 6) << ',' << csv_num(m.x_m, 6) << ',' << csv_num(m.y_m, 6) << ','
      << csv_num(m.z_m, 6) << ',' << csv_num(m.height_m, 6) << ',' << csv_num((m.x_m - m.true_x_m) * 1000, 3) << ','
      << csv_num((m.y_m - m.true_y_m) * 1000, 3) << ',' << csv_num((m.height_m - m.true_height_m) * 1000, 3) << ','
      << csv_text(m.quality) << ',' << m.points << ',' << csv_text(m.flag) << '\n';
  }
  write_file_atomically(file, o.str());
}

void write_trials_csv(const std::filesystem::path& file, const ReportInput& in) {
  std::ostringstream o;
  o << "method,trial,position,class_id,label,yaw_deg,true_x_m,true_y_m,true_height_m,frames,frames_xy,"
       "frames_height,x_m,y_m,height_m,err_x_mm,err_y_mm,err_height_mm\n";
  for (const TrialResult& t : in.trials) {
    o << csv_text(in.method) << ',' << t.index << ',' << t.position << ',' << t.class_id << ',' << csv_text(t.label)
      << ',' << csv_num(t.yaw_deg, 3) << ',' << csv_num(t.true_x_m, 6) << ',' << csv_num(t.true_y_m, 6) << ','
      << csv_num(t.true_height_m, 6) << ',' << t.frames << ',' << t.frames_xy << ',' << t.frames_height << ','
      << csv_num(t.x_m(), 6) << ',' << csv_num(t.y_m(), 6) << ',' << csv_num(t.height_m(), 6) << ','
      << csv_num((t.x_m() - t.true_x_m) * 1000, 3) << ',' << csv_num((t.y_m() - t.true_y_m) * 1000, 3) << ','
      << csv_num((t.height_m() - t.true_height_m) * 1000, 3) << '\n';
  }
  write_file_atomically(file, o.str());
}

void write_markdown(const std::filesystem::path& file, const ReportInput& in, const Summary& s) {
  std::ostringstream o;
  const std::string title = in.method.empty() ? std::string("Localisation") : "Localisation: " + in.method;
  o << "# " << title << "\n\n";
  int max_frames = 0, min_frames = 1 << 30;
  for (const TrialResult& t : in.trials) {
    max_frames = std::max(max_frames, t.frames);
    min_frames = std::min(min_frames, t.frames);
  }
  o << in.trials.size() << " trials (" << s.objects.size() << " objects, " << s.positions.size() << " positions), "
    << in.measurements.size() << " measurements in " << in.frames << " frames";
  if (!in.trials.empty())
    o << " ("
      << (min_frames == max_frames ? std::to_string(max_frames)
                                   : std::to_string(min_frames) + " ... " + std::to_string(max_frames))
      << " per trial)";
  o << ". A trial's measurement is the mean of its frames'. Errors are measured minus true: the true "
       "position is the object's axis, the true height its top above the table. The localiser's camera "
       "pose differs from the true one by "
    << num(in.calibration_error_mm, 2) << " mm and " << num(in.calibration_error_deg, 3) << "°.\n\n";
  if (!in.command.empty()) o << "Made by:\n\n```sh\n" << in.command << "\n```\n\n";

  o << "## Mean absolute error [mm]\n\n";
  o << "| | x | y | height |\n|---|---|---|---|\n";
  o << "| **ours, per trial** (mean of its frames) | **" << num(s.trial_x.mae_mm, 2) << "** | **"
    << num(s.trial_y.mae_mm, 2) << "** | **" << num(s.trial_height.mae_mm, 2) << "** |\n";
  o << "| ours, single frames | " << num(s.frame_x.mae_mm, 2) << " | " << num(s.frame_y.mae_mm, 2) << " | "
    << num(s.frame_height.mae_mm, 2) << " |\n";
  o << "| ours, mean error (bias), per trial | " << num(s.trial_x.mean_mm, 2) << " | " << num(s.trial_y.mean_mm, 2)
    << " | " << num(s.trial_height.mean_mm, 2) << " |\n";
  o << "| ours, worst trial | " << num(s.trial_x.max_mm, 2) << " | " << num(s.trial_y.max_mm, 2) << " | "
    << num(s.trial_height.max_mm, 2) << " |\n";
  o << "| paper (Huang et al. 2019) | " << num(kPaperMaeX) << " | " << num(kPaperMaeY) << " | " << num(kPaperMaeHeight)
    << " |\n\n";
  if (s.trial_height.n == 0) o << "No height was measured: the sampler gives no top height (`top_height_m` NaN).\n\n";

  o << "## Table 2: mean and variance per position [mm, mm²]\n\n";
  o << "Over the trials at each position (variance with n − 1). The paper's first y row (200 mm) prints "
       "496.3 / 11.7, a copy of its third x row.\n\n";
  o << "| | true | paper mean | paper variance | ours mean | ours variance | ours MAE | trials |\n";
  o << "|---|---|---|---|---|---|---|---|\n";
  for (int axis = 0; axis < 2; ++axis) {
    for (const PositionStats& p : s.positions) {
      const std::optional<PaperPosition> pp = paper_position(p.position, p.x_m, p.y_m);
      const double truth = (axis == 0 ? p.x_m : p.y_m) * 1000;
      const std::string name = std::string(axis == 0 ? "x" : "y") + ", position " +
                               (p.position > 0 ? std::to_string(p.position) : std::string("—"));
      o << "| " << name << " | " << num(truth) << " | " << (pp ? num(axis == 0 ? pp->mean_x_mm : pp->mean_y_mm) : "—")
        << " | " << (pp ? num(axis == 0 ? pp->var_x_mm2 : pp->var_y_mm2) : "—") << " | "
        << num(axis == 0 ? p.mean_x_mm : p.mean_y_mm) << " | " << num(axis == 0 ? p.var_x_mm2 : p.var_y_mm2, 2) << " | "
        << num(axis == 0 ? p.err_x.mae_mm : p.err_y.mae_mm, 2) << " | " << p.trials << " |\n";
    }
  }
  o << "\n## Table 3: heights [mm]\n\n";
  o << "Ours: the mean over the object's trials.\n\n";
  o << "| object | label | true (H_r) | paper (H_m) | paper error | ours (H_m) | ours error | trials |\n";
  o << "|---|---|---|---|---|---|---|---|\n";
  for (const ObjectStats& ob : s.objects) {
    const auto ph = paper_height(ob.class_id, ob.true_height_mm);
    o << "| " << ob.class_id << " | " << ob.label << " | " << num(ob.true_height_mm) << " | "
      << (ph ? num(ph->second) : "—") << " | " << (ph ? num(ph->second - ph->first) : "—") << " | "
      << num(ob.mean_height_mm) << " | " << num(ob.mean_height_mm - ob.true_height_mm) << " | " << ob.trials << " |\n";
  }
  o << "\n## Flagged samples\n\n";
  if (s.flags.empty() && in.unmatched_detections == 0 && s.trials_without_position == 0) {
    o << "None: every frame of every trial gave a good sample with a position.\n";
  } else {
    o << "| reason | frames |\n|---|---|\n";
    for (const auto& [reason, n] : s.flags) o << "| " << reason << " | " << n << " |\n";
    if (in.unmatched_detections > 0)
      o << "| localised object with no ground-truth object of its class | " << in.unmatched_detections << " |\n";
    o << "\nTrials without any position: " << s.trials_without_position << ".\n";
  }
  if (!in.figure_file.empty()) {
    o << "\n## Figure 10: measured and true positions\n\n";
    o << "![measured (x) and true (+) positions on the table](" << in.figure_file << ")\n\n"
      << "Top: the table seen from above, true positions (+) and each trial's measurement (×), coloured by "
         "position. Below: each position enlarged, the scale in mm.\n";
  }
  write_file_atomically(file, o.str());
}

}  // namespace pipekit::experiments
