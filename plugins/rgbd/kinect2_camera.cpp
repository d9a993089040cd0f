#include "kinect2_camera.hpp"

#include <libfreenect2/config.h>
#include <libfreenect2/frame_listener_impl.h>
#include <libfreenect2/logger.h>
#include <libfreenect2/packet_pipeline.h>
#include <libfreenect2/registration.h>

#include <cmath>
#include <cstdint>
#include <libfreenect2/libfreenect2.hpp>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "recording.hpp"

#ifndef LIBFREENECT2_THREADING_STDLIB
#error "kinect2_camera needs libfreenect2 built with its default std::thread threading (waitForNewFrame with a timeout)"
#endif

namespace pipekit::rgbd {
namespace {

constexpr int kColorWidth = 1920;
constexpr int kColorHeight = 1080;
constexpr int kIrWidth = 512;
constexpr int kIrHeight = 424;

/// The packet pipeline of that name, or nullptr when libfreenect2 was built without it.
libfreenect2::PacketPipeline* make_pipeline(const std::string& name) {
  if (name == "cpu") return new libfreenect2::CpuPacketPipeline();
#ifdef LIBFREENECT2_WITH_OPENGL_SUPPORT
  if (name == "opengl") return new libfreenect2::OpenGLPacketPipeline();
#endif
#ifdef LIBFREENECT2_WITH_OPENCL_SUPPORT
  if (name == "opencl") return new libfreenect2::OpenCLPacketPipeline();
#endif
#ifdef LIBFREENECT2_WITH_CUDA_SUPPORT
  if (name == "cuda") return new libfreenect2::CudaPacketPipeline();
#endif
  return nullptr;
}

/// libfreenect2 logs every USB transfer problem to the console at Info; keep warnings and errors.
void quiet_logger() {
  static std::once_flag once;
  std::call_once(
      once, [] { libfreenect2::setGlobalLogger(libfreenect2::createConsoleLogger(libfreenect2::Logger::Warning)); });
}

/// Float millimetres to 16-bit millimetres: no return (0, inf, NaN) and out of range become 0.
void to_mm16(const cv::Mat& depth_f32, Image& out) {
  for (int y = 0; y < depth_f32.rows; ++y) {
    const float* src = depth_f32.ptr<float>(y);
    auto* dst = reinterpret_cast<std::uint16_t*>(out.mutable_row(y));
    for (int x = 0; x < depth_f32.cols; ++x) {
      const float v = src[x];
      dst[x] = std::isfinite(v) && v > 0.5F && v < 65535.5F ? static_cast<std::uint16_t>(std::lround(v)) : 0;
    }
  }
}

}  // namespace

struct Kinect2Camera::Device {
  // Destroyed in reverse: the device is stopped and closed first; Freenect2 owns and deletes it.
  std::unique_ptr<libfreenect2::Freenect2> freenect2;
  std::unique_ptr<libfreenect2::SyncMultiFrameListener> listener;
  std::unique_ptr<libfreenect2::Registration> registration;
  libfreenect2::Freenect2Device* device = nullptr;
  std::unique_ptr<libfreenect2::Frame> undistorted;
  std::unique_ptr<libfreenect2::Frame> registered;
  std::unique_ptr<libfreenect2::Frame> bigdepth;
  bool started = false;

  Device() = default;
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  ~Device() {
    if (device != nullptr) {
      if (started) device->stop();
      device->close();
    }
  }
};

Kinect2Camera::Kinect2Camera() = default;
Kinect2Camera::~Kinect2Camera() = default;

void Kinect2Camera::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  if (params_.min_depth_m >= params_.max_depth_m)
    cfg.fail("max_depth_m", "must be more than min_depth_m (" + std::to_string(params_.min_depth_m) + " m)");
  if (!params_.registration && params_.camera_file.value.empty())
    cfg.fail("camera_file",
             "registration: false needs camera_file with the calibrated X_CD: libfreenect2 does not give the depth "
             "camera's pose in the colour camera");
  quiet_logger();
  auto dev = std::make_unique<Device>();
  dev->freenect2 = std::make_unique<libfreenect2::Freenect2>();
  const int n = dev->freenect2->enumerateDevices();
  if (n <= 0)
    cfg.fail("serial",
             "no Kinect v2 found by libfreenect2: is it on a USB 3 port and powered, and may this user open it "
             "(libfreenect2's udev rules, 90-kinect2.rules)?");
  std::string serials;
  bool known = params_.serial.empty();
  for (int i = 0; i < n; ++i) {
    const std::string s = dev->freenect2->getDeviceSerialNumber(i);
    serials += (serials.empty() ? "" : ", ") + s;
    known = known || s == params_.serial;
  }
  if (!known) cfg.fail("serial", "no Kinect v2 with serial '" + params_.serial + "'; found: " + serials);
  const std::string serial = params_.serial.empty() ? dev->freenect2->getDefaultDeviceSerialNumber() : params_.serial;

  libfreenect2::PacketPipeline* pipeline = make_pipeline(params_.pipeline);
  if (pipeline == nullptr)
    cfg.fail("pipeline",
             "libfreenect2 was built without the '" + params_.pipeline + "' pipeline; use cpu, or rebuild it");
  dev->device = dev->freenect2->openDevice(serial, pipeline);  // owns the pipeline from here
  if (dev->device == nullptr) cfg.fail("serial", "libfreenect2 cannot open the Kinect v2 " + serial);

  libfreenect2::Freenect2Device::Config config;
  config.MinDepth = static_cast<float>(params_.min_depth_m);
  config.MaxDepth = static_cast<float>(params_.max_depth_m);
  dev->device->setConfiguration(config);
  dev->listener =
      std::make_unique<libfreenect2::SyncMultiFrameListener>(libfreenect2::Frame::Color | libfreenect2::Frame::Depth);
  dev->device->setColorFrameListener(dev->listener.get());
  dev->device->setIrAndDepthFrameListener(dev->listener.get());
  if (!dev->device->start()) cfg.fail("serial", "libfreenect2 cannot start the streams of the Kinect v2 " + serial);
  dev->started = true;

  // The factory parameters are read from the device once it streams.
  const libfreenect2::Freenect2Device::IrCameraParams ir = dev->device->getIrCameraParams();
  const libfreenect2::Freenect2Device::ColorCameraParams color = dev->device->getColorCameraParams();
  dev->registration = std::make_unique<libfreenect2::Registration>(ir, color);
  dev->undistorted = std::make_unique<libfreenect2::Frame>(kIrWidth, kIrHeight, 4);
  dev->registered = std::make_unique<libfreenect2::Frame>(kIrWidth, kIrHeight, 4);
  dev->bigdepth = std::make_unique<libfreenect2::Frame>(kColorWidth, kColorHeight + 2, 4);

  const int depth_w = params_.registration ? kColorWidth : kIrWidth;
  const int depth_h = params_.registration ? kColorHeight : kIrHeight;
  if (!params_.camera_file.value.empty()) {
    camera_ = camera_override(cfg, params_.camera_file.string(), kColorWidth, kColorHeight, depth_w, depth_h);
  } else {
    // Flipped images are a proper pinhole again, with the principal point mirrored.
    const auto cx = [&](double c, int w) { return params_.flip ? (w - 1) - c : c; };
    camera_.color =
        CameraInfo{"color", kColorWidth, kColorHeight, color.fx, color.fy, cx(color.cx, kColorWidth), color.cy, {}};
    if (params_.registration) {
      camera_.depth = camera_.color;
      camera_.depth.frame_id = "depth";
    } else {
      // Undistorted by libfreenect2: the IR model without its distortion.
      camera_.depth = CameraInfo{"depth", kIrWidth, kIrHeight, ir.fx, ir.fy, cx(ir.cx, kIrWidth), ir.cy, {}};
    }
    camera_.X_CD = Pose{};
  }
  camera_.depth_unit_m = 0.001;
  device_ = std::move(dev);
}

Status Kinect2Camera::process(Context& ctx) {
  if (ctx.stop_requested() || device_ == nullptr) return Status::end_of_stream();
  Device& d = *device_;
  libfreenect2::FrameMap frames;
  if (!d.listener->waitForNewFrame(frames, static_cast<int>(params_.timeout_s * 1000)))
    return Status::error("no frame from the Kinect v2 within " + std::to_string(params_.timeout_s) + " s (timeout_s)");
  const Timestamp arrival = ctx.now();
  // Frames go back to the listener whatever happens below.
  struct Release {
    libfreenect2::SyncMultiFrameListener* listener;
    libfreenect2::FrameMap* frames;
    ~Release() { listener->release(*frames); }
  } release{d.listener.get(), &frames};

  const libfreenect2::Frame* rgb = frames[libfreenect2::Frame::Color];
  const libfreenect2::Frame* raw_depth = frames[libfreenect2::Frame::Depth];
  if (rgb == nullptr || raw_depth == nullptr)
    return Status::error("libfreenect2 delivered a frame set without colour or depth");
  if (static_cast<int>(rgb->width) != kColorWidth || static_cast<int>(rgb->height) != kColorHeight ||
      rgb->bytes_per_pixel != 4)
    return Status::error("libfreenect2 delivered a " + std::to_string(rgb->width) + "x" + std::to_string(rgb->height) +
                         " colour frame, not 1920x1080 with 4 bytes per pixel");
  int conversion = 0;
  if (rgb->format == libfreenect2::Frame::BGRX)
    conversion = cv::COLOR_BGRA2BGR;
  else if (rgb->format == libfreenect2::Frame::RGBX)
    conversion = cv::COLOR_RGBA2BGR;
  else
    return Status::error("libfreenect2 delivered colour in format " + std::to_string(rgb->format) +
                         ", not BGRX or RGBX");

  d.registration->apply(rgb, raw_depth, d.undistorted.get(), d.registered.get(), true, d.bigdepth.get());

  Image color = Image::allocate_for_overwrite(kColorWidth, kColorHeight, PixelFormat::kBgr8, "color");
  cv::Mat bgr = as_mat(color);
  cv::cvtColor(cv::Mat(kColorHeight, kColorWidth, CV_8UC4, rgb->data), bgr, conversion);
  if (params_.flip) cv::flip(bgr, bgr, 1);

  // bigdepth has one blank row above and below the colour image's rows.
  const cv::Mat depth_f32 =
      params_.registration
          ? cv::Mat(kColorHeight + 2, kColorWidth, CV_32FC1, d.bigdepth->data).rowRange(1, kColorHeight + 1)
          : cv::Mat(kIrHeight, kIrWidth, CV_32FC1, d.undistorted->data);
  Image depth = Image::allocate_for_overwrite(depth_f32.cols, depth_f32.rows, PixelFormat::kGray16, "depth");
  to_mm16(depth_f32, depth);
  if (params_.flip) {
    cv::Mat m = as_mat(depth);
    cv::flip(m, m, 1);
  }

  // Stamped on arrival: libfreenect2 documents its device timestamp's unit inconsistently (0.1 ms in
  // some releases, 0.125 ms in others), and a wrong unit would stretch the frame spacing.
  const Timestamp t = arrival;
  ctx.emit(kColor, std::move(color), t);
  ctx.emit(kDepth, std::move(depth), t);
  ctx.emit(kInfo, camera_, t);
  return Status::ok();
}

void Kinect2Camera::stop() { device_.reset(); }

}  // namespace pipekit::rgbd
