#include "viewer.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "jpeg.hpp"

namespace pipekit::viewer {

namespace {

const cv::Scalar kDetectionColour(60, 200, 60);   // green
const cv::Scalar kLocalisedColour(255, 190, 0);   // light blue
const cv::Scalar kFlaggedColour(40, 40, 230);     // red
const cv::Scalar kTargetColour(0, 230, 255);      // yellow
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string xyz(const Vec3& p) { return "(" + fixed(p.x, 3) + ", " + fixed(p.y, 3) + ", " + fixed(p.z, 3) + ") m"; }

/// Text with a dark background, its baseline-left corner at `org`, kept inside the image.
void label(cv::Mat& im, const std::string& text, cv::Point org, const cv::Scalar& colour, double scale) {
  int baseline = 0;
  const int thickness = 1;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  org.x = std::clamp(org.x, 0, std::max(0, im.cols - size.width));
  org.y = std::clamp(org.y, size.height + 2, std::max(size.height + 2, im.rows - baseline - 2));
  cv::rectangle(im, cv::Point(org.x - 1, org.y - size.height - 2), cv::Point(org.x + size.width + 1, org.y + baseline + 1),
                cv::Scalar(20, 20, 20), cv::FILLED);
  cv::putText(im, text, org, kFont, scale, colour, thickness, cv::LINE_AA);
}

cv::Rect scaled(const BoxPx& b, double sx, double sy) {
  const int x1 = static_cast<int>(std::lround(b.x1 * sx)), y1 = static_cast<int>(std::lround(b.y1 * sy));
  const int x2 = static_cast<int>(std::lround(b.x2 * sx)), y2 = static_cast<int>(std::lround(b.y2 * sy));
  return {cv::Point(x1, y1), cv::Point(std::max(x2, x1 + 1), std::max(y2, y1 + 1))};
}

}  // namespace

void Viewer::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  if (!params_.folder.value.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(params_.folder.value, ec);
    if (!ec && !std::filesystem::is_directory(params_.folder.value, ec)) ec = std::make_error_code(std::errc::not_a_directory);
    if (ec) cfg.fail("folder", "cannot create folder '" + params_.folder.string() + "': " + ec.message());
  }
  if (params_.port > 0) {
    MjpegServer::Options o;
    o.bind = params_.bind;
    o.port = static_cast<int>(params_.port);
    o.max_clients = static_cast<int>(params_.max_clients);
    o.title = cfg.node_id();
    try {
      server_ = std::make_unique<MjpegServer>(o);
    } catch (const std::invalid_argument& e) {
      cfg.fail("bind", e.what());
    } catch (const std::exception& e) {
      cfg.fail("port", e.what());
    }
  }
}

void Viewer::stop() {
  if (server_) server_->stop();
}

Status Viewer::process(Context& ctx) {
  const Image& in = ctx.get(kImage);
  if (in.empty()) return Status::error("empty image");
  int type = 0;
  int conversion = -1;
  switch (in.format) {
    case PixelFormat::kBgr8: type = CV_8UC3; break;
    case PixelFormat::kRgb8: type = CV_8UC3; conversion = cv::COLOR_RGB2BGR; break;
    case PixelFormat::kBgra8: type = CV_8UC4; conversion = cv::COLOR_BGRA2BGR; break;
    case PixelFormat::kGray8: type = CV_8UC1; conversion = cv::COLOR_GRAY2BGR; break;
    default:
      return Status::error(std::string("cannot show a ") + pixel_format_name(in.format) + " image: give bgr8, rgb8, bgra8 or gray8");
  }
  const cv::Mat src(in.height, in.width, type, const_cast<std::uint8_t*>(in.data()), in.stride);
  const int out_w = params_.width_px > 0 ? static_cast<int>(params_.width_px) : in.width;
  const int out_h = std::max(1, static_cast<int>(std::lround(static_cast<double>(in.height) * out_w / in.width)));
  Image out = Image::allocate_for_overwrite(out_w, out_h, PixelFormat::kBgr8, in.frame_id);
  cv::Mat im(out_h, out_w, CV_8UC3, out.mutable_data(), out.stride);
  {
    cv::Mat bgr;
    if (conversion >= 0) cv::cvtColor(src, bgr, conversion);
    else bgr = src;
    if (out_w == in.width) bgr.copyTo(im);
    else cv::resize(bgr, im, im.size(), 0, 0, cv::INTER_AREA);
  }
  const double text_scale = std::clamp(out_w / 1900.0, 0.35, 1.2);
  const int line = std::max(1, out_w / 640);
  // Boxes are in the detector's image: scale from its size (or the frame's when it does not say).
  const auto scales = [&](int w, int h) {
    return std::pair<double, double>{static_cast<double>(out_w) / (w > 0 ? w : in.width), static_cast<double>(out_h) / (h > 0 ? h : in.height)};
  };
  const Detections* det = ctx.try_get(kDetections);
  const LocalisedObjects* objs = ctx.try_get(kObjects);
  const ToolTarget* target = ctx.try_get(kTarget);
  const int det_w = det != nullptr ? det->image_width : 0, det_h = det != nullptr ? det->image_height : 0;
  const auto [sx, sy] = scales(det_w, det_h);
  if (det != nullptr) {
    for (const Detection& d : det->items) {
      const cv::Rect r = scaled(d.box, sx, sy);
      cv::rectangle(im, r, kDetectionColour, line);
      label(im, d.label + " " + fixed(d.score, 2), cv::Point(r.x, r.y - 4), kDetectionColour, text_scale);
    }
  }
  const LocalisedObject* targeted = nullptr;
  if (objs != nullptr) {
    double best = 0.08;  // [m]: the object the target is for lies within this of it (a grasp point moves to the axis)
    for (const LocalisedObject& o : objs->items) {
      const cv::Rect r = scaled(o.detection.box, sx, sy);
      const bool ok = has_position(o.quality);
      cv::rectangle(im, r, ok ? kLocalisedColour : kFlaggedColour, line);
      if (det == nullptr) label(im, o.detection.label + " " + fixed(o.detection.score, 2), cv::Point(r.x, r.y - 4), kLocalisedColour, text_scale);
      std::string text = ok ? xyz(o.p_B) : std::string(to_string(o.quality)) + (o.reason.empty() ? "" : ": " + o.reason);
      if (ok && std::isfinite(o.height_m)) text += " h " + fixed(o.height_m, 3);
      label(im, text, cv::Point(r.x, r.y + r.height + static_cast<int>(18 * text_scale / 0.5)), ok ? kLocalisedColour : kFlaggedColour,
            text_scale);
      if (ok && target != nullptr && target->id != 0) {
        const double dist = std::hypot(o.p_B.x - target->X_BT.position_m.x, o.p_B.y - target->X_BT.position_m.y);
        if (dist < best) {
          best = dist;
          targeted = &o;
        }
      }
    }
  }
  if (targeted != nullptr) {
    const cv::Rect r = scaled(targeted->detection.box, sx, sy);
    cv::rectangle(im, r + cv::Point(-3 * line, -3 * line) + cv::Size(6 * line, 6 * line), kTargetColour, 2 * line);
  }
  int y = static_cast<int>(24 * text_scale / 0.5);
  if (target != nullptr && target->id != 0) {
    label(im, "target: " + target->label + " grasp at " + xyz(target->X_BT.position_m), cv::Point(8, y), kTargetColour, text_scale);
  } else {
    label(im, "target: none", cv::Point(8, y), kTargetColour, text_scale);
  }
  label(im, "frame " + std::to_string(frames_) + "  t=" + fixed(ctx.timestamp().seconds(), 3) + " s", cv::Point(8, out_h - 8),
        cv::Scalar(230, 230, 230), text_scale);

  const bool write = !params_.folder.value.empty() && frames_ % static_cast<std::uint64_t>(params_.every) == 0;
  const bool stream = server_ != nullptr && server_->stream_clients() > 0 && frames_ % static_cast<std::uint64_t>(params_.stream_every) == 0;
  if (write || stream) {
    auto jpeg = std::make_shared<std::vector<std::uint8_t>>();
    std::string error;
    if (!encode_jpeg_bgr(out.data(), out.width, out.height, out.stride, params_.jpeg_quality, *jpeg, error))
      return Status::error("JPEG encoding failed: " + error);
    if (write) {
      char name[32];
      std::snprintf(name, sizeof name, "%06llu.jpg", static_cast<unsigned long long>(frames_));
      const std::filesystem::path file = params_.folder.value / (params_.prefix + name);
      const std::filesystem::path tmp = params_.folder.value / ("." + params_.prefix + name + ".tmp");
      {
        std::ofstream f(tmp, std::ios::binary);
        f.write(reinterpret_cast<const char*>(jpeg->data()), static_cast<std::streamsize>(jpeg->size()));
        if (!f) {
          std::error_code ec;
          std::filesystem::remove(tmp, ec);
          return Status::error("cannot write '" + file.string() + "'");
        }
      }
      std::error_code ec;
      std::filesystem::rename(tmp, file, ec);
      if (ec) return Status::error("cannot write '" + file.string() + "': " + ec.message());
      ++written_;
    }
    if (stream) server_->publish(std::move(jpeg));
  }
  ++frames_;
  ctx.emit(kAnnotated, std::move(out));
  return Status::ok();
}

}  // namespace pipekit::viewer
