// Messages that do not describe a valid payload are refused with a message naming the field; payloads a
// message cannot carry likewise.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cdr_support.hpp"
#include "messages.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/robot.hpp"
#include "pipekit/types/vision.hpp"
#include "topic.hpp"

namespace pipekit::dds::test {
namespace {

using ::testing::HasSubstr;

std::string decode_error(MessageKind kind, const Cdr& c, const Conversion& conv = {}) {
  try {
    (void)decode(kind, c.bytes(), conv);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

Cdr image_cdr(const std::string& enc, std::uint32_t w, std::uint32_t h, std::uint32_t step, std::uint32_t len) {
  Cdr c;
  c.header(1, 2, "cam").u32(h).u32(w).str(enc).u8(0).u32(step).u32(len);
  for (std::uint32_t i = 0; i < len; ++i) c.u8(static_cast<std::uint8_t>(i));
  return c;
}

TEST(Conversion, ImageErrors) {
  EXPECT_EQ(decode_error(MessageKind::kImage, image_cdr("yuv422", 2, 2, 4, 8)),
            "sensor_msgs/Image encoding 'yuv422' is not one of mono8, mono16, bgr8, rgb8, bgra8, 32FC1 (8UC1, 16UC1, "
            "8UC3, 8UC4)");
  EXPECT_EQ(decode_error(MessageKind::kImage, image_cdr("bgr8", 4, 2, 6, 12)),
            "sensor_msgs/Image step 6 is less than width x pixel size = 12");
  EXPECT_EQ(decode_error(MessageKind::kImage, image_cdr("mono8", 4, 2, 4, 7)),
            "sensor_msgs/Image data holds 7 bytes, 8 expected (step x height)");
  EXPECT_EQ(decode_error(MessageKind::kImage, image_cdr("mono8", 0, 2, 0, 0)),
            "sensor_msgs/Image is 0x2 (1 ... 16384 each way)");
}

TEST(Conversion, BigEndianImagesAreSwapped) {
  Cdr c;
  c.header(0, 0, "d").u32(1).u32(2).str("16UC1").u8(1).u32(4).u32(4).u8(0x01).u8(0x02).u8(0x03).u8(0x04);
  const auto im = decode(MessageKind::kImage, c.bytes()).get<Image>();
  EXPECT_EQ(im.format, PixelFormat::kGray16);
  const auto* px = reinterpret_cast<const std::uint16_t*>(im.data());
  EXPECT_EQ(px[0], 0x0102);
  EXPECT_EQ(px[1], 0x0304);
}

TEST(Conversion, CameraInfoErrors) {
  auto ci = [](const std::string& model, std::vector<double> d, double fx) {
    Cdr c;
    c.header(0, 0, "c").u32(480).u32(640).str(model).u32(static_cast<std::uint32_t>(d.size()));
    for (double v : d) c.f64(v);
    for (double v : {fx, 0.0, 320.0, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0}) c.f64(v);
    for (int i = 0; i < 21; ++i) c.f64(0.0);
    c.u32(0).u32(0).u32(0).u32(0).u32(0).u32(0).boolean(false);
    return c;
  };
  EXPECT_EQ(decode_error(MessageKind::kCameraInfo, ci("equidistant", {0, 0, 0, 0}, 500)),
            "sensor_msgs/CameraInfo distortion model 'equidistant' is not plumb_bob (nor rational_polynomial with k4 ... "
            "k6 zero)");
  EXPECT_EQ(decode_error(MessageKind::kCameraInfo, ci("rational_polynomial", {0, 0, 0, 0, 0, 0.5, 0, 0}, 500)),
            "sensor_msgs/CameraInfo has rational_polynomial coefficient d[5] = 0.500000; pipekit cameras carry k1, k2, "
            "p1, p2, k3 only");
  EXPECT_EQ(decode_error(MessageKind::kCameraInfo, ci("plumb_bob", {0, 0, 0, 0, 0}, 0)),
            "sensor_msgs/CameraInfo k has fx = 0.000000, fy = 500.000000 (both must be > 0)");
  // rational_polynomial with k4 ... k6 zero is plumb_bob.
  EXPECT_EQ(decode(MessageKind::kCameraInfo, ci("rational_polynomial", {0.1, 0, 0, 0, 0, 0, 0, 0}, 500).bytes())
                .get<CameraInfo>()
                .distortion[0],
            0.1);
}

TEST(Conversion, EnumsOutOfRange) {
  Cdr r;
  r.header(0, 0, "").u64(1).u8(9).str("");
  EXPECT_EQ(decode_error(MessageKind::kMotionResult, r), "pipekit_msgs/MotionResult outcome 9 is not 0 ... 3");
  Cdr g;
  g.header(0, 0, "").u64(1).u8(1).f64(0).u8(5).i32(0).str("");
  EXPECT_EQ(decode_error(MessageKind::kGripperState, g), "pipekit_msgs/GripperState hold 5 is not 0 ... 2");
  Cdr h;
  h.i32(0).u32(1'000'000'000U).str("").u64(1).u8(1).str("");
  EXPECT_EQ(decode_error(MessageKind::kMotionResult, h), "header.stamp.nanosec is 1000000000, not below 1000000000");
}

TEST(Conversion, PoseInAnotherFrameIsRefused) {
  Cdr c;
  c.header(0, 0, "camera").pose(0, 0, 0, 0, 0, 0, 1);
  Conversion conv;
  conv.frame_id = "base";
  EXPECT_EQ(decode_error(MessageKind::kPoseStamped, c, conv),
            "geometry_msgs/PoseStamped is in frame 'camera', not 'base' (frame_id)");
}

TEST(Conversion, PublishOnlyMessagesCannotBeRead) {
  Cdr c;
  c.header(0, 0, "").u32(0).u32(0).u32(0).u32(0);
  EXPECT_EQ(decode_error(MessageKind::kJointState, c),
            "sensor_msgs/msg/JointState is published only: it cannot hold a whole pipekit/RobotState");
}

TEST(Conversion, PayloadsTheMessageCannotCarry) {
  RobotState rs;
  rs.joints_rad = {0, 0, 0};
  Conversion conv;
  conv.joint_names = {"a", "b"};
  EXPECT_THAT([&] { (void)encode(MessageKind::kJointState, Packet::make<RobotState>(Timestamp(0), 0, rs), conv); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  "the robot state has 3 joints but joint_names lists 2"));
  EXPECT_THAT([&] { (void)encode(MessageKind::kImage, Packet::make<Image>(Timestamp(0), 0, Image{})); },
              ::testing::ThrowsMessage<std::runtime_error>("the image is empty"));
  // A packet of another type than the message's.
  EXPECT_THROW((void)encode(MessageKind::kImage, Packet::make<Detections>(Timestamp(0), 0, Detections{})), TypeError);
}

TEST(Conversion, Ros2TopicNames) {
  EXPECT_EQ(dds_topic_name("/camera/image"), "rt/camera/image");
  EXPECT_EQ(dds_topic_name("camera/image"), "rt/camera/image");
  EXPECT_FALSE(check_ros_topic("/cell/objects_2").has_value());
  EXPECT_EQ(check_ros_topic(""), "the topic name is empty");
  EXPECT_EQ(check_ros_topic("/a//b"), "topic '/a//b' contains '//'");
  EXPECT_EQ(check_ros_topic("/a/"), "topic '/a/' ends with '/'");
  EXPECT_EQ(check_ros_topic("/a/2b"), "topic '/a/2b': a name part may not start with a digit");
  EXPECT_EQ(check_ros_topic("/cam-1"), "topic '/cam-1' contains '-': ROS 2 names hold letters, digits, '_' and '/'");
  EXPECT_EQ(check_ros_topic("~/image"),
            "topic '~/image' uses ~ or {} substitution, which only a ROS node can expand; write the full name");
}

}  // namespace
}  // namespace pipekit::dds::test
