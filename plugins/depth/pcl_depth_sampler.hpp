#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pcl_sampling.hpp"
#include "pipekit/node.hpp"
#include "pipekit/params.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::depth {

/// pcl_depth_sampler: the point-cloud sampler, a drop-in for center_depth_sampler (same ports, same
/// output). Per detection: the organised PCL cloud of the depth points that fall in its box, the table
/// plane removed (the calibrated table, or a RANSAC fit), the largest Euclidean cluster kept as the
/// object; its top height is the robust height of its highest points above the table, its vertical
/// axis the midpoint of its top face's extent in the table plane. p_C is the point on that axis half-way
/// up the object, in the colour camera's frame, so that pixel_to_base gives the object's axis in the
/// base. With the calibrated table the ToF range offset is measured on the table around each box and
/// removed. docs/depth.md ("pcl_depth_sampler") describes the method and its accuracy.
///
/// Inputs (paired by timestamp):
///   detections  pipekit/Detections      boxes in the colour image
///   depth       pipekit/Image           gray16: the raw depth image (info.depth's size; recommended: points at
///                                       depth resolution, no registration needed) or depth registered to the
///                                       colour camera (info.color's size, depth_to_color.registered)
///   info        pipekit/RgbdCameraInfo  both cameras, X_CD, the depth unit
/// Outputs:
///   samples     pipekit/ObjectSamples   one per detection, in order: p_C on the object's axis, top_height_m
/// Params:
///   table                 string  calibrated   calibrated: z = table_z_m of the base through the calibration file;
///                                              ransac: a plane fitted to the depth around the boxes
///   calibration           path    configs/calib/sim_cell.yaml  the file pixel_to_base reads (X_BC, depth_offset_mm)
///   table_z_m             float   0 [m]        the table top in the base (table: calibrated)
///   range_correction      bool    true         measure and remove the range offset on the table around each box
///   table_margin_mm       float   8 [mm]       points this close to the table plane are the table
///   cluster_tolerance_mm  float   15 [mm]      neighbouring points closer than this are one cluster
///   min_cluster_points    int     20           a smaller object cluster: no position
///   top_band_mm           float   6 [mm]       points this far below the top form the top face
///   min_top_points        int     8            fewer top-face points: quality "few points"
///   extent_percentile     float   0.05         the top face's extent from this percentile to 1 - it
///   min_elongation        float   1.15         a top face this many times longer than wide (a box) gives the
///                                              closing direction across it (grasp_axis_C); a round one none
///   box_labels            list    []           labels of objects known to be boxes (the catalogue): their centre
///                                              never comes from the circle fit; [] = the points decide
///   ring_px               int     20 [px]      width of the ring around each box: its table points fit the plane (ransac) and give the range offset
///   ransac_threshold_mm   float   5 [mm]       table: ransac, inlier distance
///   ransac_iterations     int     200          table: ransac
///   min_table_points      int     30           table points needed (ransac: to fit; calibrated: to correct the range)
///   min_depth_mm          float   500 [mm]     nearer returns are ignored
///   max_depth_mm          float   4500 [mm]    farther returns are ignored
///   registered_step_px    int     2 [px]       registered depth input: every n-th colour pixel
/// Example:
///   sampler:
///     type: pcl_depth_sampler
///     params: {calibration: ../configs/calib/sim_cell.yaml}
///     inputs: {detections: detector.detections, depth: camera.depth, info: camera.info}
class PclDepthSampler final : public Node {
 public:
  struct Params {
    std::string table = "calibrated";
    Path calibration;
    double table_z_m = 0.0;
    bool range_correction = true;
    double table_margin_mm = 8.0;
    double cluster_tolerance_mm = 15.0;
    std::int64_t min_cluster_points = 20;
    double top_band_mm = 6.0;
    std::int64_t min_top_points = 8;
    double extent_percentile = 0.05;
    double min_elongation = 1.15;
    std::vector<std::string> box_labels;
    std::int64_t ring_px = 20;
    double ransac_threshold_mm = 5.0;
    std::int64_t ransac_iterations = 200;
    std::int64_t min_table_points = 30;
    double min_depth_mm = 500.0;
    double max_depth_mm = 4500.0;
    std::int64_t registered_step_px = 2;
    void visit(ParamVisitor& v) {
      v.field("table", table, "calibrated: the calibration's table plane; ransac: fitted around the boxes")
          .choices({"calibrated", "ransac"});
      v.field("calibration", calibration,
              "calibration file (X_BC, depth_offset_mm), the one pixel_to_base reads; not set: the shipped "
              "configs/calib/sim_cell.yaml");
      v.field("table_z_m", table_z_m, "the table top's z in the robot base (table: calibrated)").unit("m");
      v.field("range_correction", range_correction,
              "table: calibrated: remove the range offset measured on the table around each box");
      v.field("table_margin_mm", table_margin_mm, "points this close to the table plane are the table").unit("mm").range(1, 100);
      v.field("cluster_tolerance_mm", cluster_tolerance_mm, "neighbouring points closer than this are one cluster")
          .unit("mm")
          .range(1, 200);
      v.field("min_cluster_points", min_cluster_points, "a smaller object cluster gives no position").min(1);
      v.field("top_band_mm", top_band_mm, "points this far below the top are the top face").unit("mm").range(1, 100);
      v.field("min_top_points", min_top_points, "fewer top-face points: quality 'few points'").min(1);
      v.field("extent_percentile", extent_percentile, "the top face's extent from this percentile to 1 - it").range(0, 0.45);
      v.field("min_elongation", min_elongation,
              "a top face this many times longer than wide gives the gripper's closing direction across it")
          .range(1.0, 100.0);
      v.field("box_labels", box_labels,
              "detections of these labels are boxes: never centred by the circle fit of round objects "
              "(a small box seen corner-on fits a circle nearly as well as a corner); [] = decided by the points");
      v.field("ring_px", ring_px, "width of the ring around each box whose table points fit the plane (ransac) and give the range offset")
          .unit("px")
          .range(4, 500);
      v.field("ransac_threshold_mm", ransac_threshold_mm, "table: ransac: inlier distance").unit("mm").range(0.5, 50);
      v.field("ransac_iterations", ransac_iterations, "table: ransac: iterations").range(10, 100000);
      v.field("min_table_points", min_table_points,
              "table points needed (ransac: to fit the plane; calibrated: to correct the range in a box)")
          .min(3);
      v.field("min_depth_mm", min_depth_mm, "nearer returns are ignored").unit("mm").min(0);
      v.field("max_depth_mm", max_depth_mm, "farther returns are ignored").unit("mm").min(1);
      v.field("registered_step_px", registered_step_px, "registered depth input: every n-th colour pixel in x and y")
          .unit("px")
          .range(1, 16);
    }
  };
  static constexpr auto kDetections = Input<Detections>{"detections", "boxes in the colour image"};
  static constexpr auto kDepth =
      Input<Image>{"depth", "gray16 depth: raw (depth camera's size) or registered to the colour camera"};
  static constexpr auto kInfo = Input<RgbdCameraInfo>{"info", "both cameras, X_CD and the depth unit"};
  static constexpr auto kSamples = Output<ObjectSamples>{"samples", "one grasp point per detection, camera frame"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>(
               "Point-cloud depth sampler: table removed, object cluster, its vertical axis and top height")
        .input(kDetections)
        .input(kDepth)
        .input(kInfo)
        .output(kSamples);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

 private:
  PclSamplingOptions options_;
  PclSampling sampling_;
};

}  // namespace pipekit::depth
