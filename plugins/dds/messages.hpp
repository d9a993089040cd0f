#pragma once
// The message mapping: which ROS 2 (or pipekit_msgs) message carries which pipekit payload, and the
// conversions between packets and the idlc-generated C samples Cyclone serialises.
//
// Stamps: header.stamp carries the packet's timestamp (plus Conversion::stamp_offset_ns) as
// builtin_interfaces/Time; a received message becomes a packet stamped with header.stamp minus the
// offset. Frame ids travel in header.frame_id.

#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pipekit/packet.hpp"
#include "pipekit/time.hpp"

namespace pipekit::dds {

enum class MessageKind : std::uint8_t {
  kImage,
  kCameraInfo,
  kRgbdCameraInfo,
  kDetection2DArray,
  kDetection3DArray,
  kPoseStamped,
  kJointState,
  kLocalisedObjects,
  kRobotState,
  kMotionResult,
  kGripperState,
};

struct MessageInfo {
  MessageKind kind;
  const char* ros_type;      ///< "sensor_msgs/msg/Image"
  const char* dds_type;      ///< "sensor_msgs::msg::dds_::Image_"
  const char* port;          ///< the node port that carries it ("image")
  const char* pipekit_type;  ///< "pipekit/Image"
  const dds_topic_descriptor_t* descriptor;
  bool subscribable;  ///< false: publish only (the message cannot hold all of the pipekit type)
};

/// Every mapping, in documentation order.
[[nodiscard]] std::span<const MessageInfo> message_table();
/// The entry for a ROS type name ("sensor_msgs/msg/Image"), or nullptr.
[[nodiscard]] const MessageInfo* find_message(std::string_view ros_type);
[[nodiscard]] const MessageInfo& message_info(MessageKind k);
/// The ROS type names, for the `message` parameter's choices.
[[nodiscard]] std::vector<std::string> message_names();

/// What a conversion needs beyond the payload.
struct Conversion {
  std::int64_t stamp_offset_ns = 0;      ///< added to packet stamps on the way out, removed on the way in
  std::string frame_id;                  ///< PoseStamped: header.frame_id written (and, if set, required on receipt)
  std::vector<std::string> joint_names;  ///< JointState: names of the joints, in order
  int image_width = 0;                   ///< Detection2DArray -> Detections: the image size [px], 0 = unknown
  int image_height = 0;
  /// sensor_msgs/Image -> Image: who owns the received pixels (buffer, capacity). Empty: the Image frees
  /// them with dds_free.
  std::function<std::shared_ptr<std::uint8_t[]>(std::uint8_t*, std::size_t)> adopt_pixels;
};

/// Builds the C sample of `kind` from `packet` (which must hold the kind's pipekit type) and hands it
/// to `use`. The sample borrows the packet's memory (image pixels are not copied) and lives only
/// during the call. Throws std::runtime_error for a payload the message cannot carry.
void with_sample(MessageKind kind, const Packet& packet, const Conversion& conv,
                 const std::function<void(const void* sample)>& use);

/// Makes a packet from a received C sample of `kind`. Large buffers (image pixels) are taken over
/// from the sample, which is left without them (still to be freed with dds_sample_free). Throws
/// std::runtime_error, naming the field, for a message that does not describe a valid payload.
[[nodiscard]] Packet packet_from_sample(MessageKind kind, void* sample, const Conversion& conv, std::uint64_t sequence);

/// Seconds and nanoseconds of builtin_interfaces/Time for a nanosecond count (floor division: the
/// nanoseconds are always 0 ... 999999999).
struct RosTime {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};
[[nodiscard]] RosTime to_ros_time(std::int64_t ns);
[[nodiscard]] std::int64_t from_ros_time(std::int32_t sec, std::uint32_t nanosec);

/// First and last stamp of a stream, for the nodes' end-of-run lines: "stamps 0.000000000 ... 0.366666667 s".
struct StampRange {
  std::int64_t first_ns = 0;
  std::int64_t last_ns = 0;
  std::uint64_t count = 0;
  void add(std::int64_t ns) {
    if (count++ == 0) first_ns = ns;
    last_ns = ns;
  }
  [[nodiscard]] std::string str() const;
};

}  // namespace pipekit::dds
