// bench_dds: one side of a two-process measurement of the dds bridge (bench/dds/run.sh runs both).
//
//   bench_dds config DOMAIN                     the Cyclone XML dds_publisher/dds_subscriber generate by
//                                               default (loopback), for ddsperf's CYCLONEDDS_URI
//   bench_dds raw-pub  DOMAIN TOPIC BYTES N     raw Cyclone: N sensor_msgs/Image of BYTES, as fast as
//                                               the reliable reader takes them (keep all)
//   bench_dds raw-sub  DOMAIN TOPIC N           raw Cyclone: takes N, prints samples/s and MB/s
//   bench_dds node-pub DOMAIN TOPIC BYTES N     the dds_publisher node (SDK harness, the real engine):
//                                               the same N images (one shared buffer, as a camera
//                                               driver hands frames over)
//   bench_dds ping     DOMAIN TOPIC BYTES N     raw Cyclone: sends an image on TOPIC, waits for it on
//                                               TOPIC_back, N times; prints round-trip percentiles
//   bench_dds raw-pong DOMAIN TOPIC             raw Cyclone: echoes TOPIC to TOPIC_back
// The pipekit receiving side is pipe-run itself (dds_subscriber -> null_sink, or dds_subscriber ->
// dds_publisher for the pong): bench/dds/run.sh writes those pipelines.
#include <dds/dds.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "domain.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/image.hpp"
#include "qos.hpp"
#include "ros2_msgs.h"

namespace {

using pipekit::dds::DomainConfig;
using pipekit::dds::Participant;
using Clock = std::chrono::steady_clock;

struct Side {
  std::shared_ptr<Participant> participant;
  dds_entity_t topic = 0;
  dds_entity_t back = 0;
};

Side open(int domain, const std::string& topic) {
  DomainConfig c;
  c.domain_id = domain;
  Side s;
  s.participant = Participant::join(c);
  s.topic = dds_create_topic(s.participant->handle(), &sensor_msgs_msg_dds__Image__desc, ("rt" + topic).c_str(), nullptr, nullptr);
  s.back = dds_create_topic(s.participant->handle(), &sensor_msgs_msg_dds__Image__desc, ("rt" + topic + "_back").c_str(), nullptr, nullptr);
  return s;
}

pipekit::dds::QosPtr keep_all() {
  pipekit::dds::QosConfig q;
  q.history_depth = 0;
  q.max_blocking_s = 30;
  return pipekit::dds::make_qos(q);
}

void wait_matched(dds_entity_t e, bool writer) {
  for (int i = 0; i < 3000; ++i) {
    std::uint32_t n = 0;
    if (writer) {
      dds_publication_matched_status_t st{};
      dds_get_publication_matched_status(e, &st);
      n = st.current_count;
    } else {
      dds_subscription_matched_status_t st{};
      dds_get_subscription_matched_status(e, &st);
      n = st.current_count;
    }
    if (n > 0) return;
    dds_sleepfor(DDS_MSECS(10));
  }
  std::fprintf(stderr, "bench_dds: no match within 30 s\n");
  std::exit(1);
}

/// A gray8 image of `bytes` (width x 1 rows up to 4096 wide).
sensor_msgs_msg_dds__Image_ make_msg(std::vector<std::uint8_t>& data, std::size_t bytes) {
  data.assign(bytes, 0);
  for (std::size_t i = 0; i < bytes; ++i) data[i] = static_cast<std::uint8_t>(i * 7);
  sensor_msgs_msg_dds__Image_ m{};
  const std::uint32_t w = static_cast<std::uint32_t>(std::min<std::size_t>(bytes, 4096));
  m.width = w;
  m.height = static_cast<std::uint32_t>(bytes / w);
  m.step = w;
  m.encoding = const_cast<char*>("mono8");
  m.header.frame_id = const_cast<char*>("bench");
  m.data._buffer = data.data();
  m.data._length = m.data._maximum = static_cast<std::uint32_t>(m.step * m.height);
  m.data._release = false;
  return m;
}

int raw_pub(int domain, const std::string& topic, std::size_t bytes, int n) {
  Side s = open(domain, topic);
  const dds_entity_t w = dds_create_writer(s.participant->handle(), s.topic, keep_all().get(), nullptr);
  wait_matched(w, true);
  std::vector<std::uint8_t> data;
  sensor_msgs_msg_dds__Image_ m = make_msg(data, bytes);
  for (int i = 0; i < n; ++i) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
    m.header.stamp.sec = static_cast<std::int32_t>(ns / 1000000000);
    m.header.stamp.nanosec = static_cast<std::uint32_t>(ns % 1000000000);
    if (dds_write(w, &m) < 0) return 1;
  }
  dds_wait_for_acks(w, DDS_SECS(30));
  return 0;
}

int raw_sub(int domain, const std::string& topic, int n) {
  Side s = open(domain, topic);
  const dds_entity_t r = dds_create_reader(s.participant->handle(), s.topic, keep_all().get(), nullptr);
  const dds_entity_t ws = dds_create_waitset(s.participant->handle());
  dds_waitset_attach(ws, dds_create_readcondition(r, DDS_ANY_STATE), 0);
  // Up to 16 samples a take, in Cyclone's loaned buffers (reused from take to take, as ddsperf's).
  void* buf[16] = {};
  dds_sample_info_t info[16];
  int got = 0;
  Clock::time_point first, last;
  std::size_t bytes = 0;
  while (got < n) {
    dds_waitset_wait(ws, nullptr, 0, DDS_SECS(1));
    dds_return_t k = 0;
    while (got < n && (k = dds_take(r, buf, info, 16, 16)) > 0) {
      for (dds_return_t i = 0; i < k && got < n; ++i) {
        if (!info[i].valid_data) continue;
        last = Clock::now();
        if (got == 0) first = last;
        bytes = static_cast<const sensor_msgs_msg_dds__Image_*>(buf[i])->data._length;
        ++got;
      }
      dds_return_loan(r, buf, k);
      std::fill(std::begin(buf), std::end(buf), nullptr);
    }
  }
  const double s_span = std::chrono::duration<double>(last - first).count();
  std::printf("raw-sub %d samples of %zu bytes: %.1f samples/s, %.1f MB/s\n", got, bytes, (got - 1) / s_span,
              (got - 1) * static_cast<double>(bytes) / s_span / 1e6);
  return 0;
}

int node_pub(int domain, const std::string& topic, std::size_t bytes, int n) {
  pipekit::testing::NodeHarness h(
      "dds_publisher", "{topic: '" + topic + "', message: sensor_msgs/msg/Image, domain_id: " + std::to_string(domain) +
                           ", history_depth: 0, max_blocking_s: 30, wait_for_subscribers: 1, wait_timeout_s: 30}");
  const int w = static_cast<int>(std::min<std::size_t>(bytes, 4096));
  pipekit::Image im = pipekit::Image::allocate(w, static_cast<int>(bytes / static_cast<std::size_t>(w)), pipekit::PixelFormat::kGray8, "bench");
  for (std::size_t i = 0; i < im.size_bytes(); ++i) im.mutable_data()[i] = static_cast<std::uint8_t>(i * 7);
  for (int i = 0; i < n; ++i) h.push("image", im, pipekit::Timestamp(i));
  const pipekit::Status s = h.run();
  if (!s.is_ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 1;
  }
  return 0;
}

int ping(int domain, const std::string& topic, std::size_t bytes, int n) {
  Side s = open(domain, topic);
  const dds_entity_t w = dds_create_writer(s.participant->handle(), s.topic, keep_all().get(), nullptr);
  const dds_entity_t r = dds_create_reader(s.participant->handle(), s.back, keep_all().get(), nullptr);
  wait_matched(w, true);
  wait_matched(r, false);
  dds_sleepfor(DDS_MSECS(200));  // the pong's own writer matches our reader
  const dds_entity_t ws = dds_create_waitset(s.participant->handle());
  dds_waitset_attach(ws, dds_create_readcondition(r, DDS_ANY_STATE), 0);
  std::vector<std::uint8_t> data;
  sensor_msgs_msg_dds__Image_ m = make_msg(data, bytes);
  sensor_msgs_msg_dds__Image_ sample{};
  void* buf[1] = {&sample};
  dds_sample_info_t info;
  std::vector<double> rtt_us;
  const int warmup = std::max(2, n / 10);
  for (int i = 0; i < n + warmup; ++i) {
    m.header.stamp.nanosec = static_cast<std::uint32_t>(i);
    const auto t0 = Clock::now();
    if (dds_write(w, &m) < 0) return 1;
    bool back = false;
    while (!back) {
      if (dds_waitset_wait(ws, nullptr, 0, DDS_SECS(10)) <= 0) {
        std::fprintf(stderr, "bench_dds: no reply within 10 s\n");
        return 1;
      }
      while (dds_take(r, buf, &info, 1, 1) == 1)
        if (info.valid_data && sample.header.stamp.nanosec == static_cast<std::uint32_t>(i)) back = true;
    }
    if (i >= warmup) rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  std::sort(rtt_us.begin(), rtt_us.end());
  auto q = [&](double f) { return rtt_us[static_cast<std::size_t>(f * static_cast<double>(rtt_us.size() - 1))]; };
  std::printf("ping %zu round trips of %zu bytes: rtt us min %.0f median %.0f p90 %.0f p99 %.0f max %.0f\n", rtt_us.size(),
              bytes, q(0), q(0.5), q(0.9), q(0.99), q(1.0));
  dds_sample_free(&sample, &sensor_msgs_msg_dds__Image__desc, DDS_FREE_CONTENTS);
  return 0;
}

int raw_pong(int domain, const std::string& topic) {
  Side s = open(domain, topic);
  const dds_entity_t r = dds_create_reader(s.participant->handle(), s.topic, keep_all().get(), nullptr);
  const dds_entity_t w = dds_create_writer(s.participant->handle(), s.back, keep_all().get(), nullptr);
  const dds_entity_t ws = dds_create_waitset(s.participant->handle());
  dds_waitset_attach(ws, dds_create_readcondition(r, DDS_ANY_STATE), 0);
  sensor_msgs_msg_dds__Image_ sample{};
  void* buf[1] = {&sample};
  dds_sample_info_t info;
  bool matched = false;
  for (;;) {
    dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(100));
    while (dds_take(r, buf, &info, 1, 1) == 1)
      if (info.valid_data) dds_write(w, &sample);
    dds_subscription_matched_status_t st{};
    dds_get_subscription_matched_status(r, &st);
    if (st.current_count > 0) matched = true;
    if (matched && st.current_count == 0) break;
  }
  dds_sample_free(&sample, &sensor_msgs_msg_dds__Image__desc, DDS_FREE_CONTENTS);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> a(argv + 1, argv + argc);
  try {
    if (a.size() == 2 && a[0] == "config") {
      DomainConfig c;
      c.domain_id = std::stoi(a[1]);
      std::printf("%s\n", pipekit::dds::cyclone_config_xml(c).c_str());
      return 0;
    }
    if (a.size() == 5 && a[0] == "raw-pub") return raw_pub(std::stoi(a[1]), a[2], std::stoul(a[3]), std::stoi(a[4]));
    if (a.size() == 4 && a[0] == "raw-sub") return raw_sub(std::stoi(a[1]), a[2], std::stoi(a[3]));
    if (a.size() == 5 && a[0] == "node-pub") return node_pub(std::stoi(a[1]), a[2], std::stoul(a[3]), std::stoi(a[4]));
    if (a.size() == 5 && a[0] == "ping") return ping(std::stoi(a[1]), a[2], std::stoul(a[3]), std::stoi(a[4]));
    if (a.size() == 3 && a[0] == "raw-pong") return raw_pong(std::stoi(a[1]), a[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dds: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: see the comment at the top of bench/dds/bench_dds.cpp\n");
  return 2;
}
