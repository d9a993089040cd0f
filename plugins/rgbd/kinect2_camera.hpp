#pragma once

#include <memory>
#include <string>

#include "camera_common.hpp"
#include "pipekit/node.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"

namespace pipekit::rgbd {

/// kinect2_camera: a Kinect v2 through libfreenect2, with the outputs of sim_kinect and rgbd_replay.
/// Built only where CMake finds libfreenect2 (docs/rgbd.md says how to build it).
///
/// Freenect2 opens the device (`serial`, or the first one) with the chosen depth `pipeline`; a
/// SyncMultiFrameListener hands over colour and depth frames together; libfreenect2's Registration,
/// made from the device's factory IR and colour parameters, gives the depth undistorted (512 x 424)
/// or, with `registration: true`, registered to every colour pixel (its "bigdepth", the equivalent
/// of the Kinect SDK's MapColorFrameToDepthSpace; 1920 x 1080 once its blank first and last rows are
/// cut). libfreenect2's frames are mirrored; `flip: true` turns them the right way round (and
/// mirrors cx with them). Depth with no return, or beyond 65535 mm, is 0. Both images of a frame are
/// stamped with the run's clock when the frame set arrives.
///
/// Camera model: info.color from the device's colour parameters (fx, fy, cx, cy; no distortion);
/// info.depth from its IR parameters with the distortion removed (undistorted depth), or the colour
/// model (registered depth, X_CD the identity). Unregistered depth needs `camera_file` for X_CD,
/// which libfreenect2 does not give as a rigid pose; `camera_file` also replaces the factory model
/// with a calibrated one.
///
/// Outputs:
///   color  pipekit/Image           bgr8 1920 x 1080, frame_id "color"
///   depth  pipekit/Image           gray16 [mm], 0 = no return, frame_id "depth"
///   info   pipekit/RgbdCameraInfo  the cameras, with every frame
/// Params:
///   serial        string  ""     device serial number; "" = the first device
///   pipeline      string  "cpu"  depth decoding: cpu | opengl | opencl | cuda (as libfreenect2 was built)
///   registration  bool    true   depth registered to every colour pixel (else undistorted 512 x 424)
///   flip          bool    true   undo libfreenect2's left-right mirroring
///   min_depth_m   float   0.5    [m] nearer depth is dropped (libfreenect2's MinDepth)
///   max_depth_m   float   4.5    [m] farther depth is dropped (MaxDepth)
///   camera_file   path    ""     camera.yaml with calibrated cameras; "" = the device's factory model
///   timeout_s     float   2 [s]  longest wait for a frame before the node fails
/// Example:
///   camera:
///     type: kinect2_camera
///     params: {pipeline: opengl, camera_file: ../configs/kinect2_calibrated.yaml}
class Kinect2Camera final : public Node {
 public:
  struct Params {
    std::string serial;
    std::string pipeline = "cpu";
    bool registration = true;
    bool flip = true;
    double min_depth_m = 0.5;
    double max_depth_m = 4.5;
    Path camera_file;
    double timeout_s = 2.0;
    void visit(ParamVisitor& v) {
      v.field("serial", serial, "device serial number; empty = the first device");
      v.field("pipeline", pipeline, "depth decoding pipeline").choices({"cpu", "opengl", "opencl", "cuda"});
      v.field("registration", registration, "depth registered to every colour pixel (else undistorted 512 x 424)");
      v.field("flip", flip, "undo libfreenect2's left-right mirroring");
      v.field("min_depth_m", min_depth_m, "nearer depth is dropped").unit("m").range(0.1, 10);
      v.field("max_depth_m", max_depth_m, "farther depth is dropped").unit("m").range(0.1, 65.5);
      v.field("camera_file", camera_file, "camera.yaml with calibrated cameras; empty = the factory model");
      v.field("timeout_s", timeout_s, "longest wait for a frame").unit("s").range(0.01, 3600);
    }
  };
  static constexpr auto kColor = Output<Image>{"color", "bgr8 colour image"};
  static constexpr auto kDepth = Output<Image>{"depth", "gray16 depth [mm], 0 = no return"};
  static constexpr auto kInfo = Output<RgbdCameraInfo>{"info", "the cameras, with every frame"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("A Kinect v2 through libfreenect2")
        .output(kColor)
        .output(kDepth)
        .output(kInfo)
        .needs_device("a Kinect v2 on USB 3");
  }
  Kinect2Camera();
  ~Kinect2Camera() override;
  Kinect2Camera(const Kinect2Camera&) = delete;
  Kinect2Camera& operator=(const Kinect2Camera&) = delete;

  void configure(Config& cfg) override;
  Status process(Context& ctx) override;
  void stop() override;

 private:
  struct Device;  // the libfreenect2 objects, kept out of this header
  Params params_;
  std::unique_ptr<Device> device_;
  RgbdCameraInfo camera_;
};

}  // namespace pipekit::rgbd
