#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pipekit/node.hpp"
#include "pipekit/sim/world.hpp"
#include "pipekit/types/vision.hpp"
#include "trial_world.hpp"

namespace pipekit::experiments {

/// localisation_protocol: drives the simulated world through the paper's localisation experiment.
/// Trial i puts one object (class k) upright at one position p with one yaw, and every other object
/// of the world out of the camera's view ("parked"); trials run object by object, each object over
/// the positions, each position over the yaws. The node reads the camera's ground truth and passes on
/// only the frames that show the current trial as set (the trial object at its pose, every other
/// object parked and invisible): a frame the camera drew before the world changed is dropped, so the
/// protocol is exact with a free-running camera on any number of threads, not only under
/// --deterministic. After `frames_per_trial` such frames it sets the next trial; after the last one it
/// ends the run (every node then drains and finishes: the evaluation writes its report).
///
/// The world must hold every class the protocol names (the paper scene's default placement holds all
/// 20). Parked objects stand on the floor behind the wall at the robot's back (park_xy_m), one
/// park_spacing_m apart along y; a parked object the camera can see is an error.
///
/// Resources:
///   world          pipekit/sim/World    the simulated cell the camera renders
/// Inputs:
///   ground_truth   pipekit/GroundTruth  every camera frame's ground truth (sim_kinect.ground_truth)
/// Outputs:
///   ground_truth   pipekit/GroundTruth  the frames of the trials (the same packets, same timestamps)
/// Params:
///   objects           int list    []        classes to place, in this order; [] = every class of the world, ascending
///   positions         int list    []        positions (1-based into positions_m); [] = all
///   positions_m       float list  the paper's (0.8, 0.2), (0.75, 0.35), (0.5, 0.7), (0.6, 0.6)   x, y pairs [m]
///   yaws_deg          float list  [0]       each object at each position once per yaw [deg]
///   frames_per_trial  int         5         frames measured per trial
///   park_xy_m         float list  [-2.0, 0.0]  where parked objects stand [m] (behind the wall at x = -0.8 m)
///   park_spacing_m    float       0.25      parked objects' spacing along y [m]
///   max_stale_frames  int         300       frames in a row that do not show the trial: an error
/// Example:
///   protocol:
///     type: localisation_protocol
///     resources: {world: world}
///     params: {objects: [1, 5, 13], frames_per_trial: 3}
///     inputs: {ground_truth: camera.ground_truth}
class LocalisationProtocol final : public Node {
 public:
  struct Params {
    std::vector<std::int64_t> objects;
    std::vector<std::int64_t> positions;
    std::vector<double> positions_m = {0.8, 0.2, 0.75, 0.35, 0.5, 0.7, 0.6, 0.6};
    std::vector<double> yaws_deg = {0.0};
    std::int64_t frames_per_trial = 5;
    std::vector<double> park_xy_m = {-2.0, 0.0};
    double park_spacing_m = 0.25;
    std::int64_t max_stale_frames = 300;
    void visit(ParamVisitor& v) {
      v.field("objects", objects, "classes to place, in order; [] = every class of the world, ascending");
      v.field("positions", positions, "positions to use (1-based into positions_m); [] = all");
      v.field("positions_m", positions_m, "the positions as x, y pairs (default: the paper's four)").unit("m");
      v.field("yaws_deg", yaws_deg, "each object at each position once per yaw").unit("deg");
      v.field("frames_per_trial", frames_per_trial, "frames measured per trial").range(1, 100000);
      v.field("park_xy_m", park_xy_m, "x, y where objects not in the trial stand, out of view").unit("m");
      v.field("park_spacing_m", park_spacing_m, "parked objects' spacing along y").unit("m").range(0, 10);
      v.field("max_stale_frames", max_stale_frames, "frames in a row that do not show the trial: an error")
          .range(1, 1000000);
    }
  };
  static constexpr auto kWorld = ResourceSlot<sim::World>{"world", "the simulated cell the camera renders"};
  static constexpr auto kGroundTruthIn = Input<GroundTruth>{"ground_truth", "every camera frame's ground truth"};
  static constexpr auto kGroundTruthOut = Output<GroundTruth>{"ground_truth", "the frames that show a trial"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("The localisation experiment: each object at each position, frame by frame")
        .resource(kWorld)
        .input(kGroundTruthIn)
        .output(kGroundTruthOut);
  }
  void configure(Config& cfg) override;
  Status start(Context& ctx) override;
  Status process(Context& ctx) override;
  Status end_of_stream(Context& ctx) override;

  struct Trial {
    int class_id = 0;
    int object_id = 0;  ///< the world's id of the object of that class
    int position = 0;   ///< 1-based
    double x_m = 0.0;
    double y_m = 0.0;
    double yaw_rad = 0.0;
  };

 private:
  void set_trial(Context& ctx);
  [[nodiscard]] std::string trial_text(std::size_t i) const;

  Params params_;
  std::shared_ptr<sim::World> world_;
  std::vector<Trial> trials_;
  TrialWorld trial_world_;  ///< the classes, the parking, what a frame shows
  std::size_t current_ = 0;   ///< trial being measured
  std::int64_t frames_in_trial_ = 0;
  std::int64_t stale_in_a_row_ = 0;
  std::uint64_t stale_total_ = 0;
  std::uint64_t frames_seen_ = 0;
  bool done_ = false;
};

}  // namespace pipekit::experiments
