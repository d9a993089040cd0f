#include "fig10_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "geometry_util.hpp"
#include "report_files.hpp"

namespace pipekit::experiments {
namespace {

// Paper's Fig. 10 colours for positions 1 ... 4: pink, blue, red, green (BGR); others grey.
const std::array<cv::Scalar, 4> kColours = {cv::Scalar(180, 80, 255), cv::Scalar(200, 90, 20), cv::Scalar(40, 40, 220),
                                            cv::Scalar(40, 150, 40)};
const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225), kTable(245, 232, 215), kText(40, 40, 40);

cv::Scalar colour(int position) {
  return position >= 1 && position <= 4 ? kColours[static_cast<std::size_t>(position - 1)] : cv::Scalar(128, 128, 128);
}

void text(cv::Mat& im, const std::string& s, cv::Point at, double scale = 0.45, int thickness = 1) {
  cv::putText(im, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, kText, thickness, cv::LINE_AA);
}

double nice_half_span_mm(double worst_mm) {
  for (double s : {2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0})
    if (worst_mm * 1.15 <= s) return s;
  return 500.0;
}

}  // namespace

void write_fig10_png(const std::filesystem::path& file, const ReportInput& in) {
  constexpr int kW = 1240, kH = 1000;
  cv::Mat im(kH, kW, CV_8UC3, cv::Scalar(255, 255, 255));
  const std::string title =
      "Measured (x) and true (+) positions" + (in.method.empty() ? std::string() : " - " + in.method);
  text(im, title, {20, 30}, 0.7, 2);

  std::vector<std::pair<double, double>> positions;
  for (std::size_t i = 0; i + 1 < in.positions_m.size(); i += 2)
    positions.emplace_back(in.positions_m[i], in.positions_m[i + 1]);
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  const auto grow = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
  };
  for (const auto& [x, y] : positions) grow(x, y);
  for (const TrialResult& t : in.trials) grow(t.true_x_m, t.true_y_m);
  if (xmin > xmax) xmin = 0.4, xmax = 0.9, ymin = 0.1, ymax = 0.8;
  xmin = std::floor(xmin * 10 - 1) / 10, xmax = std::ceil(xmax * 10 + 1) / 10;
  ymin = std::floor(ymin * 10 - 1) / 10, ymax = std::ceil(ymax * 10 + 1) / 10;

  // Overview: the table from above.
  const cv::Rect area(70, 60, kW - 110, 500);
  const double scale = std::min(area.width / (xmax - xmin), area.height / (ymax - ymin));
  const int pw = static_cast<int>((xmax - xmin) * scale), ph = static_cast<int>((ymax - ymin) * scale);
  TopView top{{area.x + (area.width - pw) / 2, area.y, pw, ph}, xmin, ymin, scale};
  cv::rectangle(im, top.panel, kTable, cv::FILLED);
  for (double g = xmin; g <= xmax + 1e-9; g += 0.05) {
    const cv::Point a = ipt(top.at(g, ymin)), b = ipt(top.at(g, ymax));
    cv::line(im, a, b, kGrid, 1);
    if (std::fmod(std::round(g * 100), 10) == 0) text(im, fmt("%.1f", g), {a.x - 12, a.y + 18});
  }
  for (double g = ymin; g <= ymax + 1e-9; g += 0.05) {
    const cv::Point a = ipt(top.at(xmin, g)), b = ipt(top.at(xmax, g));
    cv::line(im, a, b, kGrid, 1);
    if (std::fmod(std::round(g * 100), 10) == 0) text(im, fmt("%.1f", g), {a.x - 34, a.y + 5});
  }
  cv::rectangle(im, top.panel, kBlack, 1);
  text(im, "x [m]", {top.panel.x + top.panel.width - 40, top.panel.y + top.panel.height + 36});
  text(im, "y [m]", {top.panel.x - 60, top.panel.y - 8});
  for (const TrialResult& t : in.trials)
    if (t.frames_xy > 0)
      cv::drawMarker(im, ipt(top.at(t.x_m(), t.y_m())), colour(t.position), cv::MARKER_TILTED_CROSS, 9, 1, cv::LINE_AA);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const cv::Point p = ipt(top.at(positions[i].first, positions[i].second));
    cv::drawMarker(im, p, kBlack, cv::MARKER_CROSS, 18, 2, cv::LINE_AA);
    text(im, std::to_string(i + 1), {p.x + 10, p.y - 10}, 0.55, 2);
  }

  // Legend and the figures beside the overview.
  {
    const Summary sum = summarise(in);
    int y = top.panel.y + 20;
    const int x = 30;
    cv::drawMarker(im, {x + 6, y - 5}, kBlack, cv::MARKER_CROSS, 14, 2, cv::LINE_AA);
    text(im, "true position", {x + 22, y});
    y += 24;
    cv::drawMarker(im, {x + 6, y - 5}, kColours[0], cv::MARKER_TILTED_CROSS, 9, 1, cv::LINE_AA);
    text(im, "measured (a trial's mean)", {x + 22, y});
    y += 40;
    text(im, std::to_string(in.trials.size()) + " trials, MAE [mm]:", {x, y});
    y += 22;
    text(im, "x " + fmt("%.2f", sum.trial_x.mae_mm) + "   (paper 5.2)", {x, y});
    y += 22;
    text(im, "y " + fmt("%.2f", sum.trial_y.mae_mm) + "   (paper 2.8)", {x, y});
    y += 22;
    text(im,
         "height " + (sum.trial_height.n > 0 ? fmt("%.2f", sum.trial_height.mae_mm) : std::string("-")) +
             "   (paper 4.5)",
         {x, y});
  }

  // Each position enlarged.
  const int n = static_cast<int>(std::max<std::size_t>(positions.size(), 1));
  const int zw = std::min(280, (kW - 40) / n - 20);
  for (int i = 0; i < static_cast<int>(positions.size()); ++i) {
    const int p = i + 1;
    double worst_mm = 0.5;
    int count = 0;
    for (const TrialResult& t : in.trials)
      if (t.position == p && t.frames_xy > 0) {
        worst_mm = std::max({worst_mm, std::abs(t.x_m() - positions[static_cast<std::size_t>(i)].first) * 1000,
                             std::abs(t.y_m() - positions[static_cast<std::size_t>(i)].second) * 1000});
        ++count;
      }
    const double half_mm = nice_half_span_mm(worst_mm);
    const cv::Rect panel(30 + i * (zw + 20) + ((kW - 40) - n * (zw + 20)) / 2, 650, zw, zw);
    const double cx = positions[static_cast<std::size_t>(i)].first, cy = positions[static_cast<std::size_t>(i)].second;
    TopView z{panel, cx - half_mm / 1000, cy - half_mm / 1000, zw / (2 * half_mm / 1000)};
    cv::rectangle(im, panel, cv::Scalar(250, 250, 250), cv::FILLED);
    for (int k = -4; k <= 4; ++k) {
      const double g = k * half_mm / 4 / 1000;
      cv::line(im, ipt(z.at(cx + g, cy - half_mm / 1000)), ipt(z.at(cx + g, cy + half_mm / 1000)), kGrid, 1);
      cv::line(im, ipt(z.at(cx - half_mm / 1000, cy + g)), ipt(z.at(cx + half_mm / 1000, cy + g)), kGrid, 1);
    }
    cv::rectangle(im, panel, colour(p), 2);
    for (const TrialResult& t : in.trials)
      if (t.position == p && t.frames_xy > 0)
        cv::drawMarker(im, ipt(z.at(t.x_m(), t.y_m())), colour(p), cv::MARKER_TILTED_CROSS, 9, 1, cv::LINE_AA);
    cv::drawMarker(im, ipt(z.at(cx, cy)), kBlack, cv::MARKER_CROSS, 18, 2, cv::LINE_AA);
    text(im, "position " + std::to_string(p) + " " + xy_text(cx, cy), {panel.x, panel.y - 26}, 0.5, 1);
    text(im, "+/-" + fmt("%.0f", half_mm) + " mm, " + std::to_string(count) + " trials", {panel.x, panel.y - 8});
    text(im, fmt("%.0f", -half_mm), {panel.x - 4, panel.y + panel.height + 16}, 0.4);
    text(im, fmt("+%.0f", half_mm), {panel.x + panel.width - 22, panel.y + panel.height + 16}, 0.4);
    text(im, "x [mm]", {panel.x + panel.width / 2 - 20, panel.y + panel.height + 16}, 0.4);
    text(im, "y", {panel.x + 4, panel.y + 14}, 0.4);
  }

  write_png(file, im);
}

}  // namespace pipekit::experiments
