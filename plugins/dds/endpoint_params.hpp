#pragma once
// The parameters dds_publisher and dds_subscriber share: the topic and its message, the domain and
// how it is reached, the QoS, the clock of the stamps. Each node's Params embeds one and visits it.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "domain.hpp"
#include "messages.hpp"
#include "pipekit/node.hpp"
#include "pipekit/params.hpp"
#include "qos.hpp"

namespace pipekit::dds {

struct EndpointParams {
  std::string topic;
  std::string message;
  bool ros_prefix = true;
  int domain_id = 0;
  std::string interface = "127.0.0.1";
  std::vector<std::string> peers;
  bool multicast = false;
  Path config;
  std::string reliability = "reliable";
  int history_depth = 10;
  std::string durability = "volatile";
  double max_blocking_s = 5.0;
  std::string clock = "run";

  void visit(ParamVisitor& v);
};

/// What configure() made of EndpointParams.
struct Endpoint {
  const MessageInfo* message = nullptr;
  std::string dds_topic;  ///< "rt/camera/image"
  std::string ros_topic;  ///< as written
  QosConfig qos;
  std::shared_ptr<Participant> participant;
  dds_entity_t topic = 0;
  bool system_clock = false;

  /// Checks the parameters (cfg.fail on the first problem), joins the domain and creates the topic.
  /// `publishing`: a node that writes (published-only messages allowed).
  void open(const Config& cfg, const EndpointParams& p, bool publishing);
  /// Deletes the topic and lets go of the domain (after the node's reader or writer is deleted).
  void close();
  /// "rt/camera/image (sensor_msgs/msg/Image, domain 0 on 127.0.0.1 (loopback only))", for messages.
  [[nodiscard]] std::string describe() const;
};

/// The offset from the run's clock to the system clock (CLOCK_REALTIME), now [ns].
[[nodiscard]] std::int64_t system_clock_offset_ns(const Context& ctx);

}  // namespace pipekit::dds
