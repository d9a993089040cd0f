// The layout test: raw_reader, a subscriber written against the Cyclone C API and the idlc types of
// plugins/dds/idl alone, reads what dds_publisher writes (the node, loaded from the plugin). Every
// field must come out as sent, and the serialised samples must carry the CDR_LE (XCDR1, little
// endian) encapsulation that ROS 2's rmw_cyclonedds reads and writes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <future>
#include <sstream>

#include "dds_test_util.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/geometry.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/robot.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::dds::test {
namespace {

using pipekit::testing::NodeHarness;

std::string run_reader(int domain, const std::string& dds_topic, const std::string& kind, int count) {
  const std::string cmd = std::string(PIPEKIT_DDS_RAW_READER) + " " + std::to_string(domain) + " " + dds_topic + " " + kind +
                          " " + std::to_string(count) + " 2>&1";
  FILE* f = ::popen(cmd.c_str(), "r");
  if (f == nullptr) return "popen failed";
  std::string out;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  const int st = ::pclose(f);
  if (st != 0) out += "exit status " + std::to_string(st) + "\n";
  return out;
}

/// Runs raw_reader for `count` samples while dds_publisher (which waits for raw_reader's two readers)
/// publishes what `push` queues; returns raw_reader's output.
std::string publish_and_read(int salt, const std::string& message, const std::string& kind, int count,
                             const std::function<void(NodeHarness&)>& push, const std::string& extra = "") {
  const int domain = unique_domain(salt);
  const std::string topic = unique_topic(kind);
  auto reader = std::async(std::launch::async, [&] { return run_reader(domain, "rt" + topic, kind, count); });
  NodeHarness pub("dds_publisher", "{topic: '" + topic + "', message: " + message + ", domain_id: " + std::to_string(domain) +
                                       ", history_depth: 0, wait_for_subscribers: 2, wait_timeout_s: 15" +
                                       (extra.empty() ? "" : ", " + extra) + "}");
  push(pub);
  const Status s = pub.run();
  std::string out = reader.get();
  if (!s.is_ok()) out += "publisher: " + s.message();
  return out;
}

std::string g(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string lines(std::initializer_list<std::string> l) {
  std::string s;
  for (const auto& x : l) s += x + "\n";
  return s;
}

// CDR_LE (0x0001), then the options: Cyclone puts the count of padding bytes after the last member in
// their two low bits (XTypes 1.3, 7.6.3.1.2); ROS 2 readers look at the first two bytes only.
const std::string kCdrLe = "encapsulation 00 01 00 0";

/// The output without its encapsulation line (which comes when the raw reader takes its first sample:
/// anywhere after "ready"); the line must say CDR_LE.
std::string strip_encapsulation(std::string out) {
  const auto at = out.find(kCdrLe);
  if (at == std::string::npos) return out + "(no CDR_LE encapsulation line)\n";
  const auto eol = out.find('\n', at);
  const std::string options = out.substr(at + kCdrLe.size(), eol - at - kCdrLe.size());
  if (options.size() != 1 || options[0] < '0' || options[0] > '3') return out + "(bad encapsulation options)\n";
  out.erase(at, eol - at + 1);
  return out;
}

TEST(Layout, Image) {
  std::vector<Image> sent;
  for (int i = 0; i < 3; ++i) {
    Image im = Image::allocate(64, 48, i == 2 ? PixelFormat::kGray16 : PixelFormat::kBgr8, "color");
    for (std::size_t k = 0; k < im.size_bytes(); ++k) im.mutable_data()[k] = static_cast<std::uint8_t>(k * 13 + i);
    sent.push_back(im);
  }
  const std::string out = publish_and_read(11, "sensor_msgs/msg/Image", "image", 3, [&](NodeHarness& h) {
    for (int i = 0; i < 3; ++i) h.push("image", sent[i], Timestamp(1'000'000'000LL * (10 + i) + 250'000'000LL));
  });
  std::string want = "ready\n";
  for (int i = 0; i < 3; ++i) {
    std::uint32_t sum = 0;
    for (std::size_t k = 0; k < sent[i].size_bytes(); ++k) sum = sum * 31U + sent[i].data()[k];
    const bool mono = i == 2;
    want += "image " + std::to_string(10 + i) + " 250000000 color 48 64 " + (mono ? "mono16" : "bgr8") + " 0 " +
            (mono ? "128" : "192") + " " + std::to_string(sent[i].size_bytes()) + " " + std::to_string(sum) + "\n";
    }
  EXPECT_THAT(out, ::testing::HasSubstr(kCdrLe));
  EXPECT_EQ(strip_encapsulation(out), want + "done 3 3\n");
}

TEST(Layout, CameraInfo) {
  CameraInfo ci{"color", 1920, 1080, 1059.4, 1068.3, 954.9, 523.1, {0.05, -0.1, 0.001, -0.002, 0.03}};
  const std::string out = publish_and_read(12, "sensor_msgs/msg/CameraInfo", "camera_info", 1,
                                           [&](NodeHarness& h) { h.push("camera_info", ci, Timestamp(7'000'000'001LL)); });
  EXPECT_THAT(out, ::testing::HasSubstr(kCdrLe));
  std::string want = "camera_info 7 1 color 1080 1920 plumb_bob d";
  for (double d : ci.distortion) want += " " + g(d);
  want += " k";
  for (double v : {ci.fx, 0.0, ci.cx, 0.0, ci.fy, ci.cy, 0.0, 0.0, 1.0}) want += " " + g(v);
  want += " r 1 0 0 0 1 0 0 0 1 p";
  for (double v : {ci.fx, 0.0, ci.cx, 0.0, 0.0, ci.fy, ci.cy, 0.0, 0.0, 0.0, 1.0, 0.0}) want += " " + g(v);
  want += " 0 0 roi 0 0 0 0 0";
  EXPECT_EQ(strip_encapsulation(out), lines({"ready", want, "done 1 1"}));
}

TEST(Layout, Detection2DArray) {
  Detections d;
  d.frame_id = "color";
  d.items.push_back({3, "pepsi", 0.875F, {100.5F, 200, 140.5F, 300}});
  d.items.push_back({12, "milk", 0.25F, {0, 0, 10, 10}});
  const std::string out = publish_and_read(13, "vision_msgs/msg/Detection2DArray", "detections", 2, [&](NodeHarness& h) {
    h.push("detections", d, Timestamp(3'000'000'000LL));
    h.push("detections", Detections{"color", 0, 0, {}}, Timestamp(3'033'333'333LL));
  });
  EXPECT_THAT(out, ::testing::HasSubstr(kCdrLe));
  EXPECT_EQ(strip_encapsulation(out),
            lines({"ready", "detections 3 0 color 2",
                   "det 3 0 color 1 3 0.875 0 0 0 0 0 0 1 0 120.5 250 0 40 100 pepsi",
                   "det 3 0 color 1 12 0.25 0 0 0 0 0 0 1 0 5 5 0 10 10 milk", "detections 3 33333333 color 0",
                   "done 2 2"}));
}

TEST(Layout, PoseStamped) {
  const Pose p{{0.75, 0.35, 0.07}, {0.5, 0.5, -0.5, 0.5}};
  const std::string out = publish_and_read(14, "geometry_msgs/msg/PoseStamped", "pose", 1,
                                           [&](NodeHarness& h) { h.push("pose", p, Timestamp(42)); }, "frame_id: base");
  EXPECT_EQ(strip_encapsulation(out), lines({"ready", "pose 0 42 base 0.75 0.34999999999999998 0.070000000000000007 0.5 -0.5 0.5 0.5", "done 1 1"}));
}

TEST(Layout, JointState) {
  RobotState rs;
  rs.joints_rad = {0.1, -0.2, 0.3, 0.0, 1.5, -3.0};
  const std::string out = publish_and_read(15, "sensor_msgs/msg/JointState", "joint_state", 1,
                                           [&](NodeHarness& h) { h.push("robot_state", rs, Timestamp(1'000'000'000LL)); },
                                           "joint_names: [j1, j2, j3, j4, j5, j6]");
  std::string want = "joint_state 1 0  6 j1 j2 j3 j4 j5 j6 6";
  for (double j : rs.joints_rad) want += " " + g(j);
  want += " 0 0";
  EXPECT_EQ(strip_encapsulation(out), lines({"ready", want, "done 1 1"}));
}

TEST(Layout, LocalisedObjects) {
  LocalisedObjects objs;
  objs.X_BC = {{0.5, 0.0, 1.25}, {0.0, 1.0, 0.0, 0.0}};
  LocalisedObject a;
  a.detection = {1, "pepsi", 0.5F, {10, 20, 30, 40}};
  a.p_B = {0.75, 0.25, 0.0625};
  a.height_m = 0.125;
  a.points = 321;
  a.quality = SampleQuality::kGood;
  objs.items = {a};
  const std::string out = publish_and_read(16, "pipekit_msgs/msg/LocalisedObjects", "localised", 1,
                                           [&](NodeHarness& h) { h.push("localised_objects", objs, Timestamp(5)); });
  EXPECT_EQ(strip_encapsulation(out),
            lines({"ready", "localised 0 5 base 0.5 0 1.25 1 0 0 0 1", "object 1 pepsi 0.5 10 20 30 40 0.75 0.25 0.0625 0.125 321 0 ",
                   "done 1 1"}));
}

}  // namespace
}  // namespace pipekit::dds::test
