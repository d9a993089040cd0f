#pragma once
// Synthetic chessboard geometry with known answers: a camera, board poses around it, the corners'
// exact projections (with noise on request) and rendered images of the board.

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "pipekit/calibration/board.hpp"
#include "pipekit/calibration/view.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"

namespace pipekit::calibration::testing {

inline CameraInfo test_camera() {
  CameraInfo c;
  c.frame_id = "color";
  c.width = 1280;
  c.height = 960;
  c.fx = 1100.0;
  c.fy = 1095.0;
  c.cx = 652.0;
  c.cy = 471.0;
  c.distortion = {-0.12, 0.08, 0.0007, -0.0004, -0.02};
  return c;
}

inline Eigen::Isometry3d pose(double rx, double ry, double rz, double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

/// The board facing the camera (board z towards it), about `distance_m` away, tilted by (ax, ay) about
/// its own x and y, turned by az about the optical axis, its centre offset by (dx, dy) in the camera.
inline Eigen::Isometry3d facing_pose(const BoardSpec& b, double ax, double ay, double az, double dx, double dy,
                                     double distance_m) {
  const Eigen::Vector3d centre((b.corners_x() - 1) * b.square_m / 2, (b.corners_y() - 1) * b.square_m / 2, 0);
  Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
  R.linear() = (Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(az, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(ay, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(ax, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(dx, dy, distance_m);
  return X * R * Eigen::Translation3d(-centre);
}

/// A view with the exact projections of the board's corners at X_C_board, plus Gaussian noise.
inline ChessboardView project_view(const BoardSpec& b, const CameraInfo& c, const Eigen::Isometry3d& X_C_board,
                                   double noise_px, std::mt19937& rng, std::string source) {
  ChessboardView v;
  v.source = std::move(source);
  v.frame_id = c.frame_id;
  v.image_width = c.width;
  v.image_height = c.height;
  v.board = b;
  v.found = true;
  std::normal_distribution<double> n(0.0, noise_px);
  for (const cv::Point3f& p : board_points(b)) {
    const Eigen::Vector2d uv = project(c, X_C_board * Eigen::Vector3d(p.x, p.y, p.z));
    v.corners_px.push_back({static_cast<float>(uv.x() + (noise_px > 0 ? n(rng) : 0.0)),
                            static_cast<float>(uv.y() + (noise_px > 0 ? n(rng) : 0.0))});
  }
  return v;
}

/// A grey image of the board at X_C_board through a distortion-free camera `c` (the black square is
/// the one diagonally outside corner (0, 0)), on a mid-grey background; `dark` scales the whole.
inline cv::Mat render_board(const BoardSpec& b, const CameraInfo& c, const Eigen::Isometry3d& X_C_board,
                            double margin_m = 0.015) {
  const double ppm = 4000.0;  // texture pixels per metre
  const double x0 = -b.square_m - margin_m, y0 = -b.square_m - margin_m;
  const int tw = static_cast<int>((b.cols * b.square_m + 2 * margin_m) * ppm);
  const int th = static_cast<int>((b.rows * b.square_m + 2 * margin_m) * ppm);
  cv::Mat tex(th, tw, CV_8UC1, cv::Scalar(240));
  for (int ty = 0; ty < th; ++ty)
    for (int tx = 0; tx < tw; ++tx) {
      const double bx = x0 + (tx + 0.5) / ppm, by = y0 + (ty + 0.5) / ppm;
      const double fx = std::floor(bx / b.square_m), fy = std::floor(by / b.square_m);
      if (fx < -1 || fx >= b.cols - 1 || fy < -1 || fy >= b.rows - 1) continue;
      if (((static_cast<long>(fx) + static_cast<long>(fy)) & 1) == 0) tex.at<std::uint8_t>(ty, tx) = 20;
    }
  cv::GaussianBlur(tex, tex, cv::Size(0, 0), 1.5);
  // texture pixel -> board point -> image: H = K [r1 r2 t] T.
  Eigen::Matrix3d K;
  K << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1;
  Eigen::Matrix3d Rt;
  Rt.col(0) = X_C_board.rotation().col(0);
  Rt.col(1) = X_C_board.rotation().col(1);
  Rt.col(2) = X_C_board.translation();
  Eigen::Matrix3d T;
  T << 1 / ppm, 0, x0 + 0.5 / ppm, 0, 1 / ppm, y0 + 0.5 / ppm, 0, 0, 1;
  const Eigen::Matrix3d H = K * Rt * T;
  cv::Mat Hcv(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Hcv.at<double>(i, j) = H(i, j);
  cv::Mat img(c.height, c.width, CV_8UC1, cv::Scalar(128));
  cv::warpPerspective(tex, img, Hcv, img.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  return img;
}

inline Image to_image(const cv::Mat& gray, const std::string& frame_id = "color") {
  Image im = Image::allocate(gray.cols, gray.rows, PixelFormat::kGray8, frame_id);
  for (int y = 0; y < gray.rows; ++y) std::memcpy(im.mutable_row(y), gray.ptr(y), static_cast<std::size_t>(gray.cols));
  return im;
}

}  // namespace pipekit::calibration::testing
