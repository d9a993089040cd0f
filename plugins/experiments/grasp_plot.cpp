#include "grasp_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <string>
#include <vector>

#include "report_files.hpp"

namespace pipekit::experiments {
namespace {

const cv::Scalar kBlack(0, 0, 0), kText(40, 40, 40), kGrid(225, 225, 225), kPanel(248, 244, 238), kEdge(90, 90, 90),
    kWhite(255, 255, 255);
// Verdict colours (BGR): green, red, orange, grey.
const cv::Scalar kSuccess(40, 170, 40), kFailed(40, 40, 220), kSkipped(0, 150, 255), kNotDetected(150, 150, 150);
const cv::Scalar kOurs(190, 120, 40), kPaper(30, 30, 160);

void text(cv::Mat& im, const std::string& s, cv::Point at, double scale = 0.5, int thickness = 1,
          const cv::Scalar& colour = kText) {
  cv::putText(im, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

cv::Size text_size(const std::string& s, double scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
}

/// Text centred horizontally on `x`, baseline at `y`.
void text_centred(cv::Mat& im, const std::string& s, int x, int y, double scale = 0.5, int thickness = 1,
                  const cv::Scalar& colour = kText) {
  text(im, s, {x - text_size(s, scale, thickness).width / 2, y}, scale, thickness, colour);
}

/// Text turned a quarter anticlockwise (reading upwards), its end at (x, y_top), centred on x.
void text_vertical(cv::Mat& im, const std::string& s, int x, int y_top, double scale = 0.42) {
  const cv::Size sz = text_size(s, scale, 1);
  cv::Mat strip(sz.height + 8, sz.width + 4, CV_8UC3, kWhite);
  text(strip, s, {2, sz.height + 2}, scale, 1);
  cv::Mat turned;
  cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect to(x - turned.cols / 2, y_top, turned.cols, turned.rows);
  const cv::Rect clipped = to & cv::Rect(0, 0, im.cols, im.rows);
  if (clipped.area() == 0) return;
  turned(cv::Rect(clipped.x - to.x, clipped.y - to.y, clipped.width, clipped.height)).copyTo(im(clipped));
}

cv::Scalar verdict_colour(GraspVerdict v) {
  switch (v) {
    case GraspVerdict::kSuccess:
      return kSuccess;
    case GraspVerdict::kFailed:
      return kFailed;
    case GraspVerdict::kSkipped:
      return kSkipped;
    case GraspVerdict::kNotDetected:
      return kNotDetected;
  }
  return kNotDetected;
}

/// Red (0) ... yellow (0.5) ... green (1), lightened towards white so dots and text stay readable.
cv::Scalar rate_colour(double rate) {
  const double r = std::clamp(rate, 0.0, 1.0);
  // BGR of the saturated ramp.
  const double red = r < 0.5 ? 230 : 230 - (r - 0.5) * 2 * 180;
  const double green = r < 0.5 ? 60 + r * 2 * 150 : 210 - (r - 0.5) * 2 * 30;
  const double blue = 60;
  const double keep = 0.55;  // share of the ramp colour; the rest white
  return {blue * keep + 255 * (1 - keep), green * keep + 255 * (1 - keep), red * keep + 255 * (1 - keep)};
}

const cv::Scalar kNoTrials(232, 232, 232);

/// A rectangle of the table [m], grown by points.
struct Extent {
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  void grow(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    // A placement far off would shrink the table to nothing: beyond 5 m it is drawn at the border.
    x = std::clamp(x, -5.0, 5.0), y = std::clamp(y, -5.0, 5.0);
    xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
  }
  [[nodiscard]] bool valid() const { return xmin <= xmax && ymin <= ymax; }
  [[nodiscard]] Extent padded(double m) const { return {xmin - m, xmax + m, ymin - m, ymax + m}; }
  /// Outwards to multiples of `step`.
  [[nodiscard]] Extent rounded(double step) const {
    return {std::floor(xmin / step + 1e-9) * step, std::ceil(xmax / step - 1e-9) * step,
            std::floor(ymin / step + 1e-9) * step, std::ceil(ymax / step - 1e-9) * step};
  }
};

/// The smallest of 1, 2, 5 x 10^k [m] that divides `span_m` into at most `lines` steps.
double grid_step(double span_m, int lines) {
  for (double s : {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0})
    if (span_m / s <= lines) return s;
  return 5.0;
}

/// The largest equal-scale view of `e` centred in `area`.
TopView fit(const cv::Rect& area, const Extent& e) {
  const double scale = std::min(area.width / (e.xmax - e.xmin), area.height / (e.ymax - e.ymin));
  const int pw = static_cast<int>((e.xmax - e.xmin) * scale), ph = static_cast<int>((e.ymax - e.ymin) * scale);
  return {{area.x + (area.width - pw) / 2, area.y + (area.height - ph) / 2, pw, ph}, e.xmin, e.ymin, scale};
}

/// Grid lines every `step`, labelled every `label_step` on the left and bottom edges; the frame.
void draw_grid(cv::Mat& im, const TopView& v, const Extent& e, double step, double label_step, const char* f,
               double scale) {
  const auto labelled = [&](double g) { return std::abs(g / label_step - std::round(g / label_step)) < 1e-6; };
  for (double g = e.xmin; g <= e.xmax + 1e-9; g += step) {
    const cv::Point a = ipt(v.at(g, e.ymin)), b = ipt(v.at(g, e.ymax));
    cv::line(im, a, b, kGrid, 1);
    if (labelled(g)) text_centred(im, fmt(f, std::abs(g) < 1e-9 ? 0.0 : g), a.x, a.y + 18, scale);
  }
  for (double g = e.ymin; g <= e.ymax + 1e-9; g += step) {
    const cv::Point a = ipt(v.at(e.xmin, g)), b = ipt(v.at(e.xmax, g));
    cv::line(im, a, b, kGrid, 1);
    if (!labelled(g)) continue;
    const std::string s = fmt(f, std::abs(g) < 1e-9 ? 0.0 : g);
    text(im, s, {a.x - 6 - text_size(s, scale, 1).width, a.y + 5}, scale);
  }
  cv::rectangle(im, v.panel, kEdge, 1);
}

cv::Rect region_box(const TopView& v, const RegionRect& r) {
  return {ipt(v.at(r.x_min_m, r.y_max_m)), ipt(v.at(r.x_max_m, r.y_min_m))};
}

/// Black text on a white outline: readable over dots and shading.
void halo_text(cv::Mat& im, const std::string& s, cv::Point at, double scale, int thickness) {
  cv::putText(im, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, kWhite, thickness + 4, cv::LINE_AA);
  cv::putText(im, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, kBlack, thickness, cv::LINE_AA);
}

/// The robot base's origin {0} with its x and y axes (`axis_m` long), when it lies in the view.
void draw_base(cv::Mat& im, const TopView& v, double axis_m, bool label) {
  const cv::Point o = ipt(v.at(0, 0));
  if (!v.panel.contains(o)) return;
  cv::arrowedLine(im, o, ipt(v.at(axis_m, 0)), kBlack, 2, cv::LINE_AA, 0, 0.2);
  cv::arrowedLine(im, o, ipt(v.at(0, axis_m)), kBlack, 2, cv::LINE_AA, 0, 0.2);
  text(im, "x", ipt(v.at(axis_m, 0)) + cv::Point(2, 14), 0.45, 1, kBlack);
  text(im, "y", ipt(v.at(0, axis_m)) + cv::Point(-14, 4), 0.45, 1, kBlack);
  cv::circle(im, o, 6, kBlack, 2, cv::LINE_AA);
  cv::circle(im, o, 2, kBlack, cv::FILLED, cv::LINE_AA);
  text(im, label ? "robot base {0}" : "base {0}", o + cv::Point(8, 20), label ? 0.5 : 0.4, 1, kBlack);
}

std::string count_text(const RateStats& s) { return std::to_string(s.successes) + " of " + std::to_string(s.trials); }

}  // namespace

void write_regions_png(const std::filesystem::path& file, const GraspReportInput& in) {
  cv::Mat im(kRegionsFigureHeight, kRegionsFigureWidth, CV_8UC3, kWhite);
  const RateStats all = overall_stats(in.trials);
  const std::vector<RateStats> regions = stats_by_region(in.trials, static_cast<int>(in.regions.size()));
  text(im,
       "Success by region: " + count_text(all) + " trials" +
           (all.trials > 0 ? " (" + pct_text(all.rate()) + " %)" : std::string()) + ", paper 582 of 600 (97 %)",
       {20, 32}, 0.7, 2);

  // The main view: the regions and every placement, with a margin.
  Extent e;
  for (const RegionRect& r : in.regions) e.grow(r.x_min_m, r.y_min_m), e.grow(r.x_max_m, r.y_max_m);
  for (const GraspTrial& t : in.trials) e.grow(t.x_m, t.y_m);
  if (!e.valid()) e.grow(0, 0), e.grow(1, 1);
  const double step = grid_step(std::max(e.xmax - e.xmin, e.ymax - e.ymin) + 0.04, 12);
  e = e.padded(0.02).rounded(step);
  const TopView v = fit({90, 60, 800, kRegionsFigureHeight - 120}, e);
  cv::rectangle(im, v.panel, kPanel, cv::FILLED);
  draw_grid(im, v, e, step, step, step < 0.1 ? "%.2f" : "%.1f", 0.45);
  text_centred(im, "x [m]", v.panel.x + v.panel.width / 2, v.panel.y + v.panel.height + 44, 0.55);
  text_vertical(im, "y [m]", v.panel.x - 70, v.panel.y + v.panel.height / 2 - 20, 0.55);

  // The regions, shaded by their success rate.
  bool any_empty = false;
  for (const RateStats& r : regions) {
    const cv::Rect box = region_box(v, in.regions[static_cast<std::size_t>(r.key - 1)]);
    any_empty = any_empty || r.trials == 0;
    cv::rectangle(im, box, r.trials > 0 ? rate_colour(r.rate()) : kNoTrials, cv::FILLED);
    cv::rectangle(im, box, kEdge, 2);
  }
  // The regions' number and rate along the top edge, the count and the paper's rate along the bottom
  // edge (placements keep a footprint's distance from the edges), on a white halo.
  for (const RateStats& r : regions) {
    const cv::Rect box = region_box(v, in.regions[static_cast<std::size_t>(r.key - 1)]);
    const int cx = box.x + box.width / 2;
    const double big = std::clamp(std::min(box.width, box.height) / 220.0, 0.4, 1.0);
    const int top = box.y + static_cast<int>(30 * big);
    halo_text(im, std::to_string(r.key), {box.x + 8, top}, 0.95 * big, 2);
    const std::string rate = r.trials > 0 ? pct_text(r.rate()) + " %" : std::string("no trials");
    halo_text(im, rate, {cx - text_size(rate, 0.85 * big, 2).width / 2, top}, 0.85 * big, 2);
    std::string below = r.trials > 0 ? count_text(r) : std::string();
    if (const std::optional<double> pp = paper_region_rate_pct(r.key))
      below += (below.empty() ? "" : ", ") + std::string("paper ") + fmt("%.0f", *pp) + " %";
    if (!below.empty())
      halo_text(im, below,
                {cx - text_size(below, 0.55 * big, 1).width / 2, box.y + box.height - static_cast<int>(10 * big)},
                0.55 * big, 1);
  }
  // Every trial's placement, over the regions' text so that none is hidden (successes first, so the
  // rarer failures stay visible on top).
  std::vector<const GraspTrial*> order;
  for (const GraspTrial& t : in.trials) order.push_back(&t);
  const auto layer = [](GraspVerdict verdict) {
    switch (verdict) {
      case GraspVerdict::kSuccess:
        return 0;
      case GraspVerdict::kNotDetected:
        return 1;
      case GraspVerdict::kSkipped:
        return 2;
      case GraspVerdict::kFailed:
        return 3;
    }
    return 4;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](const GraspTrial* a, const GraspTrial* b) { return layer(a->verdict) < layer(b->verdict); });
  for (const GraspTrial* tp : order) {
    if (!std::isfinite(tp->x_m) || !std::isfinite(tp->y_m)) continue;
    cv::Point p = ipt(v.at(tp->x_m, tp->y_m));
    p.x = std::clamp(p.x, v.panel.x, v.panel.x + v.panel.width);
    p.y = std::clamp(p.y, v.panel.y, v.panel.y + v.panel.height);
    cv::circle(im, p, 4, verdict_colour(tp->verdict), cv::FILLED, cv::LINE_AA);
    cv::circle(im, p, 4, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  draw_base(im, v, 2 * step, true);

  // Legend.
  const int x = 920;
  int y = 90;
  text(im, "trials", {x, y}, 0.6, 2);
  y += 28;
  const struct {
    GraspVerdict verdict;
    const char* name;
    int count;
  } rows[] = {{GraspVerdict::kSuccess, "success", all.successes},
              {GraspVerdict::kFailed, "failed", all.failed},
              {GraspVerdict::kSkipped, "skipped", all.skipped},
              {GraspVerdict::kNotDetected, "not detected", all.not_detected}};
  for (const auto& row : rows) {
    cv::circle(im, {x + 8, y - 5}, 5, verdict_colour(row.verdict), cv::FILLED, cv::LINE_AA);
    cv::circle(im, {x + 8, y - 5}, 5, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
    text(im, std::string(row.name) + " (" + std::to_string(row.count) + ")", {x + 22, y}, 0.5);
    y += 26;
  }
  text(im, "a dot: where the object stood", {x, y}, 0.42);
  y += 40;
  text(im, "region: success rate", {x, y}, 0.6, 2);
  y += 14;
  const int bar_h = 150, bar_w = 26;
  for (int i = 0; i < bar_h; ++i) {
    const double rate = 1.0 - static_cast<double>(i) / (bar_h - 1);
    cv::line(im, {x, y + i}, {x + bar_w, y + i}, rate_colour(rate), 1);
  }
  cv::rectangle(im, {x, y, bar_w, bar_h}, kEdge, 1);
  for (int pct = 0; pct <= 100; pct += 25) {
    const int yy = y + static_cast<int>(std::lround((100 - pct) / 100.0 * (bar_h - 1)));
    cv::line(im, {x + bar_w, yy}, {x + bar_w + 5, yy}, kEdge, 1);
    text(im, std::to_string(pct) + " %", {x + bar_w + 9, yy + 5}, 0.45);
  }
  y += bar_h + 30;
  if (any_empty) {
    cv::rectangle(im, {x, y - 14, bar_w, 18}, kNoTrials, cv::FILLED);
    cv::rectangle(im, {x, y - 14, bar_w, 18}, kEdge, 1);
    text(im, "no trials", {x + bar_w + 9, y}, 0.45);
  }

  // Overview: the robot base {0} and the regions, the main view's extent dashed.
  {
    Extent o;
    o.grow(0, 0);
    for (const RegionRect& r : in.regions) o.grow(r.x_min_m, r.y_min_m), o.grow(r.x_max_m, r.y_max_m);
    const double ostep = grid_step(std::max(o.xmax - o.xmin, o.ymax - o.ymin) + 0.1, 8);
    o = o.padded(0.05).rounded(ostep);
    const int top = 560;
    const TopView ov = fit({x + 34, top, 236, kRegionsFigureHeight - top - 50}, o);
    text(im, "overview [m]: base and regions", {x, ov.panel.y - 12}, 0.5, 1);
    cv::rectangle(im, ov.panel, kPanel, cv::FILLED);
    draw_grid(im, ov, o, ostep, ostep * 2, ostep < 0.1 ? "%.2f" : "%.1f", 0.35);
    for (const RateStats& r : regions) {
      const cv::Rect box = region_box(ov, in.regions[static_cast<std::size_t>(r.key - 1)]);
      cv::rectangle(im, box, r.trials > 0 ? rate_colour(r.rate()) : kNoTrials, cv::FILLED);
      cv::rectangle(im, box, kEdge, 1);
    }
    const cv::Rect view(ipt(ov.at(e.xmin, e.ymax)), ipt(ov.at(e.xmax, e.ymin)));
    for (int i = 0; i < 2 * (view.width + view.height); i += 8) {
      // A dashed outline: every other 4-pixel stretch of the perimeter.
      const auto perimeter = [&](int k) {
        if (k < view.width) return cv::Point(view.x + k, view.y);
        k -= view.width;
        if (k < view.height) return cv::Point(view.x + view.width, view.y + k);
        k -= view.height;
        if (k < view.width) return cv::Point(view.x + view.width - k, view.y + view.height);
        k -= view.width;
        return cv::Point(view.x, view.y + view.height - k);
      };
      cv::line(im, perimeter(i), perimeter(std::min(i + 4, 2 * (view.width + view.height) - 1)), kEdge, 1);
    }
    draw_base(im, ov, 0.1, false);
  }
  write_png(file, im);
}

void write_objects_png(const std::filesystem::path& file, const GraspReportInput& in) {
  cv::Mat im(kObjectsFigureHeight, kObjectsFigureWidth, CV_8UC3, kWhite);
  const std::vector<RateStats> measured = stats_by_object(in.trials);
  const RateStats all = overall_stats(in.trials);
  text(im,
       "Success by object: " + count_text(all) + " trials" +
           (all.trials > 0 ? " (" + pct_text(all.rate()) + " %)" : std::string()) + ", paper Table 5",
       {20, 32}, 0.7, 2);

  // The slots: every measured class, and the paper's 20 when the objects are the paper's.
  bool paper_objects = false;
  for (const GraspTrial& t : in.trials) paper_objects = paper_objects || is_paper_object(t);
  std::set<int> classes;
  for (const RateStats& s : measured) classes.insert(s.key);
  if (paper_objects)
    for (int k = 1; k <= 20; ++k) classes.insert(k);
  if (classes.empty())
    for (int k = 1; k <= 20; ++k) classes.insert(k);
  const auto stats_of = [&](int k) -> const RateStats* {
    for (const RateStats& s : measured)
      if (s.key == k) return &s;
    return nullptr;
  };
  const auto paper_of = [&](int k) -> std::optional<double> {
    for (const GraspTrial& t : in.trials)
      if (t.class_id == k) return is_paper_object(t) ? paper_object_rate_pct(k) : std::nullopt;
    return paper_objects ? paper_object_rate_pct(k) : std::nullopt;
  };

  const cv::Rect plot(80, 90, kObjectsFigureWidth - 110, 360);
  const auto y_of = [&](double pct) {
    return plot.y + plot.height - static_cast<int>(std::lround(pct / 100.0 * plot.height));
  };
  for (int pct = 0; pct <= 100; pct += 10) {
    const int y = y_of(pct);
    cv::line(im, {plot.x, y}, {plot.x + plot.width, y}, pct % 50 == 0 ? cv::Scalar(200, 200, 200) : kGrid, 1);
    cv::line(im, {plot.x - 5, y}, {plot.x, y}, kEdge, 1);
    const std::string s = std::to_string(pct);
    text(im, s, {plot.x - 9 - text_size(s, 0.45, 1).width, y + 5}, 0.45);
  }
  cv::line(im, {plot.x, plot.y}, {plot.x, plot.y + plot.height}, kEdge, 1);
  cv::line(im, {plot.x, plot.y + plot.height}, {plot.x + plot.width, plot.y + plot.height}, kEdge, 1);
  text_vertical(im, "success [%]", 22, plot.y + plot.height / 2 - 50, 0.5);

  const int n = static_cast<int>(classes.size());
  const double slot = static_cast<double>(plot.width) / n;
  const int bar_w = std::max(2, static_cast<int>(slot * 0.7));
  int i = 0;
  for (int k : classes) {
    const int cx = plot.x + static_cast<int>(std::lround(slot * (i + 0.5)));
    ++i;
    const RateStats* s = stats_of(k);
    if (s != nullptr && s->trials > 0) {
      const double pct = s->rate() * 100;
      const int top = y_of(pct);
      if (plot.y + plot.height - top > 0)
        cv::rectangle(im, cv::Point(cx - bar_w / 2, top), cv::Point(cx + bar_w / 2, plot.y + plot.height), kOurs,
                      cv::FILLED);
      const Interval ci = s->wilson();
      const int lo = y_of(ci.low * 100), hi = y_of(ci.high * 100);
      cv::line(im, {cx, lo}, {cx, hi}, kBlack, 1, cv::LINE_AA);
      cv::line(im, {cx - 4, lo}, {cx + 4, lo}, kBlack, 1, cv::LINE_AA);
      cv::line(im, {cx - 4, hi}, {cx + 4, hi}, kBlack, 1, cv::LINE_AA);
      // The value at the bar's foot, clear of the whisker and the paper's marker at its top.
      const double vs = std::min(0.42, slot / 90.0 + 0.1);
      const bool decimal = text_size("100.0", vs, 1).width <= bar_w - 2;
      const std::string value = fmt(decimal ? "%.1f" : "%.0f", pct);
      if (plot.y + plot.height - top > 30)
        text_centred(im, value, cx, plot.y + plot.height - 10, vs, 1, kWhite);
      else
        text_centred(im, value, cx, top - 8, vs, 1, kText);
      text_centred(im, "n " + std::to_string(s->trials), cx, plot.y + plot.height + 36, std::min(0.35, slot / 120.0),
                   1);
    }
    if (const std::optional<double> p = paper_of(k)) {
      const cv::Point m(cx, y_of(*p));
      cv::line(im, m - cv::Point(bar_w / 2 + 4, 0), m + cv::Point(bar_w / 2 + 4, 0), kPaper, 2, cv::LINE_AA);
      cv::drawMarker(im, m, kPaper, cv::MARKER_DIAMOND, 10, 2, cv::LINE_AA);
    }
    text_centred(im, std::to_string(k), cx, plot.y + plot.height + 18, 0.45, 1);
    if (s != nullptr && !s->label.empty()) text_vertical(im, s->label, cx, plot.y + plot.height + 44, 0.4);
  }

  // Legend, above the plot.
  int x = plot.x + 10;
  const int y = 66;
  cv::rectangle(im, {x, y - 12, 22, 14}, kOurs, cv::FILLED);
  text(im, "ours", {x + 30, y}, 0.5);
  x += 90;
  cv::line(im, {x + 10, y - 13}, {x + 10, y + 3}, kBlack, 1, cv::LINE_AA);
  cv::line(im, {x + 6, y - 13}, {x + 14, y - 13}, kBlack, 1, cv::LINE_AA);
  cv::line(im, {x + 6, y + 3}, {x + 14, y + 3}, kBlack, 1, cv::LINE_AA);
  text(im, "95 % Wilson interval", {x + 24, y}, 0.5);
  x += 230;
  cv::line(im, {x, y - 5}, {x + 24, y - 5}, kPaper, 2, cv::LINE_AA);
  cv::drawMarker(im, {x + 12, y - 5}, kPaper, cv::MARKER_DIAMOND, 10, 2, cv::LINE_AA);
  text(im, "paper (Huang et al. 2019, Table 5)", {x + 32, y}, 0.5);
  x += 340;
  text(im, "below: object number, trials, label", {x, y}, 0.45);
  write_png(file, im);
}

}  // namespace pipekit::experiments
