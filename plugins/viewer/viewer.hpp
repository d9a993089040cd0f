#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "mjpeg_server.hpp"
#include "pipekit/node.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/robot.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::viewer {

/// viewer: the live view of a cell. Draws on each colour frame the detector's boxes with their labels
/// and scores, each localised object's position in the robot base {0} (or why it has none), and the
/// sequencer's current target; writes every Nth annotated frame as a JPEG to a folder and/or serves the
/// frames as an MJPEG stream on 127.0.0.1 (a browser shows http://127.0.0.1:PORT/). Both are off by
/// default. The server never holds the pipeline up: a slow client gets the newest frame when it has
/// taken the previous one.
///
/// Inputs:
///   image       pipekit/Image             triggering: the colour frames (bgr8, rgb8, bgra8 or gray8)
///   detections  pipekit/Detections        latched, optional: boxes, labels, scores
///   objects     pipekit/LocalisedObjects  latched, optional: p_B and quality per detection (their boxes are drawn)
///   target      pipekit/ToolTarget        latched, optional: the sequencer's target (id 0: none)
/// Outputs:
///   annotated   pipekit/Image             the annotated frame (bgr8, width_px wide), every frame
/// Params:
///   folder        path    ""            write JPEGs here (created if missing); empty = off
///   every         int     1             write every Nth frame (by input count)
///   prefix        string  "view_"       file name start: view_000042.jpg
///   width_px      int     960           scale frames to this width before drawing; 0 = as they come
///   jpeg_quality  int     80            0 ... 100
///   port          int     0             MJPEG server port; 0 = off
///   bind          string  "127.0.0.1"   the server's address
///   max_clients   int     4             more viewers are answered 503
///   stream_every  int     1             publish every Nth frame to the stream
/// Example:
///   view:
///     type: viewer
///     inputs: {image: camera.color, detections: detector.detections, objects: localiser.objects,
///              target: sequencer.target}
///     params: {port: 8090, folder: ../build/grasp_view, every: 30}
class Viewer final : public Node {
 public:
  struct Params {
    Path folder;
    std::int64_t every = 1;
    std::string prefix = "view_";
    std::int64_t width_px = 960;
    int jpeg_quality = 80;
    std::int64_t port = 0;
    std::string bind = "127.0.0.1";
    std::int64_t max_clients = 4;
    std::int64_t stream_every = 1;
    void visit(ParamVisitor& v) {
      v.field("folder", folder, "write annotated JPEGs here (created if missing); empty = off");
      v.field("every", every, "write every Nth frame").range(1, 1000000);
      v.field("prefix", prefix, "start of every file name");
      v.field("width_px", width_px, "scale frames to this width before drawing; 0 = as they come").unit("px").range(0, 8192);
      v.field("jpeg_quality", jpeg_quality, "JPEG quality").range(0, 100);
      v.field("port", port, "MJPEG HTTP server port; 0 = off").range(0, 65535);
      v.field("bind", bind, "the server's IPv4 address (127.0.0.1: this machine only)");
      v.field("max_clients", max_clients, "viewers served at once; more are answered 503").range(1, 64);
      v.field("stream_every", stream_every, "publish every Nth frame to the stream").range(1, 1000000);
    }
  };

  static constexpr auto kImage = Input<Image>{"image", "the colour frames"};
  static constexpr auto kDetections = Input<Detections>{"detections", "boxes, labels, scores"}.latched().optional();
  static constexpr auto kObjects = Input<LocalisedObjects>{"objects", "positions in the robot base"}.latched().optional();
  static constexpr auto kTarget = Input<ToolTarget>{"target", "the sequencer's current target"}.latched().optional();
  static constexpr auto kAnnotated = Output<Image>{"annotated", "the annotated frame, bgr8"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Live view: boxes, labels, scores, positions in {0} and the target on the colour frames; JPEGs and MJPEG")
        .input(kImage)
        .input(kDetections)
        .input(kObjects)
        .input(kTarget)
        .output(kAnnotated);
  }
  void configure(Config& cfg) override;
  Status process(Context& ctx) override;
  void stop() override;

 private:
  Params params_;
  std::unique_ptr<MjpegServer> server_;
  std::uint64_t frames_ = 0;
  std::uint64_t written_ = 0;
};

}  // namespace pipekit::viewer
