#include "pipekit/calibration/board.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

namespace pipekit::calibration {

namespace {

// Mean grey level in a small disc around p (clipped to the image); -1 when p is outside.
double mean_around(const cv::Mat& gray, cv::Point2f p, float radius) {
  const int r = std::max(1, static_cast<int>(radius));
  const int x0 = std::max(0, static_cast<int>(p.x) - r), x1 = std::min(gray.cols - 1, static_cast<int>(p.x) + r);
  const int y0 = std::max(0, static_cast<int>(p.y) - r), y1 = std::min(gray.rows - 1, static_cast<int>(p.y) + r);
  if (x0 > x1 || y0 > y1) return -1.0;
  double sum = 0;
  int n = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      sum += gray.at<std::uint8_t>(y, x);
      ++n;
    }
  return n > 0 ? sum / n : -1.0;
}

}  // namespace

std::vector<cv::Point3f> board_points(const BoardSpec& board) {
  std::vector<cv::Point3f> pts;
  pts.reserve(static_cast<std::size_t>(board.corner_count()));
  for (int j = 0; j < board.corners_y(); ++j)
    for (int i = 0; i < board.corners_x(); ++i)
      pts.emplace_back(static_cast<float>(i * board.square_m), static_cast<float>(j * board.square_m), 0.0F);
  return pts;
}

CornerResult find_board_corners(const cv::Mat& gray, const BoardSpec& board, const DetectOptions& options) {
  CornerResult r;
  const int nx = board.corners_x(), ny = board.corners_y();
  int flags = 0;
  if (options.adaptive_threshold) flags |= cv::CALIB_CB_ADAPTIVE_THRESH;
  if (options.normalize_image) flags |= cv::CALIB_CB_NORMALIZE_IMAGE;
  if (options.fast_check) flags |= cv::CALIB_CB_FAST_CHECK;
  std::vector<cv::Point2f> raw;
  bool found = cv::findChessboardCorners(gray, cv::Size(nx, ny), raw, flags) &&
               raw.size() == static_cast<std::size_t>(nx * ny);
  if (!found && options.sector_based_fallback) {
    // The sector-based detector copes with dim, low-contrast boards the classic one misses; it runs on
    // at most ~1000 px wide (its cost grows fast with size), and the corners are refined below at full
    // resolution.
    const double scale = gray.cols > 1000 ? 1000.0 / gray.cols : 1.0;
    cv::Mat small = gray;
    if (scale < 1.0) cv::resize(gray, small, cv::Size(), scale, scale, cv::INTER_AREA);
    raw.clear();
    found = cv::findChessboardCornersSB(small, cv::Size(nx, ny), raw, 0) &&
            raw.size() == static_cast<std::size_t>(nx * ny);
    if (found && scale < 1.0)
      for (cv::Point2f& p : raw) p = cv::Point2f(static_cast<float>((p.x + 0.5) / scale - 0.5),
                                                 static_cast<float>((p.y + 0.5) / scale - 0.5));
  }
  if (!found) {
    r.reason = "no " + std::to_string(nx) + "x" + std::to_string(ny) + " inner-corner chessboard (" +
               std::to_string(board.cols) + "x" + std::to_string(board.rows) + " squares) found";
    return r;
  }
  const int w = options.subpix_half_window_px;
  if (w > 0)
    cv::cornerSubPix(gray, raw, cv::Size(w, w), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.001));
  // The four orders of the grid OpenCV may return: (i, j) -> raw index.
  auto at = [&](int order, int i, int j) -> cv::Point2f {
    switch (order) {
      case 0: return raw[static_cast<std::size_t>(j * nx + i)];
      case 1: return raw[static_cast<std::size_t>((ny - 1 - j) * nx + (nx - 1 - i))];
      case 2: return raw[static_cast<std::size_t>(j * nx + (nx - 1 - i))];
      default: return raw[static_cast<std::size_t>((ny - 1 - j) * nx + i)];
    }
  };
  int best = -1;
  double best_contrast = 0;
  for (int order = 0; order < 4; ++order) {
    const cv::Point2f c00 = at(order, 0, 0), c10 = at(order, 1, 0), c01 = at(order, 0, 1);
    const cv::Point2f ex = c10 - c00, ey = c01 - c00;
    // Board z towards the camera: x cross y points away from the camera's z, i.e. negative in (u, v).
    if (ex.x * ey.y - ex.y * ey.x >= 0) continue;
    // The square between corners (0, 0) and (1, 1) is black, the next one along x white: sampled at their
    // centres, which lie inside the found grid (a board cut by the image border or hidden in part still
    // has them).
    const cv::Point2f c11 = at(order, 1, 1), c20 = at(order, 2, 0), c21 = at(order, 2, 1);
    const float radius = 0.2F * std::min(std::hypot(ex.x, ex.y), std::hypot(ey.x, ey.y));
    const double black = mean_around(gray, 0.25F * (c00 + c10 + c01 + c11), radius);
    const double white = mean_around(gray, 0.25F * (c10 + c20 + c11 + c21), radius);
    if (black < 0 || white < 0) continue;
    const double contrast = white - black;
    if (best < 0 || contrast > best_contrast) {
      best = order;
      best_contrast = contrast;
    }
  }
  if (best < 0 || best_contrast <= 0) {
    // The corner squares cannot be told apart (cut off by the image border, or the back of the board):
    // keep OpenCV's order, which still serves intrinsics, and say so.
    best = 0;
    r.reason = "the board's origin could not be identified (the printed face looks away from the camera, or the "
               "squares' colours are not told apart): corner order as found";
  }
  r.corners.reserve(raw.size());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) r.corners.push_back(at(best, i, j));
  r.found = true;
  return r;
}

cv::Mat camera_matrix(const CameraInfo& c) {
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  K.at<double>(0, 0) = c.fx;
  K.at<double>(1, 1) = c.fy;
  K.at<double>(0, 2) = c.cx;
  K.at<double>(1, 2) = c.cy;
  return K;
}

cv::Mat distortion_vector(const CameraInfo& c) {
  cv::Mat D(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) D.at<double>(0, i) = c.distortion[static_cast<std::size_t>(i)];
  return D;
}

Eigen::Isometry3d solve_board_pose(const std::vector<cv::Point2f>& corners, const BoardSpec& board,
                                   const CameraInfo& intrinsics, double& rms_px) {
  const std::vector<cv::Point3f> obj = board_points(board);
  cv::Mat rvec, tvec;
  const cv::Mat K = camera_matrix(intrinsics), D = distortion_vector(intrinsics);
  cv::solvePnP(obj, corners, K, D, rvec, tvec, false, cv::SOLVEPNP_IPPE);
  cv::solvePnPRefineLM(obj, corners, K, D, rvec, tvec);
  std::vector<cv::Point2f> proj;
  cv::projectPoints(obj, rvec, tvec, K, D, proj);
  double sum = 0;
  for (std::size_t k = 0; k < proj.size(); ++k) {
    const cv::Point2f d = proj[k] - corners[k];
    sum += d.x * d.x + d.y * d.y;
  }
  rms_px = proj.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(proj.size()));
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d Re;
  cv::cv2eigen(R, Re);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Re;
  X.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return X;
}

Eigen::Vector2d project(const CameraInfo& c, const Eigen::Vector3d& p) {
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double k1 = c.distortion[0], k2 = c.distortion[1], p1 = c.distortion[2], p2 = c.distortion[3],
               k3 = c.distortion[4];
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  return {c.fx * xd + c.cx, c.fy * yd + c.cy};
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

namespace {

[[noreturn]] void bad(const std::filesystem::path& file, const std::string& what) {
  throw CalibrationInputError(file.string() + ": " + what);
}

CameraInfo from_opencv_storage(const std::filesystem::path& file) {
  cv::FileStorage fs;
  try {
    fs.open(file.string(), cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    bad(file, std::string("not a readable OpenCV calibration file: ") + e.what());
  }
  if (!fs.isOpened()) bad(file, "cannot open the intrinsics file");
  cv::Mat K, D;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> D;
  if (K.empty()) bad(file, "missing camera_matrix");
  if (K.rows != 3 || K.cols != 3) bad(file, "camera_matrix must be 3x3");
  K.convertTo(K, CV_64F);
  CameraInfo c;
  c.fx = K.at<double>(0, 0);
  c.fy = K.at<double>(1, 1);
  c.cx = K.at<double>(0, 2);
  c.cy = K.at<double>(1, 2);
  if (!D.empty()) {
    D.convertTo(D, CV_64F);
    D = D.reshape(1, 1);
    if (D.cols < 4 || D.cols > 5) bad(file, "distortion_coefficients must hold 4 or 5 numbers (k1, k2, p1, p2[, k3])");
    for (int i = 0; i < D.cols; ++i) c.distortion[static_cast<std::size_t>(i)] = D.at<double>(0, i);
  }
  int w = 0, h = 0;
  fs["image_width"] >> w;
  fs["image_height"] >> h;
  c.width = w;
  c.height = h;
  return c;
}

double num(const std::filesystem::path& file, const YAML::Node& n, const std::string& what) {
  if (!n) bad(file, "missing " + what);
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) bad(file, what + " must be finite");
    return v;
  } catch (const YAML::Exception&) {
    throw CalibrationInputError(file.string() + ":" + std::to_string(n.Mark().line + 1) + ":" +
                                std::to_string(n.Mark().column + 1) + ": " + what + " must be a number");
  }
}

}  // namespace

CameraInfo load_intrinsics(const std::filesystem::path& file, const std::string& section) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) bad(file, "cannot open the intrinsics file");
  YAML::Node root;
  bool yaml_ok = true;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception&) {
    yaml_ok = false;  // OpenCV's "%YAML:1.0" header and !!opencv-matrix tags: read it with FileStorage
  }
  CameraInfo c;
  if (!yaml_ok || !root.IsMap() || (root["camera_matrix"] && root["camera_matrix"].IsMap())) {
    c = from_opencv_storage(file);
  } else if (root["camera_matrix"] && root["camera_matrix"].IsSequence()) {
    const YAML::Node K = root["camera_matrix"];
    if (K.size() != 3) bad(file, "camera_matrix must be 3 rows of 3 numbers");
    c.fx = num(file, K[0][0], "camera_matrix[0][0] (fx)");
    c.cx = num(file, K[0][2], "camera_matrix[0][2] (cx)");
    c.fy = num(file, K[1][1], "camera_matrix[1][1] (fy)");
    c.cy = num(file, K[1][2], "camera_matrix[1][2] (cy)");
    const YAML::Node D = root["distortion"];
    if (!D || !D.IsSequence() || D.size() != 5) bad(file, "missing distortion (5 numbers: k1, k2, p1, p2, k3)");
    for (std::size_t i = 0; i < 5; ++i) c.distortion[i] = num(file, D[i], "distortion");
    if (const YAML::Node s = root["image_size"]; s && s.IsSequence() && s.size() == 2) {
      c.width = s[0].as<int>();
      c.height = s[1].as<int>();
    }
  } else if (root[section] && root[section].IsMap()) {
    const YAML::Node s = root[section];
    c.width = static_cast<int>(num(file, s["width"], section + ".width"));
    c.height = static_cast<int>(num(file, s["height"], section + ".height"));
    c.fx = num(file, s["fx"], section + ".fx");
    c.fy = num(file, s["fy"], section + ".fy");
    c.cx = num(file, s["cx"], section + ".cx");
    c.cy = num(file, s["cy"], section + ".cy");
    if (const YAML::Node D = s["distortion"]) {
      if (!D.IsSequence() || D.size() != 5) bad(file, section + ".distortion must hold 5 numbers (k1, k2, p1, p2, k3)");
      for (std::size_t i = 0; i < 5; ++i) c.distortion[i] = num(file, D[i], section + ".distortion");
    }
  } else {
    bad(file, "no intrinsics: expected camera_matrix (an OpenCV or intrinsics_calibrator file) or a '" + section +
                  "' section (a pipekit camera file)");
  }
  if (!(c.fx > 0) || !(c.fy > 0)) bad(file, "the focal lengths must be positive (fx " + std::to_string(c.fx) +
                                                ", fy " + std::to_string(c.fy) + ")");
  c.frame_id = section;
  return c;
}

}  // namespace pipekit::calibration
