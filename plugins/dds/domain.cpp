#include "domain.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>

namespace pipekit::dds {

namespace {

struct HostInterface {
  std::string name;
  std::string address;
  bool up = false;
  bool multicast = false;
};

std::vector<HostInterface> host_interfaces() {
  std::vector<HostInterface> out;
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return out;
  for (ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || a->ifa_addr->sa_family != AF_INET) continue;
    char buf[INET_ADDRSTRLEN] = {};
    const auto* sin = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
    ::inet_ntop(AF_INET, &sin->sin_addr, buf, sizeof buf);
    out.push_back({a->ifa_name, buf, (a->ifa_flags & IFF_UP) != 0, (a->ifa_flags & IFF_MULTICAST) != 0});
  }
  ::freeifaddrs(list);
  return out;
}

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return ::inet_pton(AF_INET, s.c_str(), &a) == 1;
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::vector<std::string> effective_peers(const DomainConfig& c) {
  if (!c.peers.empty()) return c.peers;
  if (is_loopback(c.interface) && !c.multicast) return {"127.0.0.1"};
  return {};
}

std::string describe(const DomainConfig& c) {
  if (!c.config_file.empty()) return "domain " + std::to_string(c.domain_id) + " (Cyclone configuration " + c.config_file + ")";
  std::string d = "domain " + std::to_string(c.domain_id) + " on " + c.interface;
  if (is_loopback(c.interface)) d += " (loopback only)";
  return d;
}

// Recursive: a participant that fails half-way is destroyed inside join().
std::recursive_mutex& registry_mutex() {
  static std::recursive_mutex m;
  return m;
}
struct RegistryEntry {
  std::string key;
  std::weak_ptr<Participant> participant;
};
std::map<int, RegistryEntry>& registry() {
  static std::map<int, RegistryEntry> r;
  return r;
}

}  // namespace

std::string dds_error_text(dds_return_t rc) {
  return "DDS error " + std::to_string(rc) + " (" + dds_strretcode(rc) + ")";
}

bool is_loopback(const std::string& interface) {
  if (interface == "lo") return true;
  in_addr a{};
  if (::inet_pton(AF_INET, interface.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 24) == 127;
}

std::string describe_interfaces() {
  std::string s;
  for (const HostInterface& i : host_interfaces()) {
    if (!s.empty()) s += ", ";
    s += i.name + " " + i.address + (i.up ? "" : " (down)");
  }
  return s.empty() ? "none" : s;
}

std::optional<DomainProblem> check_domain_config(const DomainConfig& c) {
  if (c.domain_id < 0 || c.domain_id > kMaxDomainId)
    return DomainProblem{"domain_id", "domain id " + std::to_string(c.domain_id) + " is outside 0 ... " +
                                          std::to_string(kMaxDomainId) +
                                          " (higher ids put the RTPS ports beyond 65535)"};
  if (!c.config_file.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(c.config_file, ec))
      return DomainProblem{"config", "Cyclone configuration file '" + c.config_file + "' does not exist"};
    return std::nullopt;
  }
  if (c.interface.empty()) return DomainProblem{"interface", "interface is empty: give an address (127.0.0.1) or a name (eth0)"};
  const auto ifs = host_interfaces();
  const HostInterface* found = nullptr;
  for (const HostInterface& i : ifs)
    if (i.address == c.interface || i.name == c.interface) found = &i;
  if (found == nullptr)
    return DomainProblem{"interface", "interface '" + c.interface + "' is not an IPv4 address or interface name of this host (it has: " +
                                          describe_interfaces() + ")"};
  if (!found->up) return DomainProblem{"interface", "interface '" + c.interface + "' is down"};
  if (c.multicast && !found->multicast)
    return DomainProblem{"multicast", "interface '" + c.interface + "' (" + found->name +
                                          ") does not support multicast; set multicast: false and list peers"};
  for (const std::string& p : c.peers)
    if (!is_ipv4(p)) return DomainProblem{"peers", "peer '" + p + "' is not an IPv4 address"};
  if (!c.multicast && effective_peers(c).empty())
    return DomainProblem{"peers", "with multicast off, discovery on '" + c.interface +
                                      "' needs the other hosts' addresses: set peers: [ADDRESS, ...] or multicast: true"};
  return std::nullopt;
}

std::string cyclone_config_xml(const DomainConfig& c) {
  std::string x = "<CycloneDDS><Domain Id=\"" + std::to_string(c.domain_id) + "\"><General><Interfaces>";
  if (is_ipv4(c.interface))
    x += "<NetworkInterface address=\"" + xml_escape(c.interface) + "\"/>";
  else
    x += "<NetworkInterface name=\"" + xml_escape(c.interface) + "\"/>";
  x += "</Interfaces><AllowMulticast>";
  x += c.multicast ? "true" : "false";
  x += "</AllowMulticast>";
  // Loopback has a 64 kB MTU: whole RTPS messages of up to 64 kB cut the number of datagrams (and
  // fragments to reassemble) by four; on a network, Cyclone's default (14720 B) stands.
  if (is_loopback(c.interface)) x += "<MaxMessageSize>65500B</MaxMessageSize>";
  x += "</General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>" +
       std::to_string(kMaxParticipantIndex) + "</MaxAutoParticipantIndex>";
  const auto peers = effective_peers(c);
  if (!peers.empty()) {
    x += "<Peers>";
    for (const std::string& p : peers) x += "<Peer address=\"" + xml_escape(p) + "\"/>";
    x += "</Peers>";
  }
  x += "</Discovery>";
  // Large samples (a 1080p frame is 6 MB): a receive buffer of up to 8 MB (as much as the kernel
  // grants; never a failure) and 8 MB of unacknowledged data per writer before it throttles. With
  // Cyclone's defaults a 6 MB sample stream runs at 2 to 4 samples per second on loopback.
  x += "<Internal><SocketReceiveBufferSize min=\"default\" max=\"8MB\"/><Watermarks><WhcHigh>8MB</WhcHigh></Watermarks></Internal>";
  x += "</Domain></CycloneDDS>";
  return x;
}

Participant::~Participant() {
  // Under the registry's lock: a join() of the same domain must not create it before it is deleted.
  std::lock_guard lock(registry_mutex());
  if (participant_ > 0) dds_delete(participant_);
  if (domain_ > 0) dds_delete(domain_);
  // The registry's entry expires with this object; the next join() replaces it.
}

std::shared_ptr<Participant> Participant::join(const DomainConfig& c) {
  if (auto problem = check_domain_config(c)) throw std::runtime_error(problem->message);
  const std::string config =
      c.config_file.empty() ? cyclone_config_xml(c) : "file://" + std::filesystem::absolute(c.config_file).string();
  std::lock_guard lock(registry_mutex());
  auto& reg = registry();
  if (auto it = reg.find(c.domain_id); it != reg.end()) {
    if (auto p = it->second.participant.lock()) {
      if (it->second.key != config)
        throw std::runtime_error("domain " + std::to_string(c.domain_id) + " is already open in this process as " +
                                 p->description() + "; every dds node of one pipeline on a domain must use the same "
                                 "interface, peers, multicast and config");
      return p;
    }
  }
  std::shared_ptr<Participant> p(new Participant());
  p->domain_id_ = c.domain_id;
  p->key_ = config;
  p->description_ = describe(c);
  p->domain_ = dds_create_domain(static_cast<dds_domainid_t>(c.domain_id), config.c_str());
  if (p->domain_ < 0) {
    const dds_return_t rc = p->domain_;
    p->domain_ = 0;
    if (rc == DDS_RETCODE_PRECONDITION_NOT_MET)
      throw std::runtime_error("cannot open " + p->description_ + ": other code in this process (a library using "
                               "Cyclone DDS directly) has opened domain " + std::to_string(c.domain_id) +
                               " with a configuration of its own; use another domain_id");
    throw std::runtime_error("cannot open " + p->description_ + ": " + dds_error_text(rc) +
                             (c.config_file.empty() ? std::string() : "; check the configuration file (Cyclone prints the offending element)"));
  }
  p->participant_ = dds_create_participant(static_cast<dds_domainid_t>(c.domain_id), nullptr, nullptr);
  if (p->participant_ < 0) {
    const dds_return_t rc = p->participant_;
    p->participant_ = 0;
    throw std::runtime_error("cannot join " + p->description_ + ": " + dds_error_text(rc) +
                             " (more than " + std::to_string(kMaxParticipantIndex + 1) +
                             " processes on this domain and host, or its ports are taken)");
  }
  reg[c.domain_id] = RegistryEntry{config, p};
  return p;
}

}  // namespace pipekit::dds
