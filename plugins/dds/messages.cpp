#include "messages.hpp"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "pipekit_msgs.h"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/geometry.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/robot.hpp"
#include "pipekit/types/vision.hpp"
#include "ros2_msgs.h"

namespace pipekit::dds {

namespace {

constexpr MessageInfo kTable[] = {
    {MessageKind::kImage, "sensor_msgs/msg/Image", "sensor_msgs::msg::dds_::Image_", "image", "pipekit/Image",
     &sensor_msgs_msg_dds__Image__desc, true},
    {MessageKind::kCameraInfo, "sensor_msgs/msg/CameraInfo", "sensor_msgs::msg::dds_::CameraInfo_", "camera_info",
     "pipekit/CameraInfo", &sensor_msgs_msg_dds__CameraInfo__desc, true},
    {MessageKind::kRgbdCameraInfo, "pipekit_msgs/msg/RgbdCameraInfo", "pipekit_msgs::msg::dds_::RgbdCameraInfo_",
     "rgbd_camera_info", "pipekit/RgbdCameraInfo", &pipekit_msgs_msg_dds__RgbdCameraInfo__desc, true},
    {MessageKind::kDetection2DArray, "vision_msgs/msg/Detection2DArray", "vision_msgs::msg::dds_::Detection2DArray_",
     "detections", "pipekit/Detections", &vision_msgs_msg_dds__Detection2DArray__desc, true},
    {MessageKind::kDetection3DArray, "vision_msgs/msg/Detection3DArray", "vision_msgs::msg::dds_::Detection3DArray_",
     "localised_objects", "pipekit/LocalisedObjects", &vision_msgs_msg_dds__Detection3DArray__desc, false},
    {MessageKind::kPoseStamped, "geometry_msgs/msg/PoseStamped", "geometry_msgs::msg::dds_::PoseStamped_", "pose",
     "pipekit/Pose", &geometry_msgs_msg_dds__PoseStamped__desc, true},
    {MessageKind::kJointState, "sensor_msgs/msg/JointState", "sensor_msgs::msg::dds_::JointState_", "robot_state",
     "pipekit/RobotState", &sensor_msgs_msg_dds__JointState__desc, false},
    {MessageKind::kLocalisedObjects, "pipekit_msgs/msg/LocalisedObjects", "pipekit_msgs::msg::dds_::LocalisedObjects_",
     "localised_objects", "pipekit/LocalisedObjects", &pipekit_msgs_msg_dds__LocalisedObjects__desc, true},
    {MessageKind::kRobotState, "pipekit_msgs/msg/RobotState", "pipekit_msgs::msg::dds_::RobotState_", "robot_state",
     "pipekit/RobotState", &pipekit_msgs_msg_dds__RobotState__desc, true},
    {MessageKind::kMotionResult, "pipekit_msgs/msg/MotionResult", "pipekit_msgs::msg::dds_::MotionResult_",
     "motion_result", "pipekit/MotionResult", &pipekit_msgs_msg_dds__MotionResult__desc, true},
    {MessageKind::kGripperState, "pipekit_msgs/msg/GripperState", "pipekit_msgs::msg::dds_::GripperState_",
     "gripper_state", "pipekit/GripperState", &pipekit_msgs_msg_dds__GripperState__desc, true},
};

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

char* str(const std::string& s) { return const_cast<char*>(s.c_str()); }
std::string from_str(const char* s) { return s != nullptr ? std::string(s) : std::string(); }

template <class Seq, class T>
void borrow(Seq& seq, const T* data, std::size_t n) {
  if (n > UINT32_MAX) fail("a sequence of " + std::to_string(n) + " elements does not fit a DDS sequence");
  seq._maximum = static_cast<std::uint32_t>(n);
  seq._length = static_cast<std::uint32_t>(n);
  seq._buffer = const_cast<T*>(data);
  seq._release = false;
}

template <class Seq>
auto span_of(const Seq& seq) {
  return std::span(seq._buffer, seq._buffer != nullptr ? seq._length : 0);
}

std_msgs_msg_dds__Header_ header(Timestamp ts, const Conversion& conv, const std::string& frame_id) {
  std_msgs_msg_dds__Header_ h{};
  const RosTime t = to_ros_time(ts.ns + conv.stamp_offset_ns);
  h.stamp.sec = t.sec;
  h.stamp.nanosec = t.nanosec;
  h.frame_id = str(frame_id);
  return h;
}

Timestamp stamp_of(const std_msgs_msg_dds__Header_& h, const Conversion& conv) {
  if (h.stamp.nanosec >= 1000000000U)
    fail("header.stamp.nanosec is " + std::to_string(h.stamp.nanosec) + ", not below 1000000000");
  return Timestamp(from_ros_time(h.stamp.sec, h.stamp.nanosec) - conv.stamp_offset_ns);
}

geometry_msgs_msg_dds__Pose_ to_msg(const Pose& p) {
  geometry_msgs_msg_dds__Pose_ m{};
  m.position = {p.position_m.x, p.position_m.y, p.position_m.z};
  m.orientation = {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w};
  return m;
}
Pose from_msg(const geometry_msgs_msg_dds__Pose_& m) {
  return Pose{{m.position.x, m.position.y, m.position.z},
              {m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z}};
}

// --- sensor_msgs/Image -------------------------------------------------------------------------------

const char* encoding_of(PixelFormat f) {
  switch (f) {
    case PixelFormat::kGray8: return "mono8";
    case PixelFormat::kGray16: return "mono16";
    case PixelFormat::kBgr8: return "bgr8";
    case PixelFormat::kRgb8: return "rgb8";
    case PixelFormat::kBgra8: return "bgra8";
    case PixelFormat::kFloat32: return "32FC1";
  }
  return "";
}

bool format_of(const std::string& enc, PixelFormat& f) {
  if (enc == "mono8" || enc == "8UC1") f = PixelFormat::kGray8;
  else if (enc == "mono16" || enc == "16UC1") f = PixelFormat::kGray16;
  else if (enc == "bgr8" || enc == "8UC3") f = PixelFormat::kBgr8;
  else if (enc == "rgb8") f = PixelFormat::kRgb8;
  else if (enc == "bgra8" || enc == "8UC4") f = PixelFormat::kBgra8;
  else if (enc == "32FC1") f = PixelFormat::kFloat32;
  else return false;
  return true;
}

void image_out(const Packet& p, const Conversion& conv, const std::function<void(const void*)>& use) {
  const Image& im = p.get<Image>();
  if (im.empty()) fail("the image is empty");
  sensor_msgs_msg_dds__Image_ m{};
  m.header = header(p.timestamp(), conv, im.frame_id);
  m.height = static_cast<std::uint32_t>(im.height);
  m.width = static_cast<std::uint32_t>(im.width);
  m.encoding = const_cast<char*>(encoding_of(im.format));
  m.is_bigendian = 0;
  if (im.stride > UINT32_MAX) fail("the image's stride of " + std::to_string(im.stride) + " bytes does not fit sensor_msgs/Image.step");
  m.step = static_cast<std::uint32_t>(im.stride);
  borrow(m.data, im.data(), im.size_bytes());
  use(&m);
}

Packet image_in(void* s, const Conversion& conv, std::uint64_t seq) {
  auto& m = *static_cast<sensor_msgs_msg_dds__Image_*>(s);
  Image im;
  const std::string enc = from_str(m.encoding);
  if (!format_of(enc, im.format))
    fail("sensor_msgs/Image encoding '" + enc + "' is not one of mono8, mono16, bgr8, rgb8, bgra8, 32FC1 (8UC1, 16UC1, 8UC3, 8UC4)");
  if (m.width == 0 || m.height == 0 || m.width > 16384 || m.height > 16384)
    fail("sensor_msgs/Image is " + std::to_string(m.width) + "x" + std::to_string(m.height) + " (1 ... 16384 each way)");
  const std::size_t row = static_cast<std::size_t>(m.width) * bytes_per_pixel(im.format);
  if (m.step < row)
    fail("sensor_msgs/Image step " + std::to_string(m.step) + " is less than width x pixel size = " + std::to_string(row));
  const std::size_t need = static_cast<std::size_t>(m.step) * m.height;
  if (m.data._buffer == nullptr || m.data._length < need)
    fail("sensor_msgs/Image data holds " + std::to_string(m.data._length) + " bytes, " + std::to_string(need) +
         " expected (step x height)");
  im.width = static_cast<int>(m.width);
  im.height = static_cast<int>(m.height);
  im.stride = m.step;
  im.frame_id = from_str(m.header.frame_id);
  // Take over the pixels Cyclone allocated: no copy.
  if (conv.adopt_pixels)
    im.buffer = conv.adopt_pixels(m.data._buffer, m.data._maximum);
  else
    im.buffer = std::shared_ptr<std::uint8_t[]>(m.data._buffer, [](std::uint8_t* b) { dds_free(b); });
  m.data._buffer = nullptr;
  m.data._length = 0;
  m.data._maximum = 0;
  const std::size_t elem = im.format == PixelFormat::kGray16 ? 2 : im.format == PixelFormat::kFloat32 ? 4 : 1;
  if (m.is_bigendian != 0 && elem > 1) {
    for (int y = 0; y < im.height; ++y) {
      std::uint8_t* r = im.mutable_row(y);
      for (std::size_t x = 0; x < row; x += elem) std::reverse(r + x, r + x + elem);
    }
  }
  return Packet::make<Image>(stamp_of(m.header, conv), seq, std::move(im));
}

// --- sensor_msgs/CameraInfo --------------------------------------------------------------------------

struct CameraInfoMsg {
  sensor_msgs_msg_dds__CameraInfo_ m{};
  std::array<double, 5> d{};
};

void fill_camera_info(CameraInfoMsg& c, const CameraInfo& ci, Timestamp ts, const Conversion& conv) {
  auto& m = c.m;
  m.header = header(ts, conv, ci.frame_id);
  if (ci.width < 0 || ci.height < 0) fail("the camera info's size is negative");
  m.width = static_cast<std::uint32_t>(ci.width);
  m.height = static_cast<std::uint32_t>(ci.height);
  m.distortion_model = const_cast<char*>("plumb_bob");
  c.d = ci.distortion;
  borrow(m.d, c.d.data(), c.d.size());
  const double k[9] = {ci.fx, 0, ci.cx, 0, ci.fy, ci.cy, 0, 0, 1};
  const double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double pm[12] = {ci.fx, 0, ci.cx, 0, 0, ci.fy, ci.cy, 0, 0, 0, 1, 0};
  std::copy(std::begin(k), std::end(k), m.k);
  std::copy(std::begin(r), std::end(r), m.r);
  std::copy(std::begin(pm), std::end(pm), m.p);
  m.binning_x = 0;
  m.binning_y = 0;
  m.roi = {0, 0, 0, 0, false};
}

CameraInfo camera_info_from(const sensor_msgs_msg_dds__CameraInfo_& m, const std::string& where) {
  CameraInfo ci;
  ci.frame_id = from_str(m.header.frame_id);
  if (m.width > INT_MAX || m.height > INT_MAX) fail(where + " size " + std::to_string(m.width) + "x" + std::to_string(m.height) + " is too large");
  ci.width = static_cast<int>(m.width);
  ci.height = static_cast<int>(m.height);
  ci.fx = m.k[0];
  ci.cx = m.k[2];
  ci.fy = m.k[4];
  ci.cy = m.k[5];
  if (!(ci.fx > 0) || !(ci.fy > 0)) fail(where + " k has fx = " + std::to_string(ci.fx) + ", fy = " + std::to_string(ci.fy) + " (both must be > 0)");
  const std::string model = from_str(m.distortion_model);
  const auto d = span_of(m.d);
  if (model == "plumb_bob" || model == "rational_polynomial" || (model.empty() && d.empty())) {
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (i < 5) ci.distortion[i] = d[i];
      else if (d[i] != 0.0)
        fail(where + " has " + model + " coefficient d[" + std::to_string(i) + "] = " + std::to_string(d[i]) +
             "; pipekit cameras carry k1, k2, p1, p2, k3 only");
    }
  } else {
    fail(where + " distortion model '" + model + "' is not plumb_bob (nor rational_polynomial with k4 ... k6 zero)");
  }
  return ci;
}

void camera_info_out(const Packet& p, const Conversion& conv, const std::function<void(const void*)>& use) {
  CameraInfoMsg c;
  fill_camera_info(c, p.get<CameraInfo>(), p.timestamp(), conv);
  use(&c.m);
}

Packet camera_info_in(void* s, const Conversion& conv, std::uint64_t seq) {
  auto& m = *static_cast<sensor_msgs_msg_dds__CameraInfo_*>(s);
  return Packet::make<CameraInfo>(stamp_of(m.header, conv), seq, camera_info_from(m, "sensor_msgs/CameraInfo"));
}

void rgbd_camera_info_out(const Packet& p, const Conversion& conv, const std::function<void(const void*)>& use) {
  const auto& ri = p.get<RgbdCameraInfo>();
  CameraInfoMsg color;
  CameraInfoMsg depth;
  fill_camera_info(color, ri.color, p.timestamp(), conv);
  fill_camera_info(depth, ri.depth, p.timestamp(), conv);
  pipekit_msgs_msg_dds__RgbdCameraInfo_ m{};
  m.header = header(p.timestamp(), conv, ri.color.frame_id);
  m.color = color.m;
  m.depth = depth.m;
  m.x_cd = to_msg(ri.X_CD);
  m.depth_unit_m = ri.depth_unit_m;
  use(&m);
}

Packet rgbd_camera_info_in(void* s, const Conversion& conv, std::uint64_t seq) {
  auto& m = *static_cast<pipekit_msgs_msg_dds__RgbdCameraInfo_*>(s);
  RgbdCameraInfo ri;
  ri.color = camera_info_from(m.color, "pipekit_msgs/RgbdCameraInfo color");
  ri.depth = camera_info_from(m.depth, "pipekit_msgs/RgbdCameraInfo depth");
  ri.X_CD = from_msg(m.x_cd);
  if (!(m.depth_unit_m > 0)) fail("pipekit_msgs/RgbdCameraInfo depth_unit_m is " + std::to_string(m.depth_unit_m) + " (must be > 0)");
  ri.depth_unit_m = m.depth_unit_m;
  return Packet::make<RgbdCameraInfo>(stamp_of(m.header, conv), seq, std::move(ri));
}

// --- vision_msgs/Detection2DArray --------------------------------------------------------------------

void detections_out(const Packet& p, const Conversion& conv, const std::function<void(const void*)>& use) {
  const auto& dets = p.get<Detections>();
  const std::size_t n = dets.items.size();
  std::vector<vision_msgs_msg_dds__Detection2D_> d2(n);
  std::vector<vision_msgs_msg_dds__ObjectHypothesisWithPose_> hyp(n);
  std::vector<std::string> class_ids(n);
  vision_msgs_msg_dds__Detection2DArray_ m{};
  m.header = header(p.timestamp(), conv, dets.frame_id);
  for (std::size_t i = 0; i < n; ++i) {
    const Detection& d = dets.items[i];
    class_ids[i] = std::to_string(d.class_id);
    hyp[i] = {};
    hyp[i].hypothesis.class_id = str(class_ids[i]);
    hyp[i].hypothesis.score = d.score;
    hyp[i].pose.pose.orientation.w = 1.0;
    d2[i] = {};
    d2[i].header = m.header;
    borrow(d2[i].results, &hyp[i], 1);
    d2[i].bbox.center.position = {d.box.center_x(), d.box.center_y()};
    d2[i].bbox.center.theta = 0.0;
    d2[i].bbox.size_x = d.box.width();
    d2[i].bbox.size_y = d.box.height();
    d2[i].id = str(d.label);
  }
  borrow(m.detections, d2.data(), n);
  use(&m);
}

Packet detections_in(void* s, const Conversion& conv, std::uint64_t seq) {
  auto& m = *static_cast<vision_msgs_msg_dds__Detection2DArray_*>(s);
  Detections dets;
  dets.frame_id = from_str(m.header.frame_id);
  dets.image_width = conv.image_width;
  dets.image_height = conv.image_height;
  for (const auto& d : span_of(m.detections)) {
    Detection out;
    const auto results = span_of(d.results);
    const std::string label = from_str(d.id);
    if (!results.empty()) {
      const auto best = std::max_element(results.begin(), results.end(), [](const auto& a, const auto& b) {
        return a.hypothesis.score < b.hypothesis.score;
      });
      const std::string cls = from_str(best->hypothesis.class_id);
      int id = 0;
      const auto [ptr, ec] = std::from_chars(cls.data(), cls.data() + cls.size(), id);
      if (ec == std::errc() && ptr == cls.data() + cls.size() && !cls.empty()) {
        out.class_id = id;
        out.label = label;
      } else {
        out.class_id = 0;  // a class name, not a number: the label is all there is
        out.label = cls;
      }
      out.score = static_cast<float>(best->hypothesis.score);
    } else {
      out.label = label;
    }
    const double cx = d.bbox.center.position.x;
    const double cy = d.bbox.center.position.y;
    if (d.bbox.size_x < 0 || d.bbox.size_y < 0 || !std::isfinite(cx) || !std::isfinite(cy))
      fail("vision_msgs/Detection2D bbox (centre " + std::to_string(cx) + ", " + std::to_string(cy) + ", size " +
           std::to_string(d.bbox.size_x) + " x " + std::to_string(d.bbox.size_y) + ") is not a box");
    out.box = {static_cast<float>(cx - 0.5 * d.bbox.size_x), static_cast<float>(cy - 0.5 * d.bbox.size_y),
               static_cast<float>(cx + 0.5 * d.bbox.size_x), static_cast<float>(cy + 0.5 * d.bbox.size_y)};
    dets.items.push_back(std::move(out));
  }
  return Packet::make<Detections>(stamp_of(m.header, conv), seq, std::move(dets));
}

// --- vision_msgs/Detection3DArray (publish only) ------------------------------------------------------

void detection3d_out(const Packet& p, const Conversion& conv, const std::function<void(const void*)>& use) {
  const auto& objs = p.get<LocalisedObjects>();
  std::vector<const LocalisedObject*> placed;
  for (const auto& o : objs.items)
    if (has_position(o.quality)) placed.push_back(&o);
  const std::size_t n = placed.size();
  std::vector<vision_msgs_msg_dds__Detection3D_> d3(n);
  std::vector<vision_msgs_msg_dds__ObjectHypothesisWithPose_> hyp(n);
  std::vector<std::string> class_ids(n);
  const std::string base = "base";
  vision_msgs_msg_dds__Detection3DArray_ m{};
  m.header = header(p.timestamp(), conv, base);
  for (std::size_t i = 0; i < n; ++i) {
    const LocalisedObject& o = *placed[i];
    class_ids[i] = std::to_string(o.detection.class_id);
    hyp[i] = {};
    hyp[i].hypothesis.class_id = str(class_ids[i]);
    hyp[i].hypothesis.score = o.detection.score;
    hyp[i].pose.pose.position = {o.p_B.x, o.p_B.y, o.p_B.z};
    hyp[i].pose.pose.orientation.w = 1.0;
    d3[i] = {};
    d3[i].header = m.header;
    borrow(d3[i].results, &hyp[i], 1);
    d3[i].bbox.center.position = {o.p_B.x, o.p_B.y, o.p_B.z};
    d3[i].bbox.center.orientation.w = 1.0;
    d3[i].bbox.size = {0.0, 0.0, std::isfinite(o.height_m) ? o.height_m : 0.0};
    d3[i].id = str(o.detection.label);
  }
  borrow(m.detections, d3.data(), n);
  use(&m);
}

// --- geometry_msgs/PoseStamped -----------------------------------------------------------------------

void pose_out(const Packet& p, const Conversion& conv, const std::function<void(const void*)>& use) {
  geometry_msgs_msg_dds__PoseStamped_ m{};
  m.header = header(p.timestamp(), conv, conv.frame_id);
  m.pose = to_msg(p.get<Pose>());
  use(&m);
}

Packet pose_in(void* s, const Conversion& conv, std::uint64_t seq) {
  auto& m = *static_cast<geometry_msgs_msg_dds__PoseStamped_*>(s);
  const std::string frame = from_str(m.header.frame_id);
  if (!conv.frame_id.empty() && frame != conv.frame_id)
    fail("geometry_msgs/PoseStamped is in frame '" + frame + "', not '" + conv.frame_id + "' (frame_id)");
  return Packet::make<Pose>(stamp_of(m.header, conv), seq, from_msg(m.pose));
}

// --- sensor_msgs/JointState (publish only) -------------------------------------------------------------

void joint_state_out(const Packet& p, const Conversion& conv, const std::function<void(const void*)>& use) {
  const auto& rs = p.get<RobotState>();
  std::vector<std::string> names = conv.joint_names;
  if (names.empty())
    for (std::size_t i = 0; i < rs.joints_rad.size(); ++i) names.push_back("joint_" + std::to_string(i + 1));
  if (names.size() != rs.joints_rad.size())
    fail("the robot state has " + std::to_string(rs.joints_rad.size()) + " joints but joint_names lists " +
         std::to_string(names.size()));
  std::vector<char*> name_ptrs;
  for (const auto& n : names) name_ptrs.push_back(str(n));
  sensor_msgs_msg_dds__JointState_ m{};
  const std::string frame;
  m.header = header(p.timestamp(), conv, frame);
  borrow(m.name, name_ptrs.data(), name_ptrs.size());
  borrow(m.position, rs.joints_rad.data(), rs.joints_rad.size());
  use(&m);
}

// --- pipekit_msgs ------------------------------------------------------------------------------------

void localised_out(const Packet& p, const Conversion& conv, const std::function<void(const void*)>& use) {
  const auto& objs = p.get<LocalisedObjects>();
  std::vector<pipekit_msgs_msg_dds__LocalisedObject_> items(objs.items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const LocalisedObject& o = objs.items[i];
    auto& it = items[i];
    it = {};
    it.detection = {o.detection.class_id, str(o.detection.label), o.detection.score,
                    o.detection.box.x1, o.detection.box.y1, o.detection.box.x2, o.detection.box.y2};
    it.p_b = {o.p_B.x, o.p_B.y, o.p_B.z};
    it.height_m = o.height_m;
    it.points = o.points;
    it.quality = static_cast<std::uint8_t>(o.quality);
    it.reason = str(o.reason);
  }
  const std::string base = "base";
  pipekit_msgs_msg_dds__LocalisedObjects_ m{};
  m.header = header(p.timestamp(), conv, base);
  m.x_bc = to_msg(objs.X_BC);
  borrow(m.items, items.data(), items.size());
  use(&m);
}

Packet localised_in(void* s, const Conversion& conv, std::uint64_t seq) {
  auto& m = *static_cast<pipekit_msgs_msg_dds__LocalisedObjects_*>(s);
  LocalisedObjects objs;
  objs.X_BC = from_msg(m.x_bc);
  for (const auto& it : span_of(m.items)) {
    if (it.quality > static_cast<std::uint8_t>(SampleQuality::kOutsideImage))
      fail("pipekit_msgs/LocalisedObject quality " + std::to_string(it.quality) + " is not 0 ... 3");
    LocalisedObject o;
    o.detection.class_id = it.detection.class_id;
    o.detection.label = from_str(it.detection.label);
    o.detection.score = it.detection.score;
    o.detection.box = {it.detection.x1, it.detection.y1, it.detection.x2, it.detection.y2};
    o.p_B = {it.p_b.x, it.p_b.y, it.p_b.z};
    o.height_m = it.height_m;
    o.points = it.points;
    o.quality = static_cast<SampleQuality>(it.quality);
    o.reason = from_str(it.reason);
    objs.items.push_back(std::move(o));
  }
  return Packet::make<LocalisedObjects>(stamp_of(m.header, conv), seq, std::move(objs));
}

MotionOutcome outcome_from(std::uint8_t v, const char* field) {
  if (v > static_cast<std::uint8_t>(MotionOutcome::kFailed)) fail(std::string(field) + " " + std::to_string(v) + " is not 0 ... 3");
  return static_cast<MotionOutcome>(v);
}

void robot_state_out(const Packet& p, const Conversion& conv, const std::function<void(const void*)>& use) {
  const auto& rs = p.get<RobotState>();
  const std::string base = "base";
  pipekit_msgs_msg_dds__RobotState_ m{};
  m.header = header(p.timestamp(), conv, base);
  borrow(m.joints_rad, rs.joints_rad.data(), rs.joints_rad.size());
  m.x_bt = to_msg(rs.X_BT);
  m.connected = rs.connected;
  m.motors_on = rs.motors_on;
  m.moving = rs.moving;
  m.last_id = rs.last_id;
  m.last_outcome = static_cast<std::uint8_t>(rs.last_outcome);
  m.message = str(rs.message);
  use(&m);
}

Packet robot_state_in(void* s, const Conversion& conv, std::uint64_t seq) {
  auto& m = *static_cast<pipekit_msgs_msg_dds__RobotState_*>(s);
  RobotState rs;
  const auto j = span_of(m.joints_rad);
  rs.joints_rad.assign(j.begin(), j.end());
  rs.X_BT = from_msg(m.x_bt);
  rs.connected = m.connected;
  rs.motors_on = m.motors_on;
  rs.moving = m.moving;
  rs.last_id = m.last_id;
  rs.last_outcome = outcome_from(m.last_outcome, "pipekit_msgs/RobotState last_outcome");
  rs.message = from_str(m.message);
  return Packet::make<RobotState>(stamp_of(m.header, conv), seq, std::move(rs));
}

void motion_result_out(const Packet& p, const Conversion& conv, const std::function<void(const void*)>& use) {
  const auto& r = p.get<MotionResult>();
  const std::string frame;
  pipekit_msgs_msg_dds__MotionResult_ m{};
  m.header = header(p.timestamp(), conv, frame);
  m.id = r.id;
  m.outcome = static_cast<std::uint8_t>(r.outcome);
  m.reason = str(r.reason);
  use(&m);
}

Packet motion_result_in(void* s, const Conversion& conv, std::uint64_t seq) {
  auto& m = *static_cast<pipekit_msgs_msg_dds__MotionResult_*>(s);
  MotionResult r;
  r.id = m.id;
  r.outcome = outcome_from(m.outcome, "pipekit_msgs/MotionResult outcome");
  r.reason = from_str(m.reason);
  return Packet::make<MotionResult>(stamp_of(m.header, conv), seq, std::move(r));
}

void gripper_state_out(const Packet& p, const Conversion& conv, const std::function<void(const void*)>& use) {
  const auto& g = p.get<GripperState>();
  const std::string frame;
  pipekit_msgs_msg_dds__GripperState_ m{};
  m.header = header(p.timestamp(), conv, frame);
  m.last_id = g.last_id;
  m.last_outcome = static_cast<std::uint8_t>(g.last_outcome);
  m.angle_deg = g.angle_deg;
  m.hold = static_cast<std::uint8_t>(g.hold);
  m.held_object_id = g.held_object_id;
  m.message = str(g.message);
  use(&m);
}

Packet gripper_state_in(void* s, const Conversion& conv, std::uint64_t seq) {
  auto& m = *static_cast<pipekit_msgs_msg_dds__GripperState_*>(s);
  GripperState g;
  g.last_id = m.last_id;
  g.last_outcome = outcome_from(m.last_outcome, "pipekit_msgs/GripperState last_outcome");
  g.angle_deg = m.angle_deg;
  if (m.hold > static_cast<std::uint8_t>(GripperHold::kHolding))
    fail("pipekit_msgs/GripperState hold " + std::to_string(m.hold) + " is not 0 ... 2");
  g.hold = static_cast<GripperHold>(m.hold);
  g.held_object_id = m.held_object_id;
  g.message = from_str(m.message);
  return Packet::make<GripperState>(stamp_of(m.header, conv), seq, std::move(g));
}

}  // namespace

std::span<const MessageInfo> message_table() { return kTable; }

const MessageInfo* find_message(std::string_view ros_type) {
  for (const MessageInfo& m : kTable)
    if (ros_type == m.ros_type) return &m;
  return nullptr;
}

const MessageInfo& message_info(MessageKind k) {
  for (const MessageInfo& m : kTable)
    if (m.kind == k) return m;
  throw std::logic_error("unknown message kind");
}

std::vector<std::string> message_names() {
  std::vector<std::string> v;
  for (const MessageInfo& m : kTable) v.emplace_back(m.ros_type);
  return v;
}

RosTime to_ros_time(std::int64_t ns) {
  std::int64_t sec = ns / 1000000000;
  std::int64_t rem = ns % 1000000000;
  if (rem < 0) {
    rem += 1000000000;
    --sec;
  }
  if (sec < INT32_MIN || sec > INT32_MAX)
    fail("the stamp " + std::to_string(ns) + " ns is outside builtin_interfaces/Time (int32 seconds)");
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(rem)};
}

std::int64_t from_ros_time(std::int32_t sec, std::uint32_t nanosec) {
  return static_cast<std::int64_t>(sec) * 1000000000 + static_cast<std::int64_t>(nanosec);
}

std::string StampRange::str() const {
  if (count == 0) return "no stamps";
  auto f = [](std::int64_t ns) {
    const RosTime t = to_ros_time(ns);
    char b[32];
    std::snprintf(b, sizeof b, "%d.%09u", t.sec, t.nanosec);
    return std::string(b);
  };
  return "stamps " + f(first_ns) + " ... " + f(last_ns) + " s";
}

void with_sample(MessageKind kind, const Packet& packet, const Conversion& conv,
                 const std::function<void(const void*)>& use) {
  switch (kind) {
    case MessageKind::kImage: return image_out(packet, conv, use);
    case MessageKind::kCameraInfo: return camera_info_out(packet, conv, use);
    case MessageKind::kRgbdCameraInfo: return rgbd_camera_info_out(packet, conv, use);
    case MessageKind::kDetection2DArray: return detections_out(packet, conv, use);
    case MessageKind::kDetection3DArray: return detection3d_out(packet, conv, use);
    case MessageKind::kPoseStamped: return pose_out(packet, conv, use);
    case MessageKind::kJointState: return joint_state_out(packet, conv, use);
    case MessageKind::kLocalisedObjects: return localised_out(packet, conv, use);
    case MessageKind::kRobotState: return robot_state_out(packet, conv, use);
    case MessageKind::kMotionResult: return motion_result_out(packet, conv, use);
    case MessageKind::kGripperState: return gripper_state_out(packet, conv, use);
  }
  fail("unknown message kind");
}

Packet packet_from_sample(MessageKind kind, void* sample, const Conversion& conv, std::uint64_t sequence) {
  switch (kind) {
    case MessageKind::kImage: return image_in(sample, conv, sequence);
    case MessageKind::kCameraInfo: return camera_info_in(sample, conv, sequence);
    case MessageKind::kRgbdCameraInfo: return rgbd_camera_info_in(sample, conv, sequence);
    case MessageKind::kDetection2DArray: return detections_in(sample, conv, sequence);
    case MessageKind::kPoseStamped: return pose_in(sample, conv, sequence);
    case MessageKind::kLocalisedObjects: return localised_in(sample, conv, sequence);
    case MessageKind::kRobotState: return robot_state_in(sample, conv, sequence);
    case MessageKind::kMotionResult: return motion_result_in(sample, conv, sequence);
    case MessageKind::kGripperState: return gripper_state_in(sample, conv, sequence);
    case MessageKind::kDetection3DArray:
    case MessageKind::kJointState: break;
  }
  fail(std::string(message_info(kind).ros_type) + " is published only: it cannot hold a whole " +
       message_info(kind).pipekit_type);
}

}  // namespace pipekit::dds
