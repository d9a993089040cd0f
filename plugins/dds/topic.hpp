#pragma once
// ROS 2 topic names and their DDS names: "/camera/image" and "camera/image" are both DDS topic
// "rt/camera/image" (ROS 2 puts every topic under the root namespace when a node has none).

#include <optional>
#include <string>

namespace pipekit::dds {

/// Why `name` is not a fully qualified or relative ROS 2 topic name, or nothing when it is one. Names
/// with ~ or {substitutions} are refused: there is no ROS node here to expand them.
[[nodiscard]] std::optional<std::string> check_ros_topic(const std::string& name);

/// The DDS topic for a ROS 2 topic name: "rt" + "/" + the name without its leading slash.
[[nodiscard]] std::string dds_topic_name(const std::string& ros_name);

}  // namespace pipekit::dds
