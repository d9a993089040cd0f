#include "chessboard_detector.hpp"

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "pipekit/types/eigen.hpp"

namespace pipekit::calibration {

void ChessboardDetector::configure(Config& cfg) {
  params_ = cfg.params<Params>();
  if (params_.squares.size() != 2) cfg.fail("squares", "give two numbers: [squares along x, squares along y]");
  if (params_.squares[0] < 3 || params_.squares[1] < 3 || params_.squares[0] > 100 || params_.squares[1] > 100)
    cfg.fail("squares", "each count must be 3 ... 100 squares, got [" + std::to_string(params_.squares[0]) + ", " +
                            std::to_string(params_.squares[1]) + "]");
  board_.cols = static_cast<int>(params_.squares[0]);
  board_.rows = static_cast<int>(params_.squares[1]);
  board_.square_m = params_.square_mm * 1e-3;
  options_.subpix_half_window_px = params_.subpix_half_window_px;
  options_.fast_check = params_.fast_check;
  options_.adaptive_threshold = params_.adaptive_threshold;
  options_.sector_based_fallback = params_.sector_based_fallback;
  if (!params_.intrinsics.value.empty()) {
    try {
      file_intrinsics_ = load_intrinsics(params_.intrinsics.value, params_.intrinsics_section);
    } catch (const CalibrationInputError& e) {
      cfg.fail("intrinsics", e.what());
    }
  }
}

ChessboardView ChessboardDetector::detect(const Image& image, const BoardSpec& board, const DetectOptions& options,
                                          const CameraInfo* intrinsics, double max_pose_rms_px, const cv::Rect& roi,
                                          cv::Rect* box) {
  ChessboardView v;
  v.frame_id = image.frame_id;
  v.image_width = image.width;
  v.image_height = image.height;
  v.board = board;
  if (image.empty()) {
    v.reason = "the image is empty";
    return v;
  }
  cv::Mat gray;
  auto* data = const_cast<std::uint8_t*>(image.data());
  switch (image.format) {
    case PixelFormat::kGray8: gray = cv::Mat(image.height, image.width, CV_8UC1, data, image.stride); break;
    case PixelFormat::kBgr8:
      cv::cvtColor(cv::Mat(image.height, image.width, CV_8UC3, data, image.stride), gray, cv::COLOR_BGR2GRAY);
      break;
    case PixelFormat::kRgb8:
      cv::cvtColor(cv::Mat(image.height, image.width, CV_8UC3, data, image.stride), gray, cv::COLOR_RGB2GRAY);
      break;
    case PixelFormat::kBgra8:
      cv::cvtColor(cv::Mat(image.height, image.width, CV_8UC4, data, image.stride), gray, cv::COLOR_BGRA2GRAY);
      break;
    default:
      v.reason = std::string("cannot search a ") + pixel_format_name(image.format) +
                 " image (gray8, bgr8, rgb8 or bgra8 expected)";
      return v;
  }
  CornerResult c;
  const cv::Rect area = roi & cv::Rect(0, 0, gray.cols, gray.rows);
  if (area.width >= 32 && area.height >= 32 && area.area() < gray.cols * gray.rows) {
    c = find_board_corners(gray(area), board, options);
    if (c.found)
      for (cv::Point2f& p : c.corners) p += cv::Point2f(static_cast<float>(area.x), static_cast<float>(area.y));
  }
  if (!c.found) c = find_board_corners(gray, board, options);
  if (c.found && box != nullptr) *box = cv::boundingRect(c.corners);
  if (!c.found) {
    v.reason = c.reason;
    return v;
  }
  v.found = true;
  v.corners_px.reserve(c.corners.size());
  for (const cv::Point2f& p : c.corners) v.corners_px.push_back({p.x, p.y});
  if (!c.reason.empty()) {
    v.reason = c.reason + "; no pose";
    return v;
  }
  if (intrinsics == nullptr) {
    v.reason = "no intrinsics: corners only";
    return v;
  }
  if (intrinsics->width > 0 && (intrinsics->width != image.width || intrinsics->height != image.height)) {
    v.reason = "the intrinsics are for " + std::to_string(intrinsics->width) + "x" + std::to_string(intrinsics->height) +
               " images, this one is " + std::to_string(image.width) + "x" + std::to_string(image.height) + ": no pose";
    return v;
  }
  double rms = 0;
  const Eigen::Isometry3d X = solve_board_pose(c.corners, board, *intrinsics, rms);
  v.intrinsics = *intrinsics;
  v.pose_rms_px = rms;
  if (!(rms <= max_pose_rms_px)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the pose reprojects the corners to %.2f px RMS (at most %.2f): no pose", rms,
                  max_pose_rms_px);
    v.reason = buf;
    return v;
  }
  v.X_C_board = to_pose(X);
  v.has_pose = true;
  return v;
}

Status ChessboardDetector::process(Context& ctx) {
  const Image& image = ctx.get(kImage);
  const CameraInfo* intr = nullptr;
  if (file_intrinsics_) {
    intr = &*file_intrinsics_;
  } else if (const RgbdCameraInfo* info = ctx.try_get(kInfo)) {
    intr = params_.camera == "depth" ? &info->depth : &info->color;
  }
  cv::Rect roi;
  if (params_.track && last_box_.area() > 0) {
    // The last board's corners, grown by one board size each way (the squares outside the corners, and
    // a board that moved).
    const int gx = last_box_.width, gy = last_box_.height;
    roi = cv::Rect(last_box_.x - gx, last_box_.y - gy, last_box_.width + 2 * gx, last_box_.height + 2 * gy);
  }
  cv::Rect box;
  ChessboardView v = detect(image, board_, options_, intr, params_.max_pose_rms_px, roi, &box);
  last_box_ = v.found ? box : cv::Rect();
  if (const std::string* name = ctx.try_get(kName)) {
    v.source = *name;
  } else {
    v.source = "frame " + std::to_string(ctx.packet(kImage).sequence());
  }
  ctx.emit(kView, std::move(v));
  return Status::ok();
}

}  // namespace pipekit::calibration
