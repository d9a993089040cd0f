#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <utility>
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

/// Pixel buffers for received images, reused: a 6 MB frame in fresh memory costs some 1500 page faults
/// (about as much as the transfer on loopback). Cyclone reads each image into a pooled buffer (a
/// sample's sequence with room enough is filled, not reallocated); the Image's last owner gives it
/// back. Buffers are malloc'ed, as Cyclone's own (dds_free is free).
class BufferPool : public std::enable_shared_from_this<BufferPool> {
 public:
  /// A buffer of at least `bytes`; its capacity in `capacity`.
  std::uint8_t* get(std::size_t bytes, std::size_t& capacity);
  void put(std::uint8_t* buffer, std::size_t capacity);
  /// Pixels owned by an Image: back to the pool when the last packet lets go.
  std::shared_ptr<std::uint8_t[]> adopt(std::uint8_t* buffer, std::size_t capacity);
  ~BufferPool();

 private:
  static constexpr std::size_t kKeep = 6;
  std::mutex mutex_;
  std::vector<std::pair<std::uint8_t*, std::size_t>> free_;
};

/// dds_subscriber: a source that reads a DDS topic of ROS 2 messages and emits each as a packet
/// stamped with the message's header.stamp, so pairing downstream works on the original times. The
/// `message` parameter chooses the type on the wire and the one output that carries the payloads.
///
/// Outputs (the one of `message` emits):
///   image              pipekit/Image            from sensor_msgs/msg/Image (mono8, mono16, bgr8, rgb8,
///                                               bgra8, 32FC1, and the 8UC1/16UC1/8UC3/8UC4 aliases)
///   camera_info        pipekit/CameraInfo       from sensor_msgs/msg/CameraInfo (plumb_bob)
///   rgbd_camera_info   pipekit/RgbdCameraInfo   from pipekit_msgs/msg/RgbdCameraInfo
///   detections         pipekit/Detections       from vision_msgs/msg/Detection2DArray
///   localised_objects  pipekit/LocalisedObjects from pipekit_msgs/msg/LocalisedObjects
///   pose               pipekit/Pose             from geometry_msgs/msg/PoseStamped
///   robot_state        pipekit/RobotState       from pipekit_msgs/msg/RobotState
///   motion_result      pipekit/MotionResult     from pipekit_msgs/msg/MotionResult
///   gripper_state      pipekit/GripperState     from pipekit_msgs/msg/GripperState
/// Params (besides those of every dds node, see dds_publisher):
///   count               int     0      samples to emit before the end of stream; 0 = no limit
///   end_with_publisher  bool    true   end the stream once every matched publisher has gone
///   timeout_s           float   0 [s]  fail when no publisher has matched this long after start;
///                                      0 = wait for ever
///   frame_id            string  ""     PoseStamped: the frame the poses must be in; "" = any
///   image_width         int     0 [px] Detection2DArray: the image size the detections are for
///   image_height        int     0 [px] (the message does not carry it); 0 = unknown
/// Example:
///   from_perception:
///     type: dds_subscriber
///     params: {topic: /cell/objects, message: pipekit_msgs/msg/LocalisedObjects, domain_id: 7}
class DdsSubscriber final : public Node {
 public:
  struct Params {
    EndpointParams endpoint;
    std::int64_t count = 0;
    bool end_with_publisher = true;
    double timeout_s = 0.0;
    std::string frame_id;
    int image_width = 0;
    int image_height = 0;
    void visit(ParamVisitor& v) {
      endpoint.visit(v);
      v.field("count", count, "samples to emit before the end of stream; 0 = no limit").min(0);
      v.field("end_with_publisher", end_with_publisher,
              "end the stream once every publisher that was matched has gone (its samples all emitted)");
      v.field("timeout_s", timeout_s, "fail when no publisher has matched this long after start; 0 = wait for ever")
          .unit("s")
          .range(0, 86400);
      v.field("frame_id", frame_id, "geometry_msgs/PoseStamped: the frame the poses must be in; empty = any");
      v.field("image_width", image_width, "vision_msgs/Detection2DArray: width of the detections' image; 0 = unknown")
          .unit("px")
          .range(0, 16384);
      v.field("image_height", image_height, "vision_msgs/Detection2DArray: height of the detections' image; 0 = unknown")
          .unit("px")
          .range(0, 16384);
    }
  };

  static constexpr auto kImage = Output<Image>{"image", "from sensor_msgs/msg/Image"};
  static constexpr auto kCameraInfo = Output<CameraInfo>{"camera_info", "from sensor_msgs/msg/CameraInfo"};
  static constexpr auto kRgbdCameraInfo = Output<RgbdCameraInfo>{"rgbd_camera_info", "from pipekit_msgs/msg/RgbdCameraInfo"};
  static constexpr auto kDetections = Output<Detections>{"detections", "from vision_msgs/msg/Detection2DArray"};
  static constexpr auto kLocalisedObjects =
      Output<LocalisedObjects>{"localised_objects", "from pipekit_msgs/msg/LocalisedObjects"};
  static constexpr auto kPose = Output<Pose>{"pose", "from geometry_msgs/msg/PoseStamped"};
  static constexpr auto kRobotState = Output<RobotState>{"robot_state", "from pipekit_msgs/msg/RobotState"};
  static constexpr auto kMotionResult = Output<MotionResult>{"motion_result", "from pipekit_msgs/msg/MotionResult"};
  static constexpr auto kGripperState = Output<GripperState>{"gripper_state", "from pipekit_msgs/msg/GripperState"};

  static NodeSpec spec();
  void configure(Config& cfg) override;
  Status start(Context& ctx) override;
  Status process(Context& ctx) override;
  void stop() override;
  ~DdsSubscriber() override;

 private:
  static constexpr std::uint32_t kBatch = 8;
  void emit(Context& ctx, Packet p);
  void release_samples(std::size_t from, std::size_t to);
  void log_summary(Context& ctx);
  void lend_buffers(std::uint32_t slots);

  Params params_;
  Endpoint endpoint_;
  Conversion conv_;
  dds_entity_t reader_ = 0;
  dds_entity_t waitset_ = 0;
  dds_entity_t condition_ = 0;
  std::vector<void*> samples_;
  std::vector<dds_sample_info_t> infos_;
  std::int64_t emitted_ = 0;
  std::uint64_t sequence_ = 0;
  std::chrono::steady_clock::time_point started_;
  bool matched_once_ = false;
  bool summary_logged_ = false;
  // Arrival statistics for the end-of-run line.
  std::vector<std::int64_t> ages_ns_;
  Timestamp first_arrival_;
  Timestamp last_arrival_;
  std::uint64_t image_bytes_ = 0;
  StampRange stamps_;
  std::shared_ptr<BufferPool> pool_ = std::make_shared<BufferPool>();
  std::size_t last_image_bytes_ = 0;
};

}  // namespace pipekit::dds
