#pragma once
// Joining a DDS domain: the Cyclone DDS configuration the bridge generates, its checks, and the
// participant every dds node of one process shares per domain.
//
// By default a domain is confined to the loopback interface: Cyclone binds to 127.0.0.1 only,
// multicast is off, and participants find each other by unicast discovery to 127.0.0.1. Opening it to a
// network takes an explicit `interface:` (an address or an interface name) with `peers:` or
// `multicast: true`, or a complete Cyclone XML file in `config:`.

#include <dds/dds.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pipekit::dds {

/// Highest usable domain id: the RTPS port of participant index 31 on domain 232 is 65473; one more
/// domain and the ports leave the 16-bit range.
inline constexpr int kMaxDomainId = 232;
/// Participants per domain and host (Cyclone's participant indices 0 ... this).
inline constexpr int kMaxParticipantIndex = 31;

struct DomainConfig {
  int domain_id = 0;
  std::string interface = "127.0.0.1";  ///< an IPv4 address or an interface name of this host
  std::vector<std::string> peers;       ///< unicast discovery peers; empty on loopback: 127.0.0.1
  bool multicast = false;               ///< allow multicast (discovery and data)
  std::string config_file;              ///< non-empty: a Cyclone XML file used instead of all the above
};

/// A configuration problem, with the parameter it is about.
struct DomainProblem {
  std::string param;
  std::string message;
};

/// Checks a configuration against this host: the domain id's range, that the interface exists, that
/// discovery can find anyone. Empty when it is usable.
[[nodiscard]] std::optional<DomainProblem> check_domain_config(const DomainConfig& c);

/// True for 127.0.0.0/8 addresses and the loopback interface's name.
[[nodiscard]] bool is_loopback(const std::string& interface);

/// The Cyclone XML for `c` (not for a config_file configuration).
[[nodiscard]] std::string cyclone_config_xml(const DomainConfig& c);

/// This host's IPv4 interfaces, "lo 127.0.0.1, eth0 192.168.1.5", for error messages.
[[nodiscard]] std::string describe_interfaces();

/// A DDS participant on one domain. Every node of the process that uses the same domain (with the same
/// configuration) shares it; the domain is closed with the last one.
class Participant {
 public:
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  ~Participant();
  [[nodiscard]] dds_entity_t handle() const { return participant_; }
  [[nodiscard]] int domain_id() const { return domain_id_; }
  /// How the domain was configured, for messages: "domain 7 on 127.0.0.1 (loopback only)".
  [[nodiscard]] const std::string& description() const { return description_; }

  /// Joins (or shares) the domain. Throws std::runtime_error with a message naming the domain, the
  /// interface and what to change.
  static std::shared_ptr<Participant> join(const DomainConfig& c);

 private:
  Participant() = default;
  int domain_id_ = 0;
  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
  std::string key_;
  std::string description_;
};

/// "DDS error -3 (Bad parameter)" style text for a Cyclone return code.
[[nodiscard]] std::string dds_error_text(dds_return_t rc);

}  // namespace pipekit::dds
