#pragma once
// The colour-blob detector's image processing, shared by the color_blob_detector node and the
// color-blob-stats tool that learns its class statistics from a labelled dataset: both must segment
// and measure blobs in exactly the same way.

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace pipekit::ssd::blob {

/// How the table is told from what stands on it.
struct TableColor {
  std::array<double, 3> bgr{230, 205, 165};  ///< the table cover's colour (the paper's light blue)
  double hue_tol_deg = 12.0;   ///< a table pixel's hue is within this of the cover's [deg, 0 ... 180]
  double sat_tol = 0.18;       ///< ... and its saturation within this (0 ... 1)
  double min_value = 0.35;     ///< ... and its value at least this (shadows are darker, not other hues)
};

/// The segmentation of one frame, at 1/downscale of the image's resolution.
struct Segmentation {
  int downscale = 2;
  cv::Mat small;        ///< the (cropped) image, downscaled, bgr8
  cv::Mat table;        ///< 255 where the table cover is seen
  cv::Mat region;       ///< 255 inside the table's outline (its convex hull)
  cv::Mat foreground;   ///< 255: inside the outline and not the cover
  cv::Mat labels;       ///< connected components of foreground (CV_32S)
  cv::Mat stats;        ///< cv::connectedComponentsWithStats' stats
  cv::Mat centroids;
  int count = 0;        ///< components, including the background (label 0)
  // Work buffers reused from frame to frame.
  cv::Mat hsv_;
};

/// Segments `bgr` (a bgr8 image or a crop of one). The table outline is the convex hull of the
/// largest connected region of cover-coloured pixels; objects are what is inside it and not the
/// cover, cleaned with a `open_px` opening (at the downscaled resolution).
void segment(const cv::Mat& bgr, const TableColor& table, int downscale, int open_px, Segmentation& seg);

/// The features the classes are told apart by: mean and spread of CIE L*a*b* over a blob's pixels, and
/// the box's aspect ratio (height / width, as log).
constexpr int kFeatures = 7;
using Features = std::array<double, kFeatures>;
extern const std::array<const char*, kFeatures> kFeatureNames;

/// The features of the pixels of small(box) where `mask` (the size of the box) is set. `lab` is a
/// work buffer. False when no pixel is set or the box does not lie inside `small`.
bool features(const cv::Mat& small, const cv::Mat& mask, const cv::Rect& box, cv::Mat& lab, Features& out);

/// One class's statistics: per-feature mean and standard deviation (a diagonal Gaussian).
struct ClassStats {
  int id = 0;
  std::string label;
  Features mean{};
  Features stddev{};
  int samples = 0;
};

/// The file color_blob_detector reads (models/color_blob/class_stats.yaml).
struct StatsFile {
  TableColor table;
  int downscale = 2;
  int open_px = 2;
  std::vector<ClassStats> classes;
};
/// Throws std::runtime_error naming the file and what is wrong.
StatsFile load_stats(const std::string& path);
void save_stats(const std::string& path, const StatsFile& s, const std::string& comment);

/// Squared normalised distance of `f` from class `c` (sum over features of ((f − mean) / stddev)²).
double distance2(const Features& f, const ClassStats& c);

}  // namespace pipekit::ssd::blob
