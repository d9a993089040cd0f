#pragma once

#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "pipekit/node.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::rgbd {

/// rgbd_recorder: writes an RGB-D stream to a folder in the TUM RGB-D layout (rgb/ and depth/ PNGs
/// named by timestamp, rgb.txt, depth.txt, associations.txt) plus camera.yaml and, when connected,
/// ground_truth.jsonl; rgbd_replay plays it back frame for frame (docs/rgbd.md has the layout).
///
/// A frame is the set of packets with one timestamp: every input is triggering and paired exactly,
/// so a camera that sends its info with every frame (sim_kinect, the real cameras, rgbd_replay) is
/// recorded whatever order it emits its outputs in. Each image is written under a temporary name and
/// renamed when complete, then the frame's lines are appended to the lists and flushed: a crash
/// leaves a recording of every frame listed so far. camera.yaml is written with the first frame; a
/// frame whose camera model differs from the first is refused.
///
/// With `threads` > 1 the images are encoded by that many threads, several frames at once, and the
/// lists are still appended in frame order as frames complete; a frame that fails to write is then
/// reported by a later invocation (or at the end of the stream), naming its timestamp. At most
/// 2 x threads frames wait; beyond that the recorder waits for the oldest, so back-pressure reaches
/// the camera as it does with one thread.
///
/// Inputs:
///   color         pipekit/Image           bgr8 colour image
///   depth         pipekit/Image           gray16 depth image, counts of info.depth_unit_m
///   info          pipekit/RgbdCameraInfo  the cameras, with every frame
///   ground_truth  pipekit/GroundTruth     optional: what the scene knew, with every frame
/// Params:
///   folder            path    required  the recording folder; created if missing; relative to the YAML
///   overwrite         bool    false     replace an earlier recording in the folder (only its own files)
///   color_format      string  "png"     png (lossless: replay is identical) | jpg
///   jpeg_quality      int     95        jpg only, 0..100
///   png_compression   int     1         zlib level 0..9 of every PNG (docs/rgbd.md has the encoder's cost)
///   threads           int     1         image encoding threads, 1..32 (1: each frame is written in process())
/// Example:
///   recorder:
///     type: rgbd_recorder
///     params: {folder: ../recordings/cell_2026-12-12}
///     inputs: {color: camera.color, depth: camera.depth, info: camera.info, ground_truth: camera.ground_truth}
class RgbdRecorder final : public Node {
 public:
  struct Params {
    Path folder;
    bool overwrite = false;
    std::string color_format = "png";
    int jpeg_quality = 95;
    int png_compression = 1;
    int threads = 1;
    void visit(ParamVisitor& v) {
      v.field("folder", folder, "the recording folder; created if missing").required();
      v.field("overwrite", overwrite, "replace an earlier recording in the folder (only its own files)");
      v.field("color_format", color_format, "colour image files: png (lossless) or jpg").choices({"png", "jpg"});
      v.field("jpeg_quality", jpeg_quality, "jpg quality").range(0, 100);
      v.field("png_compression", png_compression, "zlib level of the PNGs").range(0, 9);
      v.field("threads", threads, "image encoding threads; 1 = write each frame in process()").range(1, 32);
    }
  };
  static constexpr auto kColor = Input<Image>{"color", "bgr8 colour image"};
  static constexpr auto kDepth = Input<Image>{"depth", "gray16 depth image"};
  static constexpr auto kInfo = Input<RgbdCameraInfo>{"info", "the cameras, sent with every frame"};
  static constexpr auto kGroundTruth =
      Input<GroundTruth>{"ground_truth", "what the scene knew, with every frame"}.optional();

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Records colour, depth, camera info and ground truth to a TUM-style folder")
        .input(kColor)
        .input(kDepth)
        .input(kInfo)
        .input(kGroundTruth);
  }
  RgbdRecorder() = default;
  RgbdRecorder(const RgbdRecorder&) = delete;
  RgbdRecorder& operator=(const RgbdRecorder&) = delete;
  ~RgbdRecorder() override;

  void configure(Config& cfg) override;
  Status process(Context& ctx) override;
  Status end_of_stream(Context& ctx) override;
  void stop() override;

 private:
  /// One frame on its way to disk.
  struct Job {
    std::string ts;
    Timestamp t;
    Image color;
    Image depth;
    std::optional<GroundTruth> ground_truth;
    bool done = false;  ///< under m_
    std::string error;  ///< under m_; "" = both images written
  };
  /// Encodes and writes a job's two images; "" or why not.
  [[nodiscard]] std::string write_images(const Job& job) const;
  /// Appends a written frame's lines (ground truth first, associations.txt last); "" or why not.
  [[nodiscard]] std::string append_lines(const Job& job);
  /// Threads only: lists the finished frames at the head of the queue, waiting for the head until
  /// fewer than `max_waiting` frames wait; the first failure, as a Status.
  Status commit(std::size_t max_waiting);
  void worker();

  struct ListFile {
    std::filesystem::path path;
    std::FILE* file = nullptr;
  };
  void open_list(Config& cfg, ListFile& list, const char* name, const std::string& header);
  [[nodiscard]] std::string append(ListFile& list, const std::string& line);
  void close_all();

  Params params_;
  std::filesystem::path folder_;
  std::string color_ext_;
  std::vector<int> color_params_;
  std::vector<int> depth_params_;
  ListFile color_list_;
  ListFile depth_list_;
  ListFile associations_;
  ListFile ground_truth_;
  std::optional<RgbdCameraInfo> camera_;
  std::optional<Timestamp> last_;

  // Encoding threads (threads > 1).
  std::mutex m_;
  std::condition_variable work_cv_;           ///< a job to take, or quit
  std::condition_variable done_cv_;           ///< a job finished
  std::deque<std::shared_ptr<Job>> pending_;  ///< in frame order, until listed
  std::deque<std::shared_ptr<Job>> todo_;     ///< not yet taken by a worker
  bool quit_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace pipekit::rgbd
