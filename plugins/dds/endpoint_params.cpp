#include "endpoint_params.hpp"

#include <ctime>
#include <stdexcept>

#include "topic.hpp"

namespace pipekit::dds {

void EndpointParams::visit(ParamVisitor& v) {
  v.field("topic", topic, "ROS 2 topic name (\"/camera/image\"); on DDS it is rt/camera/image").required();
  v.field("message", message, "the message type on the wire; it decides which port carries the payload")
      .required()
      .choices(message_names());
  v.field("ros_prefix", ros_prefix, "true: the ROS 2 topic convention (rt/ + name); false: topic is the DDS name as is");
  v.field("domain_id", domain_id, "DDS domain (ROS_DOMAIN_ID)").range(0, kMaxDomainId);
  v.field("interface", interface,
          "the one network interface DDS uses: an IPv4 address or an interface name; 127.0.0.1 keeps it on this host");
  v.field("peers", peers,
          "unicast discovery peers (IPv4 addresses); empty on loopback means 127.0.0.1");
  v.field("multicast", multicast, "allow multicast discovery and data on the interface");
  v.field("config", config,
          "a Cyclone DDS XML configuration used instead of interface, peers and multicast (which must stay unset)");
  v.field("reliability", reliability, "reliable: retransmit until acknowledged; best_effort: never resend")
      .choices({"reliable", "best_effort"});
  v.field("history_depth", history_depth, "samples kept per writer and reader (keep last N); 0 = keep all")
      .range(0, 100000);
  v.field("durability", durability, "transient_local: a late subscriber gets the last history_depth samples")
      .choices({"volatile", "transient_local"});
  v.field("max_blocking_s", max_blocking_s,
          "reliable: longest a write waits for a slow subscriber before the node fails")
      .unit("s")
      .range(0.001, 3600);
  v.field("clock", clock,
          "run: header.stamp is the packet's timestamp as is; system: converted to and from the system clock "
          "(ROS 2 time; hosts kept in step by NTP or PTP)")
      .choices({"run", "system"});
}

void Endpoint::open(const Config& cfg, const EndpointParams& p, bool publishing) {
  message = find_message(p.message);
  if (message == nullptr) cfg.fail("message", "unknown message '" + p.message + "'");
  if (!publishing && !message->subscribable)
    cfg.fail("message", std::string(message->ros_type) + " cannot be subscribed to: it does not hold a whole " +
                            message->pipekit_type + " (dds_publisher only)");
  ros_topic = p.topic;
  if (p.ros_prefix) {
    if (auto why = check_ros_topic(p.topic)) cfg.fail("topic", *why);
    dds_topic = dds_topic_name(p.topic);
  } else {
    if (p.topic.empty() || p.topic.size() > 255) cfg.fail("topic", "the DDS topic name must have 1 ... 255 characters");
    dds_topic = p.topic;
  }
  DomainConfig dc;
  dc.domain_id = p.domain_id;
  dc.interface = p.interface;
  dc.peers = p.peers;
  dc.multicast = p.multicast;
  if (!p.config.value.empty()) {
    if (p.interface != "127.0.0.1" || !p.peers.empty() || p.multicast)
      cfg.fail("config", "config replaces interface, peers and multicast: set either the file or those");
    dc.config_file = p.config.string();
  }
  if (auto problem = check_domain_config(dc)) cfg.fail(problem->param, problem->message);
  qos.reliability = p.reliability;
  qos.history_depth = p.history_depth;
  qos.durability = p.durability;
  qos.max_blocking_s = p.max_blocking_s;
  system_clock = p.clock == "system";
  try {
    participant = Participant::join(dc);
  } catch (const std::exception& e) {
    cfg.fail(dc.config_file.empty() ? "interface" : "config", e.what());
  }
  topic = dds_create_topic(participant->handle(), message->descriptor, dds_topic.c_str(), nullptr, nullptr);
  if (topic < 0)
    cfg.fail("topic", "cannot create DDS topic '" + dds_topic + "' of type " + message->dds_type + ": " +
                          dds_error_text(topic) + " (the same topic name with another type in this process?)");
}

void Endpoint::close() {
  if (topic > 0) dds_delete(topic);
  topic = 0;
  participant.reset();
}

std::string Endpoint::describe() const {
  return dds_topic + " (" + (message != nullptr ? message->ros_type : "?") + ", " +
         (participant ? participant->description() : std::string("no domain")) + ", " + describe_qos(qos) + ")";
}

std::int64_t system_clock_offset_ns(const Context& ctx) {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  const std::int64_t sys = static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
  return sys - ctx.now().ns;
}

}  // namespace pipekit::dds
