// The domain configuration the bridge generates (loopback only unless told otherwise), its checks, and
// the QoS made of the node parameters.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "domain.hpp"
#include "qos.hpp"

namespace pipekit::dds {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(Domain, LoopbackByDefault) {
  const DomainConfig c;
  EXPECT_FALSE(check_domain_config(c).has_value());
  const std::string x = cyclone_config_xml(c);
  EXPECT_THAT(x, HasSubstr("<NetworkInterface address=\"127.0.0.1\"/>"));
  EXPECT_THAT(x, HasSubstr("<AllowMulticast>false</AllowMulticast>"));
  EXPECT_THAT(x, HasSubstr("<Peers><Peer address=\"127.0.0.1\"/></Peers>"));
  EXPECT_THAT(x, HasSubstr("<Domain Id=\"0\">"));
}

TEST(Domain, NamedInterfaceMulticastAndPeers) {
  DomainConfig c;
  c.domain_id = 12;
  c.interface = "lo";
  c.peers = {"127.0.0.1", "127.0.0.2"};
  EXPECT_FALSE(check_domain_config(c).has_value());
  const std::string x = cyclone_config_xml(c);
  EXPECT_THAT(x, HasSubstr("<NetworkInterface name=\"lo\"/>"));
  EXPECT_THAT(x, HasSubstr("<Peer address=\"127.0.0.2\"/>"));
  EXPECT_THAT(x, HasSubstr("<Domain Id=\"12\">"));
}

TEST(Domain, Errors) {
  DomainConfig c;
  c.domain_id = 233;
  auto p = check_domain_config(c);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->param, "domain_id");
  EXPECT_EQ(p->message, "domain id 233 is outside 0 ... 232 (higher ids put the RTPS ports beyond 65535)");

  c = {};
  c.interface = "192.0.2.77";  // TEST-NET-1: on no host
  p = check_domain_config(c);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->param, "interface");
  EXPECT_THAT(p->message, HasSubstr("interface '192.0.2.77' is not an IPv4 address or interface name of this host (it has: "));
  EXPECT_THAT(p->message, HasSubstr("lo 127.0.0.1"));

  c = {};
  c.peers = {"host.example"};
  p = check_domain_config(c);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->param, "peers");
  EXPECT_EQ(p->message, "peer 'host.example' is not an IPv4 address");

  c = {};
  c.config_file = "/nonexistent/cyclone.xml";
  p = check_domain_config(c);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->param, "config");
  EXPECT_EQ(p->message, "Cyclone configuration file '/nonexistent/cyclone.xml' does not exist");
}

TEST(Domain, ParticipantsAreSharedPerDomainAndConflictsRefused) {
  DomainConfig c;
  c.domain_id = 200 + static_cast<int>(::getpid() % 30);
  auto a = Participant::join(c);
  auto b = Participant::join(c);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(a->description(), "domain " + std::to_string(c.domain_id) + " on 127.0.0.1 (loopback only)");
  DomainConfig other = c;
  other.interface = "lo";
  EXPECT_THAT([&] { (void)Participant::join(other); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr(
                  "is already open in this process as domain " + std::to_string(c.domain_id) +
                  " on 127.0.0.1 (loopback only); every dds node of one pipeline on a domain must use the same")));
  a.reset();
  b.reset();
  // Closed with the last user: it can be opened again, with another configuration.
  EXPECT_NE(Participant::join(other), nullptr);
}

TEST(Domain, ConfigFileIsUsedAsIs) {
  const std::string path = "/tmp/pipekit-dds-config-" + std::to_string(::getpid()) + ".xml";
  {
    std::ofstream f(path);
    f << "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
         "</Interfaces><AllowMulticast>false</AllowMulticast></General></Domain></CycloneDDS>\n";
  }
  DomainConfig c;
  c.domain_id = 170 + static_cast<int>(::getpid() % 30);
  c.config_file = path;
  auto p = Participant::join(c);
  EXPECT_THAT(p->description(), HasSubstr("(Cyclone configuration " + path + ")"));
  p.reset();
  {
    std::ofstream f(path);
    f << "<CycloneDDS><Domain><General><NoSuchSetting>1</NoSuchSetting></General></Domain></CycloneDDS>\n";
  }
  EXPECT_THAT([&] { (void)Participant::join(c); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("cannot open domain")));
  std::remove(path.c_str());
}

TEST(Qos, FromParameters) {
  QosConfig c;
  auto q = make_qos(c);
  dds_reliability_kind_t rel{};
  dds_duration_t block = 0;
  ASSERT_TRUE(dds_qget_reliability(q.get(), &rel, &block));
  EXPECT_EQ(rel, DDS_RELIABILITY_RELIABLE);
  EXPECT_EQ(block, DDS_SECS(5));
  dds_history_kind_t hist{};
  int32_t depth = 0;
  ASSERT_TRUE(dds_qget_history(q.get(), &hist, &depth));
  EXPECT_EQ(hist, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, 10);
  dds_durability_kind_t dur{};
  ASSERT_TRUE(dds_qget_durability(q.get(), &dur));
  EXPECT_EQ(dur, DDS_DURABILITY_VOLATILE);
  uint32_t n = 0;
  dds_data_representation_id_t* reps = nullptr;
  ASSERT_TRUE(dds_qget_data_representation(q.get(), &n, &reps));
  ASSERT_EQ(n, 1U);
  EXPECT_EQ(reps[0], DDS_DATA_REPRESENTATION_XCDR1);
  dds_free(reps);
  EXPECT_EQ(describe_qos(c), "reliable, keep last 10, volatile");

  c.reliability = "best_effort";
  c.history_depth = 0;
  c.durability = "transient_local";
  q = make_qos(c);
  ASSERT_TRUE(dds_qget_reliability(q.get(), &rel, &block));
  EXPECT_EQ(rel, DDS_RELIABILITY_BEST_EFFORT);
  ASSERT_TRUE(dds_qget_history(q.get(), &hist, &depth));
  EXPECT_EQ(hist, DDS_HISTORY_KEEP_ALL);
  ASSERT_TRUE(dds_qget_durability(q.get(), &dur));
  EXPECT_EQ(dur, DDS_DURABILITY_TRANSIENT_LOCAL);
  EXPECT_EQ(describe_qos(c), "best_effort, keep all, transient_local");

  c.reliability = "sometimes";
  EXPECT_THAT([&] { (void)make_qos(c); },
              ::testing::ThrowsMessage<std::invalid_argument>("reliability 'sometimes' is neither reliable nor best_effort"));
}

}  // namespace
}  // namespace pipekit::dds
