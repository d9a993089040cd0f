#pragma once
// The point-cloud depth sampler's method, without PCL in the interface (PCL's headers are included by
// pcl_sampling.cpp alone): per detection, the organised cloud of the depth points that fall in its box,
// the table plane removed, the object's cluster kept, its vertical axis and top height measured.
// docs/depth.md ("pcl_depth_sampler") describes the method; pcl_depth_sampler is the node.

#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::depth {

/// Where the table plane comes from.
enum class TableSource : std::uint8_t {
  kCalibrated,  ///< z = table_z_m of the robot base, through the calibration's X_BC
  kRansac,      ///< fitted (RANSAC) once per frame to the depth points in a ring around every box
};

struct PclSamplingOptions {
  TableSource table = TableSource::kCalibrated;
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();  ///< kCalibrated: the colour camera in the base
  double table_z_m = 0.0;          ///< kCalibrated: the table top's z in the base [m]
  double depth_offset_m = 0.0;     ///< the calibration's range correction, applied downstream (pixel_to_base)
  bool range_correction = true;    ///< kCalibrated: remove the range offset measured on the table around each box
  double table_margin_mm = 8.0;    ///< points within this of the table plane are the table
  double cluster_tolerance_mm = 15.0;  ///< neighbouring points closer than this are one cluster
  int min_cluster_points = 20;     ///< a smaller largest cluster: no position
  double top_band_mm = 6.0;        ///< points within this below the top form the top face
  int min_top_points = 8;          ///< fewer top-face points: quality "few points"
  double extent_percentile = 0.05; ///< the top face's extent: from this percentile to 1 - it
  double min_elongation = 1.15;    ///< an object this many times longer than wide gives a closing direction across it
  std::vector<std::string> box_labels;  ///< detections of these labels are boxes: no circle fit
  double rim_quantile = 0.15;      ///< other tops: the rims' extent from this quantile of the columns' rims
  double slice_mm = 8.0;           ///< round objects: the side is fitted in horizontal slices this high
  double max_radius_mm = 120.0;    ///< round objects: a larger fitted radius is not a round object
  double max_circle_rms_mm = 3.5;  ///< round objects: the circle fit's residual must be below this
  int ring_px = 20;                ///< width of the ring around each box: its table points fit the plane (kRansac), give the range offset [px]
  double ransac_threshold_mm = 5.0;  ///< kRansac: inlier distance
  int ransac_iterations = 200;     ///< kRansac
  int min_table_points = 30;       ///< kRansac: fewer ring points: no table, no positions;
                                   ///< kCalibrated: fewer table points in a box: no range correction there
  double min_depth_mm = 500.0;     ///< nearer returns are ignored
  double max_depth_mm = 4500.0;    ///< farther returns are ignored
  int registered_step_px = 2;      ///< registered (colour-resolution) depth: every n-th pixel in x and y
};

/// What happened to one box, besides the sample (for tests and reports).
struct SampleDetail {
  int box_points = 0;     ///< valid depth points in the box
  int table_points = 0;   ///< of them, on the table
  int top_points = 0;     ///< cluster points on the top face
  double range_offset_mm = 0.0;  ///< the range offset removed (measured - true, along the ray)
  bool round = false;             ///< the axis is the centre of the side's circles (else the top face's)
  double circle_rms_mm = 0.0;     ///< the circle fit's residual (0: not tried, a box_labels label)
  double circle_radius_mm = 0.0;  ///< its median radius
  double corner_rms_mm = 0.0;     ///< the residual of the best fit of a box's corner (two perpendicular faces)
  double elongation = 0.0;        ///< length over width of the least-area rectangle around its points (not round objects)
  Eigen::Vector3d axis_B = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

/// Samples one frame's detections. Keeps the registration's ray table and scratch buffers between
/// frames (one call at a time). Throws std::invalid_argument with a message for unusable input (a depth
/// image of neither camera's size, bad cameras, detections for another image size).
class PclSampling {
 public:
  PclSampling();
  ~PclSampling();
  PclSampling(const PclSampling&) = delete;
  PclSampling& operator=(const PclSampling&) = delete;

  /// `depth` is either the raw depth image (info.depth's size: points at depth resolution, each knowing
  /// its colour pixel) or depth registered to the colour camera (info.color's size). One sample per
  /// detection, in order, in the colour camera's frame.
  ObjectSamples sample(const Detections& detections, const Image& depth, const RgbdCameraInfo& info,
                       const PclSamplingOptions& options, std::vector<SampleDetail>* details = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pipekit::depth
