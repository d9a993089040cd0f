#pragma once
// DDS quality of service from node parameters, with the ROS 2 defaults (reliable, keep last 10,
// volatile), and XCDR1 as the data representation ROS 2 uses.

#include <dds/dds.h>

#include <memory>
#include <optional>
#include <string>

namespace pipekit::dds {

struct QosConfig {
  std::string reliability = "reliable";  ///< "reliable" or "best_effort"
  int history_depth = 10;                ///< keep last N; 0 = keep all
  std::string durability = "volatile";   ///< "volatile" or "transient_local"
  double max_blocking_s = 5.0;           ///< reliable writers: longest wait for a slow reader [s]
};

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

/// The QoS for a writer or reader. Throws std::invalid_argument for values outside the choices.
[[nodiscard]] QosPtr make_qos(const QosConfig& c);

/// "reliable, keep last 10, volatile", for logs and errors.
[[nodiscard]] std::string describe_qos(const QosConfig& c);

}  // namespace pipekit::dds
