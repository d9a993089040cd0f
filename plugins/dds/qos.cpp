#include "qos.hpp"

#include <cmath>
#include <stdexcept>

namespace pipekit::dds {

QosPtr make_qos(const QosConfig& c) {
  QosPtr q(dds_create_qos());
  if (c.reliability == "reliable") {
    dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE,
                         static_cast<dds_duration_t>(std::llround(c.max_blocking_s * 1e9)));
  } else if (c.reliability == "best_effort") {
    dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  } else {
    throw std::invalid_argument("reliability '" + c.reliability + "' is neither reliable nor best_effort");
  }
  if (c.history_depth < 0) throw std::invalid_argument("history depth " + std::to_string(c.history_depth) + " is negative");
  if (c.history_depth == 0)
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, 0);
  else
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, c.history_depth);
  if (c.durability == "volatile")
    dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  else if (c.durability == "transient_local")
    dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  else
    throw std::invalid_argument("durability '" + c.durability + "' is neither volatile nor transient_local");
  // ROS 2 (rmw_cyclonedds) writes plain CDR: XCDR1, little endian where the host is.
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q.get(), 1, &xcdr1);
  return q;
}

std::string describe_qos(const QosConfig& c) {
  return c.reliability + ", " + (c.history_depth == 0 ? std::string("keep all") : "keep last " + std::to_string(c.history_depth)) +
         ", " + c.durability;
}

}  // namespace pipekit::dds
