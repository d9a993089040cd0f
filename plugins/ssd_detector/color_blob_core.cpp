#include "color_blob_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

namespace pipekit::ssd::blob {

const std::array<const char*, kFeatures> kFeatureNames = {"L_mean", "a_mean", "b_mean", "L_std",
                                                          "a_std",  "b_std",  "log_aspect"};

void segment(const cv::Mat& bgr, const TableColor& table, int downscale, int open_px, Segmentation& seg) {
  seg.downscale = std::max(1, downscale);
  if (seg.downscale == 1) bgr.copyTo(seg.small);
  else cv::resize(bgr, seg.small, cv::Size(bgr.cols / seg.downscale, bgr.rows / seg.downscale), 0, 0, cv::INTER_AREA);
  cv::cvtColor(seg.small, seg.hsv_, cv::COLOR_BGR2HSV);

  // The cover's colour in OpenCV's 8-bit HSV (hue 0 ... 180 = degrees / 2).
  cv::Mat ref_bgr(1, 1, CV_8UC3, cv::Scalar(table.bgr[0], table.bgr[1], table.bgr[2]));
  cv::Mat ref_hsv;
  cv::cvtColor(ref_bgr, ref_hsv, cv::COLOR_BGR2HSV);
  const cv::Vec3b ref = ref_hsv.at<cv::Vec3b>(0, 0);
  const int h0 = ref[0];
  const int s0 = ref[1];
  const int htol = static_cast<int>(std::lround(table.hue_tol_deg / 2.0));
  const int stol = static_cast<int>(std::lround(table.sat_tol * 255.0));
  const int vmin = static_cast<int>(std::lround(table.min_value * 255.0));

  seg.table.create(seg.small.size(), CV_8UC1);
  for (int y = 0; y < seg.hsv_.rows; ++y) {
    const auto* p = seg.hsv_.ptr<std::uint8_t>(y);
    auto* t = seg.table.ptr<std::uint8_t>(y);
    for (int x = 0; x < seg.hsv_.cols; ++x, p += 3) {
      int dh = std::abs(static_cast<int>(p[0]) - h0);
      dh = std::min(dh, 180 - dh);
      const bool is_table = dh <= htol && std::abs(static_cast<int>(p[1]) - s0) <= stol && p[2] >= vmin;
      t[x] = is_table ? 255 : 0;
    }
  }

  // The table's outline: the convex hull of the largest cover-coloured region.
  seg.region.create(seg.small.size(), CV_8UC1);
  seg.region.setTo(0);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(seg.table, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  double best = 0;
  int best_i = -1;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    const double a = cv::contourArea(contours[i]);
    if (a > best) {
      best = a;
      best_i = static_cast<int>(i);
    }
  }
  if (best_i >= 0) {
    std::vector<cv::Point> hull;
    cv::convexHull(contours[static_cast<std::size_t>(best_i)], hull);
    cv::fillConvexPoly(seg.region, hull, cv::Scalar(255));
  }
  cv::bitwise_not(seg.table, seg.foreground);
  cv::bitwise_and(seg.foreground, seg.region, seg.foreground);
  if (open_px > 0) {
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * open_px + 1, 2 * open_px + 1));
    cv::morphologyEx(seg.foreground, seg.foreground, cv::MORPH_OPEN, k);
  }
  seg.count = cv::connectedComponentsWithStats(seg.foreground, seg.labels, seg.stats, seg.centroids, 8, CV_32S);
}

bool features(const cv::Mat& small, const cv::Mat& mask, const cv::Rect& box, cv::Mat& lab, Features& out) {
  if (box.area() <= 0 || (box & cv::Rect(0, 0, small.cols, small.rows)) != box || mask.size() != box.size()) return false;
  cv::cvtColor(small(box), lab, cv::COLOR_BGR2Lab);
  double sum[3] = {0, 0, 0};
  double sq[3] = {0, 0, 0};
  std::int64_t n = 0;
  for (int y = 0; y < box.height; ++y) {
    const auto* m = mask.ptr<std::uint8_t>(y);
    const auto* p = lab.ptr<std::uint8_t>(y);
    for (int x = 0; x < box.width; ++x, p += 3) {
      if (m[x] == 0) continue;
      for (int c = 0; c < 3; ++c) {
        sum[c] += p[c];
        sq[c] += static_cast<double>(p[c]) * p[c];
      }
      ++n;
    }
  }
  if (n == 0) return false;
  for (int c = 0; c < 3; ++c) {
    const double m = sum[c] / static_cast<double>(n);
    out[static_cast<std::size_t>(c)] = m;
    out[static_cast<std::size_t>(3 + c)] = std::sqrt(std::max(0.0, sq[c] / static_cast<double>(n) - m * m));
  }
  out[6] = std::log(static_cast<double>(box.height) / box.width);
  return true;
}

double distance2(const Features& f, const ClassStats& c) {
  double d = 0;
  for (int i = 0; i < kFeatures; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double z = (f[k] - c.mean[k]) / std::max(c.stddev[k], 1e-3);
    d += z * z;
  }
  return d;
}

namespace {

template <class T>
T get(const YAML::Node& n, const char* key, const std::string& path, const std::string& where) {
  const YAML::Node v = n[key];
  if (!v) throw std::runtime_error(path + ":" + std::to_string(n.Mark().line + 1) + ": " + where + ": missing '" + key + "'");
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(path + ":" + std::to_string(v.Mark().line + 1) + ": " + where + ": '" + key +
                             "' has the wrong type");
  }
}

Features feature_list(const YAML::Node& n, const char* key, const std::string& path, const std::string& where) {
  const auto v = get<std::vector<double>>(n, key, path, where);
  if (v.size() != kFeatures)
    throw std::runtime_error(path + ":" + std::to_string(n[key].Mark().line + 1) + ": " + where + ": '" + key + "' needs " +
                             std::to_string(kFeatures) + " values, has " + std::to_string(v.size()));
  Features f{};
  std::copy(v.begin(), v.end(), f.begin());
  return f;
}

}  // namespace

StatsFile load_stats(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error("cannot read '" + path + "'");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw std::runtime_error(path + ": not a class-statistics file (a map with table, classes)");
  StatsFile s;
  const YAML::Node t = root["table"];
  if (!t || !t.IsMap()) throw std::runtime_error(path + ": missing 'table' (bgr, hue_tol_deg, sat_tol, min_value)");
  const auto bgr = get<std::vector<double>>(t, "bgr", path, "table");
  if (bgr.size() != 3) throw std::runtime_error(path + ": table: 'bgr' needs 3 values");
  std::copy(bgr.begin(), bgr.end(), s.table.bgr.begin());
  s.table.hue_tol_deg = get<double>(t, "hue_tol_deg", path, "table");
  s.table.sat_tol = get<double>(t, "sat_tol", path, "table");
  s.table.min_value = get<double>(t, "min_value", path, "table");
  s.downscale = get<int>(root, "downscale", path, "file");
  s.open_px = get<int>(root, "open_px", path, "file");
  if (s.downscale < 1 || s.downscale > 16) throw std::runtime_error(path + ": downscale must be 1 ... 16");
  if (s.open_px < 0 || s.open_px > 50) throw std::runtime_error(path + ": open_px must be 0 ... 50");
  const YAML::Node cls = root["classes"];
  if (!cls || !cls.IsSequence() || cls.size() == 0) throw std::runtime_error(path + ": 'classes' must be a non-empty list");
  for (const auto& c : cls) {
    ClassStats cs;
    cs.id = get<int>(c, "id", path, "class");
    cs.label = get<std::string>(c, "label", path, "class " + std::to_string(cs.id));
    const std::string where = "class " + std::to_string(cs.id) + " (" + cs.label + ")";
    cs.samples = get<int>(c, "samples", path, where);
    cs.mean = feature_list(c, "mean", path, where);
    cs.stddev = feature_list(c, "stddev", path, where);
    for (double d : cs.stddev)
      if (!(d > 0)) throw std::runtime_error(path + ":" + std::to_string(c.Mark().line + 1) + ": " + where + ": stddev must be > 0");
    s.classes.push_back(std::move(cs));
  }
  return s;
}

void save_stats(const std::string& path, const StatsFile& s, const std::string& comment) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << comment;
  char buf[256];
  std::snprintf(buf, sizeof buf, "table: {bgr: [%g, %g, %g], hue_tol_deg: %g, sat_tol: %g, min_value: %g}\n", s.table.bgr[0],
                s.table.bgr[1], s.table.bgr[2], s.table.hue_tol_deg, s.table.sat_tol, s.table.min_value);
  out << buf << "downscale: " << s.downscale << "\nopen_px: " << s.open_px << "\nfeatures: [";
  for (int i = 0; i < kFeatures; ++i) out << (i ? ", " : "") << kFeatureNames[static_cast<std::size_t>(i)];
  out << "]\nclasses:\n";
  for (const ClassStats& c : s.classes) {
    out << "  - {id: " << c.id << ", label: " << c.label << ", samples: " << c.samples << ",\n     mean: [";
    for (int i = 0; i < kFeatures; ++i) {
      std::snprintf(buf, sizeof buf, "%s%.4f", i ? ", " : "", c.mean[static_cast<std::size_t>(i)]);
      out << buf;
    }
    out << "],\n     stddev: [";
    for (int i = 0; i < kFeatures; ++i) {
      std::snprintf(buf, sizeof buf, "%s%.4f", i ? ", " : "", c.stddev[static_cast<std::size_t>(i)]);
      out << buf;
    }
    out << "]}\n";
  }
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace pipekit::ssd::blob
