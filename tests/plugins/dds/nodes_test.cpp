// dds_publisher and dds_subscriber through the SDK harness, loaded from the built plugin: a publisher
// and a subscriber in one process (two harnesses on two threads) exchange packets with their stamps;
// QoS that cannot match, parameters that cannot work and packets on the wrong input fail with clear
// messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <future>
#include <thread>

#include "dds_test_util.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::dds::test {
namespace {

using ::testing::HasSubstr;
using pipekit::testing::NodeHarness;

std::string params(const std::string& topic, const std::string& message, int domain, const std::string& extra = "") {
  return "{topic: '" + topic + "', message: " + message + ", domain_id: " + std::to_string(domain) +
         (extra.empty() ? "" : ", " + extra) + "}";
}

std::string configure_error(const std::string& type, const std::string& yaml) {
  try {
    NodeHarness h(type, yaml);
    if (type == "dds_publisher") h.push("image", Image::allocate(2, 2, PixelFormat::kGray8), Timestamp(0));
    const Status s = h.run();
    return s.is_ok() ? "(ok)" : s.message();
  } catch (const std::exception& e) {
    return e.what();
  }
}

TEST(DdsNodes, ImagesRoundTripWithStampsAndPixels) {
  const int domain = unique_domain(1);
  const std::string topic = unique_topic("images");
  constexpr int kFrames = 5;
  auto sub = std::async(std::launch::async, [&] {
    NodeHarness h("dds_subscriber", params(topic, "sensor_msgs/msg/Image", domain, "history_depth: 0, count: 5, timeout_s: 10"));
    const Status s = h.run();
    return std::make_pair(s, h.outputs("image"));
  });
  NodeHarness pub("dds_publisher", params(topic, "sensor_msgs/msg/Image", domain, "history_depth: 0, wait_for_subscribers: 1"));
  for (int i = 0; i < kFrames; ++i) {
    Image im = Image::allocate(1920, 1080, PixelFormat::kBgr8, "color");
    for (std::size_t k = 0; k < im.size_bytes(); k += 4099) im.mutable_data()[k] = static_cast<std::uint8_t>(i + k);
    pub.push("image", std::move(im), Timestamp(1'000'000'000LL * i + 33'333'333LL));
  }
  ASSERT_EQ(pub.run(), Status::ok());
  const auto [status, got] = sub.get();
  ASSERT_TRUE(status.is_ok()) << status.message();
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(got[i].timestamp().ns, 1'000'000'000LL * i + 33'333'333LL);
    const auto& im = got[i].get<Image>();
    EXPECT_EQ(im.width, 1920);
    EXPECT_EQ(im.height, 1080);
    EXPECT_EQ(im.frame_id, "color");
    for (std::size_t k = 0; k < im.size_bytes(); k += 4099)
      ASSERT_EQ(im.data()[k], static_cast<std::uint8_t>(i + k)) << "frame " << i << " byte " << k;
  }
}

TEST(DdsNodes, DetectionsRoundTripAndEndWithThePublisher) {
  const int domain = unique_domain(2);
  const std::string topic = unique_topic("detections");
  // No count: the subscriber ends when the publisher has gone.
  auto sub = std::async(std::launch::async, [&] {
    NodeHarness h("dds_subscriber", params(topic, "vision_msgs/msg/Detection2DArray", domain,
                                           "history_depth: 0, timeout_s: 10, image_width: 1920, image_height: 1080"));
    const Status s = h.run();
    return std::make_pair(s, h.outputs("detections"));
  });
  NodeHarness pub("dds_publisher",
                  params(topic, "vision_msgs/msg/Detection2DArray", domain, "history_depth: 0, wait_for_subscribers: 1"));
  for (int i = 0; i < 20; ++i) {
    Detections d;
    d.frame_id = "color";
    d.items.push_back({i % 20 + 1, "object" + std::to_string(i), 0.5F, {10.0F * i, 20, 10.0F * i + 8, 40}});
    pub.push("detections", std::move(d), Timestamp(100 + i));
  }
  ASSERT_EQ(pub.run(), Status::ok());
  const auto [status, got] = sub.get();
  ASSERT_TRUE(status.is_ok()) << status.message();
  ASSERT_EQ(got.size(), 20U);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(got[i].timestamp().ns, 100 + i);
    const auto& d = got[i].get<Detections>();
    EXPECT_EQ(d.image_width, 1920);
    ASSERT_EQ(d.items.size(), 1U);
    EXPECT_EQ(d.items[0].class_id, i % 20 + 1);
    EXPECT_EQ(d.items[0].label, "object" + std::to_string(i));
    EXPECT_EQ(d.items[0].box.x1, 10.0F * i);
  }
}

TEST(DdsNodes, TransientLocalReachesALateSubscriber) {
  const int domain = unique_domain(3);
  const std::string topic = unique_topic("latched");
  // Another process (raw_reader's writer mode) has written twice before the subscriber exists and
  // stays; with transient_local and depth 1 the subscriber still gets the last sample.
  const std::string cmd = std::string(PIPEKIT_DDS_RAW_READER) + " " + std::to_string(domain) + " rt" + topic + " latched_writer 2";
  FILE* writer = ::popen(cmd.c_str(), "r");
  ASSERT_NE(writer, nullptr);
  char line[64] = {};
  ASSERT_NE(std::fgets(line, sizeof line, writer), nullptr);
  ASSERT_STREQ(line, "written\n");
  NodeHarness sub("dds_subscriber", params(topic, "pipekit_msgs/msg/LocalisedObjects", domain,
                                           "durability: transient_local, history_depth: 1, count: 1, timeout_s: 10"));
  const Status s = sub.run();
  ::pclose(writer);
  ASSERT_TRUE(s.is_ok()) << s.message();
  ASSERT_EQ(sub.outputs("localised_objects").size(), 1U);
  EXPECT_EQ(sub.outputs("localised_objects")[0].timestamp().ns, 7);  // the last one, history depth 1
  EXPECT_EQ(sub.values<LocalisedObjects>("localised_objects")[0].items.size(), 3U);
}

TEST(DdsNodes, IncompatibleQosNeverMatches) {
  const int domain = unique_domain(4);
  const std::string topic = unique_topic("qos");
  // A reliable reader does not match a best-effort writer: the publisher waits for a subscriber in vain.
  NodeHarness sub_keeper("dds_subscriber", params(topic, "sensor_msgs/msg/Image", domain, "count: 1, timeout_s: 0.5"));
  auto sub = std::async(std::launch::async, [&] { return sub_keeper.run(); });
  NodeHarness pub("dds_publisher", params(topic, "sensor_msgs/msg/Image", domain,
                                          "reliability: best_effort, wait_for_subscribers: 1, wait_timeout_s: 0.3"));
  pub.push("image", Image::allocate(2, 2, PixelFormat::kGray8), Timestamp(0));
  const Status ps = pub.run();
  ASSERT_FALSE(ps.is_ok());
  EXPECT_THAT(ps.message(), HasSubstr("no 1 subscriber(s) on rt" + topic + " (sensor_msgs/msg/Image, domain " +
                                      std::to_string(domain) + " on 127.0.0.1 (loopback only), best_effort, keep last 10, "
                                      "volatile) within 0.300000 s (0 matched): is the other side running, on the same "
                                      "domain, interface and QoS?"));
  const Status ss = sub.get();
  ASSERT_FALSE(ss.is_ok());
  EXPECT_THAT(ss.message(), HasSubstr("no publisher on rt" + topic + " (sensor_msgs/msg/Image, domain " +
                                      std::to_string(domain) + " on 127.0.0.1 (loopback only), reliable, keep last 10, "
                                      "volatile) within timeout_s = 0.5 s: is the other side running, on the same "
                                      "domain, interface, message type and QoS?"));
}

TEST(DdsNodes, ConfigurationErrors) {
  const std::string img = "message: sensor_msgs/msg/Image";
  EXPECT_THAT(configure_error("dds_publisher", "{topic: '/a//b', " + img + "}"), HasSubstr("topic '/a//b' contains '//'"));
  EXPECT_THAT(configure_error("dds_publisher", "{topic: /a, " + img + ", interface: 192.0.2.77}"),
              HasSubstr("interface '192.0.2.77' is not an IPv4 address or interface name of this host"));
  EXPECT_THAT(configure_error("dds_publisher", "{topic: /a, " + img + ", interface: 127.0.0.1, multicast: true}"),
              HasSubstr("does not support multicast; set multicast: false and list peers"));
  EXPECT_THAT(configure_error("dds_publisher", "{topic: /a, " + img + ", domain_id: 233}"), HasSubstr("domain_id"));
  EXPECT_THAT(configure_error("dds_publisher", "{topic: /a, " + img + ", config: /etc/hostname, peers: [127.0.0.1]}"),
              HasSubstr("config replaces interface, peers and multicast: set either the file or those"));
  EXPECT_THAT(configure_error("dds_subscriber", "{topic: /a, message: sensor_msgs/msg/JointState}"),
              HasSubstr("sensor_msgs/msg/JointState cannot be subscribed to: it does not hold a whole pipekit/RobotState "
                        "(dds_publisher only)"));
  EXPECT_THAT(configure_error("dds_subscriber", "{topic: /a, message: std_msgs/msg/String}"), HasSubstr("message"));
}

TEST(DdsNodes, PacketOnTheWrongInput) {
  NodeHarness pub("dds_publisher", params(unique_topic("wrong"), "sensor_msgs/msg/Image", unique_domain(5)));
  pub.push("detections", Detections{}, Timestamp(0));
  const Status s = pub.run();
  ASSERT_FALSE(s.is_ok());
  EXPECT_THAT(s.message(), HasSubstr("a packet arrived on input 'detections' but message sensor_msgs/msg/Image is "
                                     "published from input 'image'"));
}

}  // namespace
}  // namespace pipekit::dds::test
