#pragma once

#include <memory>
#include <string>

#include "camera_common.hpp"
#include "pipekit/node.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"

namespace pipekit::rgbd {

/// openni2_camera: an OpenNI2 RGB-D camera (PrimeSense, Asus Xtion, Orbbec with its OpenNI2
/// driver; Kinect v1 through a freenect driver) with the outputs of sim_kinect and rgbd_replay.
///
/// A frame is one depth frame and the colour frame nearest it in time (within half a frame period;
/// the device's depth/colour sync is switched on): both are stamped with the depth frame's device
/// timestamp mapped onto the run's clock (DeviceClock). The camera model comes from the device's
/// fields of view (a distortion-free pinhole) unless `camera_file` gives a calibrated one.
/// `registration: true` has the device register depth to colour: the depth image is then in the
/// colour camera's geometry, so info.depth is the colour model at the depth resolution and X_CD is
/// the identity. Unregistered depth needs `camera_file`, since OpenNI2 does not give X_CD.
///
/// Outputs:
///   color  pipekit/Image           bgr8, frame_id "color"
///   depth  pipekit/Image           gray16 [mm], 0 = no return, frame_id "depth"
///   info   pipekit/RgbdCameraInfo  the cameras, with every frame
/// Params:
///   uri           string  ""     device URI (pipe-run's log lists them); "" = the first device
///   registration  bool    true   register depth to colour in the device
///   color_width   int     640    [px] colour mode   color_height  int  480 [px]
///   depth_width   int     640    [px] depth mode    depth_height  int  480 [px]
///   fps           int     30     [Hz] both streams
///   camera_file   path    ""     camera.yaml with calibrated cameras (docs/rgbd.md); "" = from the FOV
///   timeout_s     float   2 [s]  longest wait for a frame before the node fails
/// Example:
///   camera:
///     type: openni2_camera
///     params: {registration: true, camera_file: ../configs/xtion_calibrated.yaml}
class Openni2Camera final : public Node {
 public:
  struct Params {
    std::string uri;
    bool registration = true;
    int color_width = 640;
    int color_height = 480;
    int depth_width = 640;
    int depth_height = 480;
    int fps = 30;
    Path camera_file;
    double timeout_s = 2.0;
    void visit(ParamVisitor& v) {
      v.field("uri", uri, "device URI; empty = the first device found");
      v.field("registration", registration, "register depth to colour in the device");
      v.field("color_width", color_width, "colour stream width").unit("px").range(1, 16384);
      v.field("color_height", color_height, "colour stream height").unit("px").range(1, 16384);
      v.field("depth_width", depth_width, "depth stream width").unit("px").range(1, 16384);
      v.field("depth_height", depth_height, "depth stream height").unit("px").range(1, 16384);
      v.field("fps", fps, "frame rate of both streams").unit("Hz").range(1, 1000);
      v.field("camera_file", camera_file, "camera.yaml with calibrated cameras; empty = from the fields of view");
      v.field("timeout_s", timeout_s, "longest wait for a frame").unit("s").range(0.01, 3600);
    }
  };
  static constexpr auto kColor = Output<Image>{"color", "bgr8 colour image"};
  static constexpr auto kDepth = Output<Image>{"depth", "gray16 depth [mm], 0 = no return"};
  static constexpr auto kInfo = Output<RgbdCameraInfo>{"info", "the cameras, with every frame"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("An OpenNI2 RGB-D camera")
        .output(kColor)
        .output(kDepth)
        .output(kInfo)
        .needs_device("an OpenNI2 RGB-D camera on USB");
  }
  Openni2Camera();
  ~Openni2Camera() override;
  Openni2Camera(const Openni2Camera&) = delete;
  Openni2Camera& operator=(const Openni2Camera&) = delete;

  void configure(Config& cfg) override;
  Status process(Context& ctx) override;
  void stop() override;

 private:
  struct Device;  // the OpenNI2 objects, kept out of this header
  Params params_;
  std::unique_ptr<Device> device_;
  RgbdCameraInfo camera_;
  DeviceClock clock_;
};

}  // namespace pipekit::rgbd
