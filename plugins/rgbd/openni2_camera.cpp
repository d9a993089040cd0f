#include "openni2_camera.hpp"

#include <OpenNI.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <utility>
#include <vector>

#include "recording.hpp"

namespace pipekit::rgbd {
namespace {

// OpenNI2 is one per process: initialised for the first camera node, shut down after the last.
std::mutex g_openni_m;
int g_openni_users = 0;

bool acquire_openni(std::string& error) {
  std::lock_guard lk(g_openni_m);
  if (g_openni_users == 0 && openni::OpenNI::initialize() != openni::STATUS_OK) {
    error = openni::OpenNI::getExtendedError();
    return false;
  }
  ++g_openni_users;
  return true;
}

void release_openni() {
  std::lock_guard lk(g_openni_m);
  if (--g_openni_users == 0) openni::OpenNI::shutdown();
}

std::string extended_error() {
  std::string e = openni::OpenNI::getExtendedError();
  while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) e.pop_back();
  while (!e.empty() && (e.front() == '\t' || e.front() == ' ')) e.erase(e.begin());
  return e.empty() ? std::string("no reason given") : e;
}

const char* format_name(openni::PixelFormat f) {
  switch (f) {
    case openni::PIXEL_FORMAT_DEPTH_1_MM:
      return "depth 1 mm";
    case openni::PIXEL_FORMAT_DEPTH_100_UM:
      return "depth 100 um";
    case openni::PIXEL_FORMAT_SHIFT_9_2:
      return "shift 9.2";
    case openni::PIXEL_FORMAT_SHIFT_9_3:
      return "shift 9.3";
    case openni::PIXEL_FORMAT_RGB888:
      return "rgb888";
    case openni::PIXEL_FORMAT_YUV422:
      return "yuv422";
    case openni::PIXEL_FORMAT_GRAY8:
      return "gray8";
    case openni::PIXEL_FORMAT_GRAY16:
      return "gray16";
    case openni::PIXEL_FORMAT_JPEG:
      return "jpeg";
    case openni::PIXEL_FORMAT_YUYV:
      return "yuyv";
  }
  return "?";
}

}  // namespace

struct Openni2Camera::Device {
  bool initialised = false;
  openni::Device device;
  openni::VideoStream color;
  openni::VideoStream depth;
  openni::VideoFrameRef color_frame;
  openni::VideoFrameRef depth_frame;
  bool have_color = false;
  bool have_depth = false;

  Device() = default;
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  ~Device() {
    color_frame.release();
    depth_frame.release();
    if (color.isValid()) {
      color.stop();
      color.destroy();
    }
    if (depth.isValid()) {
      depth.stop();
      depth.destroy();
    }
    if (device.isValid()) device.close();
    if (initialised) release_openni();
  }
};

Openni2Camera::Openni2Camera() = default;
Openni2Camera::~Openni2Camera() = default;

void Openni2Camera::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  auto dev = std::make_unique<Device>();
  std::string error;
  if (!acquire_openni(error)) cfg.fail("uri", "cannot initialise OpenNI2: " + error);
  dev->initialised = true;

  openni::Array<openni::DeviceInfo> found;
  openni::OpenNI::enumerateDevices(&found);
  if (found.getSize() == 0)
    cfg.fail("uri",
             "no OpenNI2 device found: is the camera plugged in and powered, and may this user open it "
             "(the udev rules of libopenni2-0)?");
  std::string names;
  bool known = params_.uri.empty();
  for (int i = 0; i < found.getSize(); ++i) {
    names += std::string(names.empty() ? "" : ", ") + found[i].getUri() + " (" + found[i].getVendor() + " " +
             found[i].getName() + ")";
    known = known || params_.uri == found[i].getUri();
  }
  if (!known) cfg.fail("uri", "no OpenNI2 device '" + params_.uri + "'; found: " + names);
  if (dev->device.open(params_.uri.empty() ? openni::ANY_DEVICE : params_.uri.c_str()) != openni::STATUS_OK)
    cfg.fail("uri", "cannot open OpenNI2 device " + (params_.uri.empty() ? names : "'" + params_.uri + "'") + ": " +
                        extended_error());

  // One stream: the mode of the requested size, rate and pixel format, or an error listing the modes.
  const auto open_stream = [&](openni::VideoStream& s, openni::SensorType sensor, openni::PixelFormat format, int w,
                               int h, const char* which, const char* width_param) {
    if (!dev->device.hasSensor(sensor)) cfg.fail(width_param, std::string("the device has no ") + which + " sensor");
    if (s.create(dev->device, sensor) != openni::STATUS_OK)
      cfg.fail(width_param, std::string("cannot create the ") + which + " stream: " + extended_error());
    const openni::Array<openni::VideoMode>& modes = s.getSensorInfo().getSupportedVideoModes();
    std::string list;
    for (int i = 0; i < modes.getSize(); ++i) {
      const openni::VideoMode& m = modes[i];
      if (m.getResolutionX() == w && m.getResolutionY() == h && m.getFps() == params_.fps &&
          m.getPixelFormat() == format) {
        if (s.setVideoMode(m) != openni::STATUS_OK)
          cfg.fail(width_param, std::string("cannot set the ") + which + " mode: " + extended_error());
        s.setMirroringEnabled(false);
        return;
      }
      list += std::string(list.empty() ? "" : ", ") + std::to_string(m.getResolutionX()) + "x" +
              std::to_string(m.getResolutionY()) + "@" + std::to_string(m.getFps()) + " " +
              format_name(m.getPixelFormat());
    }
    cfg.fail(width_param, std::string("the device has no ") + which + " mode " + std::to_string(w) + "x" +
                              std::to_string(h) + "@" + std::to_string(params_.fps) + " " + format_name(format) +
                              "; it has: " + list);
  };
  open_stream(dev->depth, openni::SENSOR_DEPTH, openni::PIXEL_FORMAT_DEPTH_1_MM, params_.depth_width,
              params_.depth_height, "depth", "depth_width");
  open_stream(dev->color, openni::SENSOR_COLOR, openni::PIXEL_FORMAT_RGB888, params_.color_width, params_.color_height,
              "color", "color_width");

  if (params_.registration) {
    if (!dev->device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR))
      cfg.fail("registration",
               "the device cannot register depth to colour; set registration: false and give camera_file");
    if (dev->device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) != openni::STATUS_OK)
      cfg.fail("registration", "cannot switch on depth-to-colour registration: " + extended_error());
  } else {
    if (params_.camera_file.value.empty())
      cfg.fail("camera_file",
               "registration: false needs camera_file with the calibrated X_CD: OpenNI2 does not give the depth "
               "camera's pose in the colour camera");
    dev->device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_OFF);
  }
  // Best effort: not every driver pairs the streams' frames itself; process() pairs them anyway.
  dev->device.setDepthColorSyncEnabled(true);

  if (!params_.camera_file.value.empty()) {
    camera_ = camera_override(cfg, params_.camera_file.string(), params_.color_width, params_.color_height,
                              params_.depth_width, params_.depth_height);
  } else {
    camera_.color = pinhole_from_fov("color", params_.color_width, params_.color_height,
                                     dev->color.getHorizontalFieldOfView(), dev->color.getVerticalFieldOfView());
    // Registered depth is in the colour camera's geometry, at the depth stream's resolution.
    CameraInfo d = camera_.color;
    d.frame_id = "depth";
    const double sx = static_cast<double>(params_.depth_width) / params_.color_width;
    const double sy = static_cast<double>(params_.depth_height) / params_.color_height;
    d.width = params_.depth_width;
    d.height = params_.depth_height;
    d.fx *= sx;
    d.fy *= sy;
    d.cx = (d.cx + 0.5) * sx - 0.5;
    d.cy = (d.cy + 0.5) * sy - 0.5;
    camera_.depth = d;
    camera_.X_CD = Pose{};
  }
  camera_.depth_unit_m = 0.001;

  if (dev->depth.start() != openni::STATUS_OK) cfg.fail("uri", "cannot start the depth stream: " + extended_error());
  if (dev->color.start() != openni::STATUS_OK) cfg.fail("uri", "cannot start the colour stream: " + extended_error());
  device_ = std::move(dev);
}

Status Openni2Camera::process(Context& ctx) {
  if (ctx.stop_requested() || device_ == nullptr) return Status::end_of_stream();
  Device& d = *device_;
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(params_.timeout_s));
  // Device timestamps are in microseconds; a pair is a depth and a colour frame within half a period.
  const auto max_skew_us = static_cast<std::uint64_t>(500000 / params_.fps);
  for (;;) {
    if (d.have_color && d.have_depth) {
      const std::uint64_t tc = d.color_frame.getTimestamp();
      const std::uint64_t td = d.depth_frame.getTimestamp();
      if ((tc > td ? tc - td : td - tc) <= max_skew_us) break;
      (tc < td ? d.have_color : d.have_depth) = false;  // the older one has no partner: wait for its successor
    }
    if (ctx.stop_requested()) return Status::end_of_stream();
    const auto left_ms = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left_ms <= 0)
      return Status::error("no " + std::string(!d.have_depth ? "depth" : "colour") + " frame from the device within " +
                           std::to_string(params_.timeout_s) + " s (timeout_s)");
    openni::VideoStream* streams[2] = {&d.depth, &d.color};
    int ready = -1;
    const openni::Status rc =
        openni::OpenNI::waitForAnyStream(streams, 2, &ready, static_cast<int>(std::min<long long>(left_ms, 100)));
    if (rc == openni::STATUS_TIME_OUT) continue;
    if (rc != openni::STATUS_OK || ready < 0 || ready > 1)
      return Status::error("waiting for frames failed: " + extended_error());
    openni::VideoFrameRef& frame = ready == 0 ? d.depth_frame : d.color_frame;
    if (streams[ready]->readFrame(&frame) != openni::STATUS_OK)
      return Status::error(std::string("cannot read a ") + (ready == 0 ? "depth" : "colour") +
                           " frame: " + extended_error());
    if (frame.isValid()) (ready == 0 ? d.have_depth : d.have_color) = true;
  }
  d.have_color = false;
  d.have_depth = false;

  const openni::VideoFrameRef& cf = d.color_frame;
  const openni::VideoFrameRef& df = d.depth_frame;
  if (cf.getWidth() != camera_.color.width || cf.getHeight() != camera_.color.height ||
      df.getWidth() != camera_.depth.width || df.getHeight() != camera_.depth.height)
    return Status::error("the device sent " + std::to_string(cf.getWidth()) + "x" + std::to_string(cf.getHeight()) +
                         " colour and " + std::to_string(df.getWidth()) + "x" + std::to_string(df.getHeight()) +
                         " depth frames, not the configured modes");
  Image color = Image::allocate_for_overwrite(cf.getWidth(), cf.getHeight(), PixelFormat::kBgr8, "color");
  const cv::Mat rgb(cf.getHeight(), cf.getWidth(), CV_8UC3, const_cast<void*>(cf.getData()),
                    static_cast<std::size_t>(cf.getStrideInBytes()));
  cv::Mat bgr = as_mat(color);
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  Image depth = Image::allocate_for_overwrite(df.getWidth(), df.getHeight(), PixelFormat::kGray16, "depth");
  const auto* src = static_cast<const std::uint8_t*>(df.getData());
  const std::size_t row_bytes = static_cast<std::size_t>(df.getWidth()) * 2;
  for (int y = 0; y < df.getHeight(); ++y)
    std::memcpy(depth.mutable_row(y),
                src + static_cast<std::size_t>(df.getStrideInBytes()) * static_cast<std::size_t>(y), row_bytes);

  const Timestamp t =
      clock_.stamp(static_cast<std::int64_t>(df.getTimestamp()), std::chrono::microseconds(1), ctx.now());
  ctx.emit(kColor, std::move(color), t);
  ctx.emit(kDepth, std::move(depth), t);
  ctx.emit(kInfo, camera_, t);
  return Status::ok();
}

void Openni2Camera::stop() { device_.reset(); }

}  // namespace pipekit::rgbd
