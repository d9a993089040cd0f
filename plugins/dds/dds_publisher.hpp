#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "endpoint_params.hpp"
#include "pipekit/node.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/geometry.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/robot.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::dds {

/// dds_publisher: writes every packet it receives to a DDS topic as a ROS 2 message, stamped with the
/// packet's timestamp. The `message` parameter chooses the type on the wire, and with it the one input
/// that carries the payload (docs/dds.md has the table); a packet on any other input is an error.
/// Motion commands (ToolTarget, JointTarget, GripperCommand) have no input: they never leave the
/// process that checks them.
///
/// Inputs (optional; connect the one of `message`):
///   image              pipekit/Image            sensor_msgs/msg/Image
///   camera_info        pipekit/CameraInfo       sensor_msgs/msg/CameraInfo
///   rgbd_camera_info   pipekit/RgbdCameraInfo   pipekit_msgs/msg/RgbdCameraInfo
///   detections         pipekit/Detections       vision_msgs/msg/Detection2DArray
///   localised_objects  pipekit/LocalisedObjects pipekit_msgs/msg/LocalisedObjects, vision_msgs/msg/Detection3DArray
///   pose               pipekit/Pose             geometry_msgs/msg/PoseStamped (header.frame_id = frame_id)
///   robot_state        pipekit/RobotState       pipekit_msgs/msg/RobotState, sensor_msgs/msg/JointState
///   motion_result      pipekit/MotionResult     pipekit_msgs/msg/MotionResult
///   gripper_state      pipekit/GripperState     pipekit_msgs/msg/GripperState
/// Params (besides those of every dds node: topic, message, domain_id, interface, peers, multicast,
/// config, reliability, history_depth, durability, max_blocking_s, clock, ros_prefix):
///   frame_id              string  "base"  PoseStamped: header.frame_id
///   joint_names           list    []      JointState: joint names; empty = joint_1 ... joint_N
///   wait_for_subscribers  int     0       start only once this many subscribers are matched
///   wait_timeout_s        float   10 [s]  how long start waits for them
///   linger_s              float   5 [s]   at the end, how long to wait for reliable subscribers to
///                                         acknowledge everything
/// Example:
///   to_motion:
///     type: dds_publisher
///     inputs: {localised_objects: localiser.objects}
///     params: {topic: /cell/objects, message: pipekit_msgs/msg/LocalisedObjects, domain_id: 7}
class DdsPublisher final : public Node {
 public:
  struct Params {
    EndpointParams endpoint;
    std::string frame_id = "base";
    std::vector<std::string> joint_names;
    int wait_for_subscribers = 0;
    double wait_timeout_s = 10.0;
    double linger_s = 5.0;
    void visit(ParamVisitor& v) {
      endpoint.visit(v);
      v.field("frame_id", frame_id, "geometry_msgs/PoseStamped: the frame written in header.frame_id");
      v.field("joint_names", joint_names, "sensor_msgs/JointState: joint names in order; empty = joint_1 ... joint_N");
      v.field("wait_for_subscribers", wait_for_subscribers, "start only once this many subscribers are matched")
          .range(0, 1000);
      v.field("wait_timeout_s", wait_timeout_s, "how long start waits for wait_for_subscribers").unit("s").range(0, 3600);
      v.field("linger_s", linger_s, "at the end: longest wait for reliable subscribers to acknowledge every sample")
          .unit("s")
          .range(0, 3600);
    }
  };

  static constexpr auto kImage = Input<Image>{"image", "for sensor_msgs/msg/Image"}.optional();
  static constexpr auto kCameraInfo = Input<CameraInfo>{"camera_info", "for sensor_msgs/msg/CameraInfo"}.optional();
  static constexpr auto kRgbdCameraInfo =
      Input<RgbdCameraInfo>{"rgbd_camera_info", "for pipekit_msgs/msg/RgbdCameraInfo"}.optional();
  static constexpr auto kDetections = Input<Detections>{"detections", "for vision_msgs/msg/Detection2DArray"}.optional();
  static constexpr auto kLocalisedObjects = Input<LocalisedObjects>{
      "localised_objects", "for pipekit_msgs/msg/LocalisedObjects or vision_msgs/msg/Detection3DArray"}.optional();
  static constexpr auto kPose = Input<Pose>{"pose", "for geometry_msgs/msg/PoseStamped"}.optional();
  static constexpr auto kRobotState =
      Input<RobotState>{"robot_state", "for pipekit_msgs/msg/RobotState or sensor_msgs/msg/JointState"}.optional();
  static constexpr auto kMotionResult = Input<MotionResult>{"motion_result", "for pipekit_msgs/msg/MotionResult"}.optional();
  static constexpr auto kGripperState = Input<GripperState>{"gripper_state", "for pipekit_msgs/msg/GripperState"}.optional();

  static NodeSpec spec();
  void configure(Config& cfg) override;
  Status start(Context& ctx) override;
  Status process(Context& ctx) override;
  Status end_of_stream(Context& ctx) override;
  void stop() override;
  ~DdsPublisher() override;

 private:
  /// The packet of this invocation and the port it came on.
  const Packet* incoming(Context& ctx, const char*& port) const;
  Status linger(Context& ctx);

  Params params_;
  Endpoint endpoint_;
  Conversion conv_;
  dds_entity_t writer_ = 0;
  std::uint64_t written_ = 0;
  StampRange stamps_;
};

}  // namespace pipekit::dds
