#include "dds_publisher.hpp"
#include "dds_subscriber.hpp"
#include "pipekit/plugin.hpp"
#include "sim_world_mirror.hpp"

PIPEKIT_PLUGIN("dds", "Cyclone DDS bridge nodes, wire-compatible with ROS 2 (rt/ topics, ROS 2 message types)") {
  using namespace pipekit::dds;
  registrar.add_node<DdsPublisher>("dds_publisher");
  registrar.add_node<DdsSubscriber>("dds_subscriber");
  registrar.add_node<SimWorldMirror>("sim_world_mirror");
}
