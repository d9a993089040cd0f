// The bytes on the wire for every message: Cyclone's XCDR1 serialisation of the plugin's sample must
// equal the message encoded by hand from its ROS 2 (Humble) definition, field by field; and reading
// those bytes back must give the payload that was sent.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cdr_support.hpp"
#include "messages.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/geometry.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/robot.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::dds::test {
namespace {

constexpr std::int64_t kStampNs = 1'700'000'123'456'789'012LL;  // 1700000123.456789012 s
constexpr std::int32_t kSec = static_cast<std::int32_t>(kStampNs / 1'000'000'000);
constexpr std::uint32_t kNsec = static_cast<std::uint32_t>(kStampNs % 1'000'000'000);

template <class T>
Packet packet(T v, std::int64_t ns = kStampNs) {
  return Packet::make<T>(Timestamp(ns), 0, std::move(v));
}

Cdr& camera_info_cdr(Cdr& c, const std::string& frame, int w, int h, double fx, double fy, double cx, double cy,
                     const std::array<double, 5>& d) {
  c.header(kSec, kNsec, frame).u32(h).u32(w).str("plumb_bob");
  c.u32(5);
  for (double v : d) c.f64(v);
  for (double v : {fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0}) c.f64(v);
  for (double v : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}) c.f64(v);
  for (double v : {fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0}) c.f64(v);
  c.u32(0).u32(0);                           // binning
  c.u32(0).u32(0).u32(0).u32(0).boolean(false);  // roi
  return c;
}

TEST(Cdr, TimeSplitsNanosecondsTheRosWay) {
  EXPECT_EQ(to_ros_time(1'500'000'007).sec, 1);
  EXPECT_EQ(to_ros_time(1'500'000'007).nanosec, 500'000'007U);
  // Negative stamps (a virtual clock before its start) keep nanosec in 0 ... 999999999.
  EXPECT_EQ(to_ros_time(-1).sec, -1);
  EXPECT_EQ(to_ros_time(-1).nanosec, 999'999'999U);
  EXPECT_EQ(from_ros_time(-1, 999'999'999U), -1);
  EXPECT_THROW((void)to_ros_time(std::numeric_limits<std::int64_t>::max()), std::runtime_error);
}

TEST(Cdr, ImageIsSensorMsgsImage) {
  // 3 x 2 bgr8 with rows padded to 12 bytes: step carries the padding.
  Image im;
  im.width = 3;
  im.height = 2;
  im.format = PixelFormat::kBgr8;
  im.stride = 12;
  im.buffer = std::make_shared<std::uint8_t[]>(24);
  for (int i = 0; i < 24; ++i) im.buffer[i] = static_cast<std::uint8_t>(i * 7);
  im.frame_id = "color";
  Cdr want;
  want.header(kSec, kNsec, "color").u32(2).u32(3).str("bgr8").u8(0).u32(12).u32(24).raw(im.data(), 24);
  const auto bytes = encode(MessageKind::kImage, packet(im));
  EXPECT_EQ(bytes, want.bytes());

  const Packet back = decode(MessageKind::kImage, bytes);
  EXPECT_EQ(back.timestamp().ns, kStampNs);
  const auto& b = back.get<Image>();
  EXPECT_EQ(b.width, 3);
  EXPECT_EQ(b.height, 2);
  EXPECT_EQ(b.stride, 12U);
  EXPECT_EQ(b.format, PixelFormat::kBgr8);
  EXPECT_EQ(b.frame_id, "color");
  EXPECT_EQ(std::vector<std::uint8_t>(b.data(), b.data() + 24), std::vector<std::uint8_t>(im.data(), im.data() + 24));
}

TEST(Cdr, EveryPixelFormatHasItsRosEncoding) {
  const std::pair<PixelFormat, const char*> table[] = {
      {PixelFormat::kGray8, "mono8"}, {PixelFormat::kGray16, "mono16"}, {PixelFormat::kBgr8, "bgr8"},
      {PixelFormat::kRgb8, "rgb8"},   {PixelFormat::kBgra8, "bgra8"},   {PixelFormat::kFloat32, "32FC1"}};
  for (const auto& [f, enc] : table) {
    Image im = Image::allocate(2, 1, f, "depth");
    const auto bytes = encode(MessageKind::kImage, packet(im));
    Cdr want;
    want.header(kSec, kNsec, "depth").u32(1).u32(2).str(enc).u8(0).u32(static_cast<std::uint32_t>(im.stride));
    want.u32(static_cast<std::uint32_t>(im.size_bytes())).raw(im.data(), im.size_bytes());
    EXPECT_EQ(bytes, want.bytes()) << enc;
    EXPECT_EQ(decode(MessageKind::kImage, bytes).get<Image>().format, f) << enc;
  }
}

TEST(Cdr, CameraInfoIsSensorMsgsCameraInfo) {
  CameraInfo ci;
  ci.frame_id = "color";
  ci.width = 1920;
  ci.height = 1080;
  ci.fx = 1059.4;
  ci.fy = 1068.3;
  ci.cx = 954.9;
  ci.cy = 523.1;
  ci.distortion = {0.05, -0.1, 0.001, -0.002, 0.03};
  Cdr want;
  camera_info_cdr(want, "color", 1920, 1080, 1059.4, 1068.3, 954.9, 523.1, ci.distortion);
  const auto bytes = encode(MessageKind::kCameraInfo, packet(ci));
  EXPECT_EQ(bytes, want.bytes());
  const Packet back = decode(MessageKind::kCameraInfo, bytes);
  const auto& b = back.get<CameraInfo>();
  EXPECT_EQ(back.timestamp().ns, kStampNs);
  EXPECT_EQ(b.frame_id, "color");
  EXPECT_EQ(b.width, 1920);
  EXPECT_EQ(b.height, 1080);
  EXPECT_EQ(b.fx, ci.fx);
  EXPECT_EQ(b.fy, ci.fy);
  EXPECT_EQ(b.cx, ci.cx);
  EXPECT_EQ(b.cy, ci.cy);
  EXPECT_EQ(b.distortion, ci.distortion);
}

TEST(Cdr, RgbdCameraInfoIsTwoCameraInfosAndAPose) {
  RgbdCameraInfo ri;
  ri.color = {"color", 1920, 1080, 1000, 1001, 960, 540, {0.1, 0, 0, 0, 0}};
  ri.depth = {"depth", 512, 424, 365, 366, 256, 212, {0, 0.2, 0, 0, 0}};
  ri.X_CD = {{0.052, 0.001, -0.002}, {0.9999, 0.01, 0.002, 0.003}};
  ri.depth_unit_m = 0.001;
  Cdr want;
  want.header(kSec, kNsec, "color");
  camera_info_cdr(want, "color", 1920, 1080, 1000, 1001, 960, 540, ri.color.distortion);
  camera_info_cdr(want, "depth", 512, 424, 365, 366, 256, 212, ri.depth.distortion);
  want.pose(0.052, 0.001, -0.002, 0.01, 0.002, 0.003, 0.9999).f64(0.001);
  const auto bytes = encode(MessageKind::kRgbdCameraInfo, packet(ri));
  EXPECT_EQ(bytes, want.bytes());
  const auto b = decode(MessageKind::kRgbdCameraInfo, bytes).get<RgbdCameraInfo>();
  EXPECT_EQ(b.depth.frame_id, "depth");
  EXPECT_EQ(b.depth.width, 512);
  EXPECT_EQ(b.depth.distortion, ri.depth.distortion);
  EXPECT_EQ(b.X_CD.position_m.x, 0.052);
  EXPECT_EQ(b.X_CD.orientation.w, 0.9999);
  EXPECT_EQ(b.depth_unit_m, 0.001);
}

TEST(Cdr, DetectionsAreVisionMsgsDetection2DArray) {
  Detections d;
  d.frame_id = "color";
  d.image_width = 1920;
  d.image_height = 1080;
  d.items.push_back({3, "pepsi", 0.875F, {100.0F, 200.0F, 140.0F, 300.0F}});
  d.items.push_back({17, "bottle", 0.5F, {10.5F, 20.25F, 11.5F, 22.25F}});
  Cdr want;
  want.header(kSec, kNsec, "color").u32(2);
  for (const auto& [cls, score, cx, cy, sx, sy, label] :
       {std::tuple{"3", 0.875, 120.0, 250.0, 40.0, 100.0, "pepsi"}, std::tuple{"17", 0.5, 11.0, 21.25, 1.0, 2.0, "bottle"}}) {
    want.header(kSec, kNsec, "color").u32(1);                   // Detection2D.header, one result
    want.str(cls).f64(score);                                   // ObjectHypothesis
    want.pose(0, 0, 0, 0, 0, 0, 1);                             // PoseWithCovariance.pose
    for (int i = 0; i < 36; ++i) want.f64(0.0);                 // covariance
    want.f64(cx).f64(cy).f64(0.0).f64(sx).f64(sy);              // BoundingBox2D
    want.str(label);                                            // id
  }
  const auto bytes = encode(MessageKind::kDetection2DArray, packet(d));
  EXPECT_EQ(bytes, want.bytes());

  const auto b = decode(MessageKind::kDetection2DArray, bytes, Conversion{0, "", {}, 1920, 1080}).get<Detections>();
  EXPECT_EQ(b.frame_id, "color");
  EXPECT_EQ(b.image_width, 1920);
  EXPECT_EQ(b.image_height, 1080);
  ASSERT_EQ(b.items.size(), 2U);
  EXPECT_EQ(b.items[0].class_id, 3);
  EXPECT_EQ(b.items[0].label, "pepsi");
  EXPECT_EQ(b.items[0].score, 0.875F);
  EXPECT_EQ(b.items[0].box.x1, 100.0F);
  EXPECT_EQ(b.items[0].box.y2, 300.0F);
  EXPECT_EQ(b.items[1].class_id, 17);
  EXPECT_EQ(b.items[1].box.x1, 10.5F);
  EXPECT_EQ(b.items[1].box.y1, 20.25F);
}

TEST(Cdr, ForeignDetectionsWithClassNamesAndSeveralHypotheses) {
  // A ROS 2 detector that names classes ("cup") and sends several hypotheses: the best one is kept.
  Cdr c;
  c.header(5, 6, "cam").u32(1);
  c.header(5, 6, "cam").u32(2);
  c.str("cup").f64(0.25).pose(0, 0, 0, 0, 0, 0, 1);
  for (int i = 0; i < 36; ++i) c.f64(0.0);
  c.str("bowl").f64(0.75).pose(0, 0, 0, 0, 0, 0, 1);
  for (int i = 0; i < 36; ++i) c.f64(0.0);
  c.f64(50).f64(60).f64(0).f64(10).f64(20).str("track-7");
  const Packet p = decode(MessageKind::kDetection2DArray, c.bytes());
  EXPECT_EQ(p.timestamp().ns, 5'000'000'006);
  const auto& d = p.get<Detections>();
  ASSERT_EQ(d.items.size(), 1U);
  EXPECT_EQ(d.items[0].class_id, 0);
  EXPECT_EQ(d.items[0].label, "bowl");
  EXPECT_EQ(d.items[0].score, 0.75F);
  EXPECT_EQ(d.items[0].box.x1, 45.0F);
  EXPECT_EQ(d.items[0].box.y2, 70.0F);
  EXPECT_EQ(d.image_width, 0);
}

TEST(Cdr, PoseIsGeometryMsgsPoseStampedWithWLast) {
  const Pose p{{0.75, 0.35, 0.07}, {0.5, 0.1, 0.2, 0.3}};
  Conversion conv;
  conv.frame_id = "base";
  Cdr want;
  want.header(kSec, kNsec, "base").pose(0.75, 0.35, 0.07, 0.1, 0.2, 0.3, 0.5);
  const auto bytes = encode(MessageKind::kPoseStamped, packet(p), conv);
  EXPECT_EQ(bytes, want.bytes());
  const auto b = decode(MessageKind::kPoseStamped, bytes, conv).get<Pose>();
  EXPECT_EQ(b.orientation.w, 0.5);
  EXPECT_EQ(b.orientation.x, 0.1);
  EXPECT_EQ(b.position_m.z, 0.07);
}

TEST(Cdr, RobotStateAsJointState) {
  RobotState rs;
  rs.joints_rad = {0.1, -0.2, 0.3, 0.0, 1.5, -3.0};
  Cdr want;
  want.header(kSec, kNsec, "").u32(6);
  for (int i = 1; i <= 6; ++i) want.str("joint_" + std::to_string(i));
  want.u32(6);
  for (double j : rs.joints_rad) want.f64(j);
  want.u32(0).u32(0);  // velocity, effort
  EXPECT_EQ(encode(MessageKind::kJointState, packet(rs)), want.bytes());

  Conversion named;
  named.joint_names = {"a", "b", "c", "d", "e", "f"};
  Cdr want_named;
  want_named.header(kSec, kNsec, "").u32(6);
  for (const char* n : {"a", "b", "c", "d", "e", "f"}) want_named.str(n);
  want_named.u32(6);
  for (double j : rs.joints_rad) want_named.f64(j);
  want_named.u32(0).u32(0);
  EXPECT_EQ(encode(MessageKind::kJointState, packet(rs), named), want_named.bytes());
}

TEST(Cdr, RobotStateIsPipekitMsgsRobotState) {
  RobotState rs;
  rs.joints_rad = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  rs.X_BT = {{0.3, 0.2, 0.45}, {0.0, 1.0, 0.0, 0.0}};
  rs.connected = true;
  rs.motors_on = true;
  rs.moving = false;
  rs.last_id = 42;
  rs.last_outcome = MotionOutcome::kRejected;
  rs.message = "joint 5 beyond its limit";
  Cdr want;
  want.header(kSec, kNsec, "base").u32(6);
  for (double j : rs.joints_rad) want.f64(j);
  want.pose(0.3, 0.2, 0.45, 1.0, 0.0, 0.0, 0.0).boolean(true).boolean(true).boolean(false).u64(42).u8(2);
  want.str("joint 5 beyond its limit");
  const auto bytes = encode(MessageKind::kRobotState, packet(rs));
  EXPECT_EQ(bytes, want.bytes());
  const auto b = decode(MessageKind::kRobotState, bytes).get<RobotState>();
  EXPECT_EQ(b.joints_rad, rs.joints_rad);
  EXPECT_EQ(b.X_BT.orientation.x, 1.0);
  EXPECT_TRUE(b.connected);
  EXPECT_TRUE(b.motors_on);
  EXPECT_FALSE(b.moving);
  EXPECT_EQ(b.last_id, 42U);
  EXPECT_EQ(b.last_outcome, MotionOutcome::kRejected);
  EXPECT_EQ(b.message, rs.message);
}

TEST(Cdr, LocalisedObjectsArePipekitMsgsLocalisedObjects) {
  LocalisedObjects objs;
  objs.X_BC = {{0.5, 0.0, 1.2}, {0.0, 0.7071, 0.7071, 0.0}};
  LocalisedObject a;
  a.detection = {1, "pepsi", 0.9F, {10, 20, 30, 40}};
  a.p_B = {0.75, 0.35, 0.06};
  a.height_m = 0.1155;
  a.points = 321;
  a.quality = SampleQuality::kGood;
  LocalisedObject b;
  b.detection = {7, "cup", 0.4F, {1, 2, 3, 4}};
  b.quality = SampleQuality::kNoDepth;
  b.reason = "no valid depth in the box";
  objs.items = {a, b};
  Cdr want;
  want.header(kSec, kNsec, "base").pose(0.5, 0.0, 1.2, 0.7071, 0.7071, 0.0, 0.0).u32(2);
  want.i32(1).str("pepsi").f32(0.9F).f32(10).f32(20).f32(30).f32(40).f64(0.75).f64(0.35).f64(0.06).f64(0.1155);
  want.i32(321).u8(0).str("");
  want.i32(7).str("cup").f32(0.4F).f32(1).f32(2).f32(3).f32(4).f64(0).f64(0).f64(0);
  want.f64(std::numeric_limits<double>::quiet_NaN()).i32(0).u8(2).str("no valid depth in the box");
  const auto bytes = encode(MessageKind::kLocalisedObjects, packet(objs));
  EXPECT_EQ(bytes, want.bytes());
  const auto back = decode(MessageKind::kLocalisedObjects, bytes).get<LocalisedObjects>();
  ASSERT_EQ(back.items.size(), 2U);
  EXPECT_EQ(back.X_BC.orientation.x, 0.7071);
  EXPECT_EQ(back.items[0].detection.label, "pepsi");
  EXPECT_EQ(back.items[0].p_B.y, 0.35);
  EXPECT_EQ(back.items[0].points, 321);
  EXPECT_EQ(back.items[0].quality, SampleQuality::kGood);
  EXPECT_TRUE(std::isnan(back.items[1].height_m));
  EXPECT_EQ(back.items[1].quality, SampleQuality::kNoDepth);
  EXPECT_EQ(back.items[1].reason, "no valid depth in the box");
}

TEST(Cdr, LocalisedObjectsAsDetection3DArrayKeepPlacedObjectsOnly) {
  LocalisedObjects objs;
  LocalisedObject a;
  a.detection = {1, "pepsi", 0.9F, {10, 20, 30, 40}};
  a.p_B = {0.75, 0.35, 0.06};
  a.height_m = 0.1155;
  a.quality = SampleQuality::kFewPoints;
  LocalisedObject b;
  b.quality = SampleQuality::kOutsideImage;
  objs.items = {a, b};
  Cdr want;
  want.header(kSec, kNsec, "base").u32(1);
  want.header(kSec, kNsec, "base").u32(1).str("1").f64(static_cast<double>(0.9F)).pose(0.75, 0.35, 0.06, 0, 0, 0, 1);
  for (int i = 0; i < 36; ++i) want.f64(0.0);
  want.pose(0.75, 0.35, 0.06, 0, 0, 0, 1).f64(0).f64(0).f64(0.1155).str("pepsi");
  EXPECT_EQ(encode(MessageKind::kDetection3DArray, packet(objs)), want.bytes());
}

TEST(Cdr, MotionResultAndGripperState) {
  MotionResult r{9, MotionOutcome::kDone, ""};
  Cdr want_r;
  want_r.header(kSec, kNsec, "").u64(9).u8(1).str("");
  const auto rb = encode(MessageKind::kMotionResult, packet(r));
  EXPECT_EQ(rb, want_r.bytes());
  EXPECT_EQ(decode(MessageKind::kMotionResult, rb).get<MotionResult>().outcome, MotionOutcome::kDone);

  GripperState g;
  g.last_id = 12;
  g.last_outcome = MotionOutcome::kFailed;
  g.angle_deg = 87.5;
  g.hold = GripperHold::kHolding;
  g.held_object_id = 4;
  g.message = "stalled";
  Cdr want_g;
  want_g.header(kSec, kNsec, "").u64(12).u8(3).f64(87.5).u8(2).i32(4).str("stalled");
  const auto gb = encode(MessageKind::kGripperState, packet(g));
  EXPECT_EQ(gb, want_g.bytes());
  const auto back = decode(MessageKind::kGripperState, gb).get<GripperState>();
  EXPECT_EQ(back.hold, GripperHold::kHolding);
  EXPECT_EQ(back.held_object_id, 4);
  EXPECT_EQ(back.angle_deg, 87.5);
  EXPECT_EQ(back.message, "stalled");
}

TEST(Cdr, StampOffsetMovesStampsOutAndBack) {
  Conversion conv;
  conv.stamp_offset_ns = 1'000'000'000'000'000'000LL;  // the system clock, about 2001
  const auto bytes = encode(MessageKind::kMotionResult, packet(MotionResult{1, MotionOutcome::kDone, ""}, 123), conv);
  Cdr want;
  want.header(1'000'000'000, 123, "").u64(1).u8(1).str("");
  EXPECT_EQ(bytes, want.bytes());
  EXPECT_EQ(decode(MessageKind::kMotionResult, bytes, conv).timestamp().ns, 123);
}

TEST(Cdr, TypeNamesAreTheRos2Ones) {
  for (const MessageInfo& m : message_table()) {
    EXPECT_STREQ(m.descriptor->m_typename, m.dds_type);
    EXPECT_EQ(m.descriptor->m_nkeys, 0U) << m.ros_type << ": ROS 2 types are keyless";
    // pkg/msg/Name -> pkg::msg::dds_::Name_
    std::string ros = m.ros_type;
    const auto a = ros.find('/');
    const auto b = ros.rfind('/');
    EXPECT_EQ(std::string(m.dds_type), ros.substr(0, a) + "::msg::dds_::" + ros.substr(b + 1) + "_");
  }
}

}  // namespace
}  // namespace pipekit::dds::test
