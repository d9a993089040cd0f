#include "topic.hpp"

#include <cctype>

namespace pipekit::dds {

std::optional<std::string> check_ros_topic(const std::string& name) {
  if (name.empty()) return "the topic name is empty";
  if (name.find('~') != std::string::npos || name.find('{') != std::string::npos)
    return "topic '" + name + "' uses ~ or {} substitution, which only a ROS node can expand; write the full name";
  if (name == "/") return "topic '/' names no topic";
  if (name.back() == '/') return "topic '" + name + "' ends with '/'";
  if (name.find("//") != std::string::npos) return "topic '" + name + "' contains '//'";
  std::size_t token_start = name.front() == '/' ? 1 : 0;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '/') {
      token_start = i + 1;
      continue;
    }
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_')
      return "topic '" + name + "' contains '" + std::string(1, c) + "': ROS 2 names hold letters, digits, '_' and '/'";
    if (i == token_start && std::isdigit(static_cast<unsigned char>(c)) != 0)
      return "topic '" + name + "': a name part may not start with a digit";
  }
  if (name.size() + 3 > 255) return "topic '" + name + "' is longer than the 252 characters ROS 2 allows";
  return std::nullopt;
}

std::string dds_topic_name(const std::string& ros_name) {
  return "rt/" + (ros_name.front() == '/' ? ros_name.substr(1) : ros_name);
}

}  // namespace pipekit::dds
