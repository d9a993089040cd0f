#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipekit/node.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"
#include "recording.hpp"

namespace pipekit::rgbd {

/// rgbd_replay: plays back a recording folder (rgbd_recorder's, or a TUM RGB-D sequence with an
/// associations.txt and a camera.yaml) with the outputs of a camera, so that it can stand in for one.
///
/// The frames are the lines of associations.txt. At start the folder, the lists, camera.yaml,
/// ground_truth.jsonl and the first frame's images are read and checked: a recording that cannot
/// be played fails before the run. A later frame's image that is missing or bad fails that frame
/// (an error naming the file and its line); with `on_error: skip` the replay goes on without it.
///
/// Frame n is stamped start + (t_n - t_0): the recorded spacing, exactly. `start` is the run's clock
/// at the first frame (`stamp: run`) or t_0 itself (`stamp: recorded`: the recorded timestamps as
/// they are). `rate: recorded` emits each frame when the run's clock reaches its stamp (the virtual
/// clock in a deterministic run); `rate: max` as fast as downstream takes them. With `loop` each pass
/// starts one frame spacing (`loop_gap_s`) after the previous pass's last frame.
///
/// Outputs (one set per frame, all with the frame's timestamp):
///   color         pipekit/Image           bgr8, frame_id "color"
///   depth         pipekit/Image           gray16, counts of info.depth_unit_m (1 mm), frame_id "depth"
///   info          pipekit/RgbdCameraInfo  camera.yaml
///   ground_truth  pipekit/GroundTruth     when the recording has ground_truth.jsonl
/// Params:
///   folder      path    required    the recording; relative to the YAML file
///   rate        string  "recorded"  recorded | max
///   stamp       string  "run"       run | recorded
///   loop        bool    false       start again after the last frame
///   frames      int     0           frames to emit in all (over every pass); 0 = every frame once, or
///                                   until stopped with loop
///   loop_gap_s  float   0 [s]       from the last frame of a pass to the first of the next;
///                                   0 = the recording's mean frame spacing
/// Example:
///   camera:
///     type: rgbd_replay
///     params: {folder: ../recordings/cell_2026-12-12, loop: true}
class RgbdReplay final : public Node {
 public:
  struct Params {
    Path folder;
    std::string rate = "recorded";
    std::string stamp = "run";
    bool loop = false;
    std::int64_t frames = 0;
    double loop_gap_s = 0.0;
    void visit(ParamVisitor& v) {
      v.field("folder", folder, "the recording folder").required();
      v.field("rate", rate, "recorded: at the recorded spacing on the run's clock; max: as fast as possible")
          .choices({"recorded", "max"});
      v.field("stamp", stamp, "run: first frame at the run's clock; recorded: the recorded timestamps")
          .choices({"run", "recorded"});
      v.field("loop", loop, "start again after the last frame");
      v.field("frames", frames, "frames to emit in all; 0 = the recording once (or forever with loop)").min(0);
      v.field("loop_gap_s", loop_gap_s, "last frame of a pass to the first of the next; 0 = mean spacing")
          .unit("s")
          .min(0);
    }
  };
  static constexpr auto kColor = Output<Image>{"color", "bgr8 colour image"};
  static constexpr auto kDepth = Output<Image>{"depth", "gray16 depth image, counts of info.depth_unit_m"};
  static constexpr auto kInfo = Output<RgbdCameraInfo>{"info", "the cameras, with every frame"};
  static constexpr auto kGroundTruth = Output<GroundTruth>{"ground_truth", "the recorded ground truth, if any"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Replays an RGB-D recording folder as a camera")
        .output(kColor)
        .output(kDepth)
        .output(kInfo)
        .output(kGroundTruth);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;

 private:
  struct Frame {
    Association files;
    std::optional<GroundTruth> ground_truth;
  };
  /// Offset of frame `i` of pass `pass` from the first frame of the first pass.
  [[nodiscard]] Duration offset(std::size_t i, std::int64_t pass) const;

  Params params_;
  std::filesystem::path folder_;
  RgbdCameraInfo camera_;
  std::vector<Frame> frames_;
  Duration pass_length_{0};
  bool started_ = false;
  Timestamp start_;           ///< the first frame's stamp
  Timestamp pace_origin_;     ///< the run's clock when the first frame went out
  std::size_t next_ = 0;      ///< index of the next frame in frames_
  std::int64_t pass_ = 0;     ///< passes completed
  std::int64_t emitted_ = 0;  ///< frames emitted or failed
};

}  // namespace pipekit::rgbd
