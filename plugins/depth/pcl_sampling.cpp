#include "pcl_sampling.hpp"

// The only file of plugin depth that includes PCL (its headers are slow to compile).
#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/euclidean_cluster_comparator.h>
#include <pcl/segmentation/organized_connected_component_segmentation.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Dense>
#include <algorithm>
#include <functional>
#include <cstring>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "pipekit/types/eigen.hpp"
#include "registration.hpp"

namespace pipekit::depth {

namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// The far-rim search over a depth column: from this many rows nearer than the cluster's farthest
/// top-face pixel to this many beyond it; a column with more pixels on the wrong side of its best step
/// does not count.
constexpr int kRimInsideRows = 3;
constexpr int kRimWalkRows = 8;
constexpr int kRimMaxWrong = 2;

/// A depth point of one box: p_C [m] and its place in the box's organised grid.
struct BoxPoint {
  Eigen::Vector3f p;
  int gx = 0;
  int gy = 0;
};

/// The table plane in the colour camera's frame: height(p) = n . p + d, n pointing up (towards the
/// camera); e1, e2 span the plane (the base's x and y for the calibrated table).
struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX();
  Eigen::Vector3d e2 = Eigen::Vector3d::UnitY();
};

/// The q-quantile (0 ... 1) of v, by selection (v is reordered).
float quantile(std::vector<float>& v, double q) {
  if (v.empty()) return kNaNf;
  const auto k = static_cast<std::ptrdiff_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

std::string box_text(const BoxPx& b) {
  std::ostringstream os;
  os << "[" << b.x1 << ", " << b.y1 << ", " << b.x2 << ", " << b.y2 << "]";
  return os.str();
}

/// The undistorted normalised ray of colour pixel (u, v): Brown-Conrady inverted by fixed-point iteration.
void undistort(const CameraInfo& c, double u, double v, double& x, double& y) {
  const double xd = (u - c.cx) / c.fx, yd = (v - c.cy) / c.fy;
  const auto& k = c.distortion;  // k1, k2, p1, p2, k3
  x = xd;
  y = yd;
  if (k[0] == 0 && k[1] == 0 && k[2] == 0 && k[3] == 0 && k[4] == 0) return;
  for (int it = 0; it < 20; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
    x = (xd - (2 * k[2] * x * y + k[3] * (r2 + 2 * x * x))) / radial;
    y = (yd - (k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y)) / radial;
  }
}

inline double norm2(double x, double y) { return std::sqrt(x * x + y * y); }

bool box_inside(const BoxPx& b, int width, int height) {
  return std::isfinite(b.x1) && std::isfinite(b.y1) && std::isfinite(b.x2) && std::isfinite(b.y2) && b.x1 >= 0 &&
         b.y1 >= 0 && b.x2 <= static_cast<float>(width) && b.y2 <= static_cast<float>(height) && b.x2 > b.x1 &&
         b.y2 > b.y1;
}

}  // namespace

struct PclSampling::Impl {
  DepthRegistration registration;
  ProjectedDepth projected;
  // Colour rays (undistorted x/z, y/z) for registered depth, built once per colour camera.
  CameraInfo ray_camera;
  bool have_rays = false;
  std::vector<float> ray_x, ray_y;
  std::vector<std::vector<BoxPoint>> points;
  std::vector<std::vector<Eigen::Vector3f>> rings;

  void colour_rays(const CameraInfo& c) {
    if (have_rays && ray_camera.width == c.width && ray_camera.height == c.height && ray_camera.fx == c.fx &&
        ray_camera.fy == c.fy && ray_camera.cx == c.cx && ray_camera.cy == c.cy &&
        ray_camera.distortion == c.distortion)
      return;
    const std::size_t n = static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height);
    ray_x.resize(n);
    ray_y.resize(n);
    for (int y = 0; y < c.height; ++y)
      for (int x = 0; x < c.width; ++x) {
        double rx = 0, ry = 0;
        undistort(c, x, y, rx, ry);
        const std::size_t i = static_cast<std::size_t>(y) * c.width + x;
        ray_x[i] = static_cast<float>(rx);
        ray_y[i] = static_cast<float>(ry);
      }
    ray_camera = c;
    have_rays = true;
  }
};

PclSampling::PclSampling() : impl_(std::make_unique<Impl>()) {}
PclSampling::~PclSampling() = default;

ObjectSamples PclSampling::sample(const Detections& dets, const Image& depth, const RgbdCameraInfo& info,
                                  const PclSamplingOptions& opt, std::vector<SampleDetail>* details) {
  if (std::string e = check_cameras(info); !e.empty()) throw std::invalid_argument(e);
  const CameraInfo& cam = info.color;
  if (depth.empty()) throw std::invalid_argument("depth image is empty");
  if (depth.format != PixelFormat::kGray16)
    throw std::invalid_argument(std::string("depth image is ") + pixel_format_name(depth.format) + ", expected gray16");
  const bool raw = depth.width == info.depth.width && depth.height == info.depth.height;
  const bool registered = depth.width == cam.width && depth.height == cam.height;
  if (!raw && !registered) {
    std::ostringstream os;
    os << "depth image is " << depth.width << "x" << depth.height << ": neither the depth camera's "
       << info.depth.width << "x" << info.depth.height << " (raw depth) nor the colour camera's " << cam.width << "x"
       << cam.height << " (depth registered to colour)";
    throw std::invalid_argument(os.str());
  }
  if (raw) {
    if (std::string e = check_depth_image(depth, info.depth); !e.empty()) throw std::invalid_argument(e);
  } else if (depth.stride < static_cast<std::size_t>(depth.width) * 2 || depth.stride % 2 != 0) {
    throw std::invalid_argument("depth image has a stride of " + std::to_string(depth.stride) + " bytes for " +
                                std::to_string(depth.width) + " gray16 pixels");
  }
  if (dets.image_width != 0 && (dets.image_width != cam.width || dets.image_height != cam.height))
    throw std::invalid_argument("the detections are for a " + std::to_string(dets.image_width) + "x" +
                                std::to_string(dets.image_height) + " image, the colour camera is " +
                                std::to_string(cam.width) + "x" + std::to_string(cam.height));

  const std::size_t nb = dets.items.size();
  ObjectSamples out;
  out.frame_id = cam.frame_id.empty() ? "color" : cam.frame_id;
  out.items.resize(nb);
  if (details) details->assign(nb, SampleDetail{});
  std::vector<char> usable(nb, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    ObjectSample& s = out.items[b];
    s.detection = dets.items[b];
    s.p_C = {kNaN, kNaN, kNaN};
    if (!box_inside(s.detection.box, cam.width, cam.height)) {
      s.quality = SampleQuality::kOutsideImage;
      s.reason = "the box " + box_text(s.detection.box) + " is not inside the " + std::to_string(cam.width) + "x" +
                 std::to_string(cam.height) + " image";
    } else {
      usable[b] = 1;
    }
  }

  // Rings around the boxes (RANSAC table): the box grown by ring_px on every side, less the box.
  const bool ransac = opt.table == TableSource::kRansac;
  const bool want_rings = ransac || opt.range_correction;
  const float ring = want_rings ? static_cast<float>(opt.ring_px) : 0.0F;

  // 1. The points of every box (and of the rings). Box coordinates: pixel i spans [i, i + 1), the
  // camera model puts its centre at i: a point at colour position u is in the box when x1 <= u + 0.5 < x2.
  // Per box: its points and the points of the ring around it (buffers kept between frames).
  std::vector<std::vector<BoxPoint>>& points = impl_->points;
  std::vector<std::vector<Eigen::Vector3f>>& rings = impl_->rings;
  if (points.size() < nb) points.resize(nb);
  if (rings.size() < nb) rings.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    points[b].clear();
    rings[b].clear();
  }
  std::vector<Eigen::Vector3f> ring_points;  // all boxes' rings (RANSAC)
  Eigen::Vector3f ray_origin = Eigen::Vector3f::Zero();  // of the depth rays, in the colour frame [m]
  // Raw depth: the depth pixel at each box's organised grid's origin.
  std::vector<int> origin_x(nb, 0), origin_y(nb, 0);
  auto in_box = [](const BoxPx& bx, float u, float v, float grow) {
    const float x = u + 0.5F, y = v + 0.5F;
    return x >= bx.x1 - grow && x < bx.x2 + grow && y >= bx.y1 - grow && y < bx.y2 + grow;
  };
  if (raw) {
    Impl& m = *impl_;
    m.registration.set_cameras(info);
    RegistrationOptions ro;
    ro.min_depth_mm = opt.min_depth_mm;
    ro.max_depth_mm = opt.max_depth_mm;
    // The depth pixels that can reach the (grown) boxes: the union of the boxes' outlines, back-
    // projected at the nearest and farthest depth and projected into the depth camera.
    int wx0 = info.depth.width, wy0 = info.depth.height, wx1 = 0, wy1 = 0;
    {
      const Eigen::Isometry3d X_DC = to_eigen(info.X_CD).inverse();
      const CameraInfo& dc = info.depth;
      auto reach = [&](double u, double v) {
        double rx = 0, ry = 0;
        undistort(cam, u, v, rx, ry);
        for (double z_mm : {opt.min_depth_mm, 0.5 * (opt.min_depth_mm + opt.max_depth_mm), opt.max_depth_mm}) {
          const Eigen::Vector3d p_D = X_DC * (Eigen::Vector3d(rx, ry, 1.0) * (z_mm * 1e-3));
          if (!(p_D.z() > 1e-6)) continue;
          const double a = p_D.x() / p_D.z(), bq = p_D.y() / p_D.z();
          const auto& k = dc.distortion;
          const double r2 = a * a + bq * bq;
          const double radial = 1 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
          const double ad = a * radial + 2 * k[2] * a * bq + k[3] * (r2 + 2 * a * a);
          const double bd = bq * radial + k[2] * (r2 + 2 * bq * bq) + 2 * k[3] * a * bq;
          const double du = dc.fx * ad + dc.cx, dv = dc.fy * bd + dc.cy;
          if (!std::isfinite(du) || !std::isfinite(dv)) continue;
          wx0 = std::min(wx0, static_cast<int>(std::floor(du)) - 4);
          wx1 = std::max(wx1, static_cast<int>(std::ceil(du)) + 5);
          wy0 = std::min(wy0, static_cast<int>(std::floor(dv)) - 4);
          wy1 = std::max(wy1, static_cast<int>(std::ceil(dv)) + 5);
        }
      };
      for (std::size_t b = 0; b < nb; ++b) {
        if (!usable[b]) continue;
        const BoxPx& bx = dets.items[b].box;
        const double u0 = std::max(0.0, static_cast<double>(bx.x1 - ring)) - 0.5;
        const double u1 = std::min(static_cast<double>(cam.width), static_cast<double>(bx.x2 + ring)) - 0.5;
        const double v0 = std::max(0.0, static_cast<double>(bx.y1 - ring)) - 0.5;
        const double v1 = std::min(static_cast<double>(cam.height), static_cast<double>(bx.y2 + ring)) - 0.5;
        for (int k = 0; k <= 4; ++k) {
          const double f = k / 4.0;
          reach(u0 + f * (u1 - u0), v0);
          reach(u0 + f * (u1 - u0), v1);
          reach(u0, v0 + f * (v1 - v0));
          reach(u1, v0 + f * (v1 - v0));
        }
      }
      wx0 = std::clamp(wx0, 0, info.depth.width);
      wx1 = std::clamp(wx1, wx0, info.depth.width);
      wy0 = std::clamp(wy0, 0, info.depth.height);
      wy1 = std::clamp(wy1, wy0, info.depth.height);
    }
    // Only pixels inside the window are ever read: the loop below visits the window alone, and the rim
    // search looks at most 3 rows beyond a box's own points, which lie at least the ring and the
    // margin (over 4 depth pixels) inside it. Outside the window the buffers keep older frames' points.
    const std::size_t npx = static_cast<std::size_t>(info.depth.width) * static_cast<std::size_t>(info.depth.height);
    if (m.projected.z_mm.size() != npx) m.projected.z_mm.assign(npx, 0.0F);
    m.registration.project(depth, ro, m.projected, wx0, wy0, wx1, wy1);
    float ox = 0, oy = 0, oz = 0;
    m.registration.depth_origin_mm(ox, oy, oz);
    ray_origin = Eigen::Vector3f(ox, oy, oz) * 1e-3F;
    // A coarse grid over the colour image listing the boxes (grown by the ring) that reach each cell.
    constexpr int kCell = 16;
    const int gw = (cam.width + kCell - 1) / kCell;
    const int gh = (cam.height + kCell - 1) / kCell;
    std::vector<std::uint32_t> start(static_cast<std::size_t>(gw) * gh + 1, 0);
    auto cells = [&](const BoxPx& bx, auto&& f) {
      const int cx0 = std::clamp(static_cast<int>(std::floor((bx.x1 - ring) / kCell)), 0, gw - 1);
      const int cx1 = std::clamp(static_cast<int>(std::floor((bx.x2 + ring) / kCell)), 0, gw - 1);
      const int cy0 = std::clamp(static_cast<int>(std::floor((bx.y1 - ring) / kCell)), 0, gh - 1);
      const int cy1 = std::clamp(static_cast<int>(std::floor((bx.y2 + ring) / kCell)), 0, gh - 1);
      for (int cy = cy0; cy <= cy1; ++cy)
        for (int cx = cx0; cx <= cx1; ++cx) f(static_cast<std::size_t>(cy) * gw + cx);
    };
    for (std::size_t b = 0; b < nb; ++b)
      if (usable[b]) cells(dets.items[b].box, [&](std::size_t c) { ++start[c + 1]; });
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    std::vector<std::uint32_t> list(start.back());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t b = 0; b < nb; ++b)
      if (usable[b]) cells(dets.items[b].box, [&](std::size_t c) { list[fill[c]++] = static_cast<std::uint32_t>(b); });
    const ProjectedDepth& P = m.projected;
    // Each box's organised grid is the depth-pixel rectangle of its points.
    std::vector<int> min_x(nb, std::numeric_limits<int>::max()), min_y(nb, std::numeric_limits<int>::max());
    for (int y = wy0; y < wy1; ++y) {
      const std::size_t base = static_cast<std::size_t>(y) * P.width;
      for (int x = wx0; x < wx1; ++x) {
        const std::size_t i = base + x;
        const float z = P.z_mm[i];
        if (!(z > 0.0F)) continue;
        const float u = P.u_px[i], v = P.v_px[i];
        const int cx = std::clamp(static_cast<int>((u + 0.5F) / kCell), 0, gw - 1);
        const int cy = std::clamp(static_cast<int>((v + 0.5F) / kCell), 0, gh - 1);
        const std::size_t c = static_cast<std::size_t>(cy) * gw + cx;
        for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
          const std::uint32_t b = list[k];
          const BoxPx& bx = dets.items[b].box;
          const Eigen::Vector3f p(P.x_mm[i] * 1e-3F, P.y_mm[i] * 1e-3F, z * 1e-3F);
          if (in_box(bx, u, v, 0.0F)) {
            points[b].push_back({p, x, y});
            min_x[b] = std::min(min_x[b], x);
            min_y[b] = std::min(min_y[b], y);
          } else if (want_rings && in_box(bx, u, v, ring)) {
            rings[b].push_back(p);
          }
        }
      }
    }
    for (std::size_t b = 0; b < nb; ++b) {
      origin_x[b] = min_x[b];
      origin_y[b] = min_y[b];
    }
    for (std::size_t b = 0; b < nb; ++b)
      for (BoxPoint& q : points[b]) {
        q.gx -= min_x[b];
        q.gy -= min_y[b];
      }
  } else {
    Impl& m = *impl_;
    m.colour_rays(cam);
    const int step = std::max(1, opt.registered_step_px);
    const double unit_m = info.depth_unit_m;
    const double lo = opt.min_depth_mm * 1e-3, hi = opt.max_depth_mm * 1e-3;
    auto point_at = [&](int x, int y, Eigen::Vector3f& p) {
      std::uint16_t d = 0;
      std::memcpy(&d, depth.row(y) + 2 * static_cast<std::size_t>(x), 2);
      const double z = d * unit_m;
      if (d == 0 || z < lo || z > hi) return false;
      const std::size_t i = static_cast<std::size_t>(y) * cam.width + x;
      p = Eigen::Vector3f(m.ray_x[i], m.ray_y[i], 1.0F) * static_cast<float>(z);
      return p.allFinite();
    };
    for (std::size_t b = 0; b < nb; ++b) {
      if (!usable[b]) continue;
      const BoxPx& bx = dets.items[b].box;
      // Pixel x is in the box when x1 <= x + 0.5 < x2.
      const int x0 = static_cast<int>(std::ceil(bx.x1 - 0.5F)), x1 = static_cast<int>(std::ceil(bx.x2 - 0.5F));
      const int y0 = static_cast<int>(std::ceil(bx.y1 - 0.5F)), y1 = static_cast<int>(std::ceil(bx.y2 - 0.5F));
      Eigen::Vector3f p;
      for (int y = y0; y < y1; y += step)
        for (int x = x0; x < x1; x += step)
          if (point_at(x, y, p)) points[b].push_back({p, (x - x0) / step, (y - y0) / step});
      if (want_rings) {
        const int rx0 = std::max(0, x0 - opt.ring_px), rx1 = std::min(cam.width, x1 + opt.ring_px);
        const int ry0 = std::max(0, y0 - opt.ring_px), ry1 = std::min(cam.height, y1 + opt.ring_px);
        for (int y = ry0; y < ry1; y += 2 * step)
          for (int x = rx0; x < rx1; x += 2 * step)
            if ((x < x0 || x >= x1 || y < y0 || y >= y1) && point_at(x, y, p)) rings[b].push_back(p);
      }
    }
  }

  if (ransac)
    for (const auto& r : rings) ring_points.insert(ring_points.end(), r.begin(), r.end());

  // 2. The table plane in the colour frame.
  Plane plane;
  bool have_plane = true;
  std::string no_plane_reason;
  if (!ransac) {
    const Eigen::Isometry3d X_CB = opt.X_BC.inverse();
    const Eigen::Matrix3d R_CB = X_CB.linear();
    plane.n = R_CB.col(2);
    plane.e1 = R_CB.col(0);
    plane.e2 = R_CB.col(1);
    plane.d = -plane.n.dot(X_CB * Eigen::Vector3d(0, 0, opt.table_z_m));
  } else if (static_cast<int>(ring_points.size()) < opt.min_table_points) {
    have_plane = false;
    no_plane_reason = "only " + std::to_string(ring_points.size()) + " depth points around the boxes to fit the table to (" +
                      std::to_string(opt.min_table_points) + " needed)";
  } else {
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    // At most ~1500 points: plenty for a plane, and RANSAC's cost is linear in them.
    const std::size_t stride = std::max<std::size_t>(1, ring_points.size() / 1500);
    cloud->reserve(ring_points.size() / stride + 1);
    for (std::size_t i = 0; i < ring_points.size(); i += stride)
      cloud->push_back(pcl::PointXYZ(ring_points[i].x(), ring_points[i].y(), ring_points[i].z()));
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(opt.ransac_threshold_mm * 1e-3);
    seg.setMaxIterations(opt.ransac_iterations);
    seg.setOptimizeCoefficients(true);
    seg.setInputCloud(cloud);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coeff;
    seg.segment(inliers, coeff);
    if (coeff.values.size() != 4 || static_cast<int>(inliers.indices.size()) < opt.min_table_points) {
      have_plane = false;
      no_plane_reason = "no table plane found in the " + std::to_string(cloud->size()) + " depth points around the boxes";
    } else {
      Eigen::Vector3d n(coeff.values[0], coeff.values[1], coeff.values[2]);
      double d = coeff.values[3];
      const double norm = n.norm();
      n /= norm;
      d /= norm;
      if (d < 0) {  // the camera (the origin) is above the table: height(0) = d > 0
        n = -n;
        d = -d;
      }
      plane.n = n;
      plane.d = d;
      // In-plane axes: the camera's x projected onto the plane, and n x e1.
      Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - n * n.x();
      if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitY() - n * n.y();
      plane.e1 = e1.normalized();
      plane.e2 = n.cross(plane.e1);
    }
  }

  // 3. Per box: table removed, the object's cluster, its axis and top.
  const Eigen::Vector3f n = plane.n.cast<float>();
  const float d = static_cast<float>(plane.d);
  const float margin = static_cast<float>(opt.table_margin_mm * 1e-3);
  std::vector<float> scratch, ha, hb;
  for (std::size_t b = 0; b < nb; ++b) {
    if (!usable[b]) continue;
    ObjectSample& s = out.items[b];
    std::vector<BoxPoint>& pts = points[b];
    SampleDetail det;
    det.box_points = static_cast<int>(pts.size());
    s.points = 0;
    if (pts.empty()) {
      s.quality = SampleQuality::kNoDepth;
      s.reason = "no valid depth in the box";
      if (details) (*details)[b] = det;
      continue;
    }
    if (!have_plane) {
      s.quality = SampleQuality::kNoDepth;
      s.reason = no_plane_reason;
      if (details) (*details)[b] = det;
      continue;
    }
    // The range offset, from the table points around the box against the calibrated table: a point read e too
    // far along its ray r lies e (n . r) above the table (n . r < 0: below it).
    float offset = 0.0F;
    scratch.clear();
    // The ring around the box, not the box: the object's foot, within the margin too, would read as
    // table that is too high.
    for (const Eigen::Vector3f& p : rings[b]) {
      const float h = n.dot(p) + d;
      if (std::fabs(h) < margin) {
        const Eigen::Vector3f r = (p - ray_origin).normalized();
        const float nr = n.dot(r);
        if (nr < -0.05F) scratch.push_back(h / nr);
      }
    }
    det.table_points = static_cast<int>(scratch.size());
    if (!ransac && opt.range_correction && static_cast<int>(scratch.size()) >= opt.min_table_points)
      offset = quantile(scratch, 0.5);
    det.range_offset_mm = offset * 1e3;
    if (offset != 0.0F)
      for (BoxPoint& q : pts) q.p -= offset * (q.p - ray_origin).normalized();

    // The organised cloud of the box (its depth-pixel grid); the table and anything below it are NaN.
    int gw = 0, gh = 0;
    for (const BoxPoint& q : pts) {
      gw = std::max(gw, q.gx + 1);
      gh = std::max(gh, q.gy + 1);
    }
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(static_cast<std::uint32_t>(gw),
                                                                 static_cast<std::uint32_t>(gh),
                                                                 pcl::PointXYZ(kNaNf, kNaNf, kNaNf));
    cloud->is_dense = false;
    int above = 0;
    for (const BoxPoint& q : pts) {
      if (n.dot(q.p) + d < margin) continue;
      (*cloud)(static_cast<std::uint32_t>(q.gx), static_cast<std::uint32_t>(q.gy)) =
          pcl::PointXYZ(q.p.x(), q.p.y(), q.p.z());
      ++above;
    }
    if (above == 0) {
      s.quality = SampleQuality::kNoDepth;
      s.reason = "all " + std::to_string(pts.size()) + " depth points in the box lie on the table";
      if (details) (*details)[b] = det;
      continue;
    }
    auto comparator = std::make_shared<pcl::EuclideanClusterComparator<pcl::PointXYZ, pcl::Label>>();
    comparator->setInputCloud(cloud);
    comparator->setDistanceThreshold(static_cast<float>(opt.cluster_tolerance_mm * 1e-3), false);
    pcl::OrganizedConnectedComponentSegmentation<pcl::PointXYZ, pcl::Label> segmentation(comparator);
    segmentation.setInputCloud(cloud);
    pcl::PointCloud<pcl::Label> labels;
    std::vector<pcl::PointIndices> clusters;
    segmentation.segment(labels, clusters);
    // The largest cluster is the object: the box is the object's tight box; flying pixels, the table's
    // edge and a neighbour's corner make smaller ones.
    const pcl::PointIndices* best = nullptr;
    for (const pcl::PointIndices& c : clusters)
      if (!best || c.indices.size() > best->indices.size()) best = &c;
    const int cluster_points = best ? static_cast<int>(best->indices.size()) : 0;
    s.points = cluster_points;
    if (cluster_points < opt.min_cluster_points) {
      s.quality = SampleQuality::kNoDepth;
      s.reason = "the object's cluster has " + std::to_string(cluster_points) + " points, fewer than " +
                 std::to_string(opt.min_cluster_points) + " (" + std::to_string(pts.size()) +
                 " depth points in the box, " + std::to_string(pts.size() - static_cast<std::size_t>(above)) +
                 " on the table)";
      if (details) (*details)[b] = det;
      continue;
    }
    // Top: a mode search from the highest points down. Start at the k-th highest height (a few noisy
    // readings lie above the top; flying pixels never do, they lie between the object and what is
    // behind it), then move to the median of the heights within +-top_band/2 until it settles: the top
    // face's readings spread symmetrically about the top, the side below it thins out.
    const auto& members = best->indices;
    std::vector<float> heights(members.size());
    for (std::size_t k = 0; k < members.size(); ++k)
      heights[k] = n.dot((*cloud)[static_cast<std::size_t>(members[k])].getVector3fMap()) + d;
    scratch = heights;
    const std::size_t kth = std::min<std::size_t>(scratch.size() - 1, 3);
    std::nth_element(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(kth), scratch.end(), std::greater<>());
    float top = scratch[kth];
    const float band = static_cast<float>(opt.top_band_mm * 1e-3);
    for (int it = 0; it < 6; ++it) {
      scratch.clear();
      for (float h : heights)
        if (std::fabs(h - top) <= 0.5F * band) scratch.push_back(h);
      if (scratch.empty()) break;
      const float next = quantile(scratch, 0.5);
      if (std::fabs(next - top) < 1e-5F) break;
      top = next;
    }
    // Axis, in the table plane's axes along the view (e_v: away from the camera) and across it (e_l).
    std::vector<int> top_face;  // cluster members within top_band of the top
    Eigen::Vector3f mean_top = Eigen::Vector3f::Zero();
    for (std::size_t k = 0; k < members.size(); ++k)
      if (heights[k] >= top - band) {
        top_face.push_back(static_cast<int>(k));
        mean_top += (*cloud)[static_cast<std::size_t>(members[k])].getVector3fMap();
      }
    det.top_points = static_cast<int>(top_face.size());
    mean_top /= static_cast<float>(std::max<std::size_t>(1, top_face.size()));
    Eigen::Vector3f e_v = mean_top - ray_origin;
    e_v -= n * n.dot(e_v);
    if (e_v.norm() < 1e-6F) e_v = plane.e1.cast<float>();
    e_v.normalize();
    const Eigen::Vector3f e_l = n.cross(e_v);
    // Across the view: the midpoint of the top face's extent (its two sides are seen alike).
    hb.clear();
    for (int k : top_face) hb.push_back(e_l.dot((*cloud)[static_cast<std::size_t>(members[static_cast<std::size_t>(k)])].getVector3fMap()));
    const double q = opt.extent_percentile;
    std::vector<float> tmp = hb;
    double l_mid = 0.5 * (static_cast<double>(quantile(tmp, q)) + quantile(hb, 1.0 - q));
    // Along the view, per depth column: the near rim is where the side meets the top (the side's points
    // just below the top, exact in x and y on a vertical side), the far rim where the column steps from
    // the top to the background (below), at the top's height. The column's chord midpoint is the axis
    // for a round top; their trimmed mean for any centrally symmetric one.
    double v_mid = kNaN;
    std::vector<Eigen::Vector2d> far_rim;  // (along e_v, along e_l) of each column's far rim
    ha.clear();
    hb.clear();
    if (raw) {
      const ProjectedDepth& P = impl_->projected;
      struct Column {
        int far_gy = std::numeric_limits<int>::max();
        float near_top = -std::numeric_limits<float>::infinity();
        std::vector<float> side;
      };
      std::vector<Column> columns(static_cast<std::size_t>(gw));
      for (int k : top_face) {
        const auto i = static_cast<std::size_t>(members[static_cast<std::size_t>(k)]);
        const int gx = static_cast<int>(i % static_cast<std::size_t>(gw)), gy = static_cast<int>(i / static_cast<std::size_t>(gw));
        Column& c = columns[static_cast<std::size_t>(gx)];
        const float along = -e_v.dot((*cloud)[i].getVector3fMap());  // larger: nearer the camera
        c.far_gy = std::min(c.far_gy, gy);
        c.side.push_back(along);
        c.near_top = std::max(c.near_top, along);
      }
      const float background = top - std::max(3.0F * band, 0.02F);
      // The ray of a (fractional) depth pixel, in the colour frame from ray_origin.
      const Eigen::Matrix3f R_CD = to_eigen(info.X_CD).linear().cast<float>();
      auto depth_ray = [&](double u, double v) {
        double rx = 0, ry = 0;
        undistort(info.depth, u, v, rx, ry);
        return Eigen::Vector3f((R_CD * Eigen::Vector3f(static_cast<float>(rx), static_cast<float>(ry), 1.0F)).normalized());
      };
      std::vector<signed char> rim_label;
      for (int gx = 0; gx < gw; ++gx) {
        Column& c = columns[static_cast<std::size_t>(gx)];
        if (c.far_gy == std::numeric_limits<int>::max()) continue;
        const int x = gx + origin_x[b];
        const int y_top = c.far_gy + origin_y[b];
        // The far rim, from the column's pixels around and beyond the cluster's farthest top pixel:
        // each sees the top (within band of it), the background, or neither (a flying pixel between
        // the two, or a missing return). Missing returns at grazing incidence leave holes in a far top
        // face, which cut the rows beyond them (9 ... 17 mm apart there) off from the cluster, and the
        // lateral noise of the depth edge puts a top pixel beyond a background one now and then: the
        // rim is where a step from top to background fits the column best (the fewest pixels on the
        // wrong side; the middle of equally good places), on the top's plane.
        const int y_near = std::min(P.height - 1, y_top + kRimInsideRows);
        const int y_far = std::max(0, y_top - kRimWalkRows);
        int tops = 0, backs = 0;
        rim_label.assign(static_cast<std::size_t>(y_near - y_far + 1), 0);
        for (int y = y_far; y <= y_near; ++y) {
          const std::size_t i = static_cast<std::size_t>(y) * P.width + x;
          if (!(P.z_mm[i] > 0.0F)) continue;
          Eigen::Vector3f p(P.x_mm[i] * 1e-3F, P.y_mm[i] * 1e-3F, P.z_mm[i] * 1e-3F);
          p -= offset * (p - ray_origin).normalized();
          const float h = n.dot(p) + d;
          signed char& l = rim_label[static_cast<std::size_t>(y - y_far)];
          if (h < background) {
            l = -1;
            ++backs;
          } else if (std::fabs(h - top) <= band) {
            l = 1;
            ++tops;
          }
        }
        if (tops == 0 || backs == 0) continue;
        // A step between rows s (nearer, the top) and s - 1 (beyond, the background) has
        // cost(s) = the background pixels at rows >= s + the top pixels at rows < s. At s = y_far every
        // background pixel is on the wrong side; each step on moves row s - 1 beyond it.
        int cost = backs;
        int best = std::numeric_limits<int>::max(), s_lo = 0, s_hi = 0;
        for (int s_row = y_far + 1; s_row <= y_near; ++s_row) {
          const signed char l = rim_label[static_cast<std::size_t>(s_row - 1 - y_far)];
          cost += (l > 0 ? 1 : 0) - (l < 0 ? 1 : 0);
          if (cost < best) {
            best = cost;
            s_lo = s_hi = s_row;
          } else if (cost == best) {
            s_hi = s_row;
          }
        }
        if (best > kRimMaxWrong) continue;  // too ragged to tell
        const double rim_row = 0.5 * (s_lo + s_hi) - 0.5;  // between pixel rows s and s - 1
        const Eigen::Vector3f dir = depth_ray(static_cast<double>(x), rim_row);
        const float t = (top - d - n.dot(ray_origin)) / n.dot(dir);
        if (!(t > 0.0F)) continue;
        const Eigen::Vector3f rim = ray_origin + t * dir;
        const float far = -e_v.dot(rim);
        far_rim.emplace_back(e_v.dot(rim), e_l.dot(rim));
        // The near rim: the median of the column's top-band points within top_band of its nearest
        // (the side's points just below the rim and the rim's own; the nearest alone is biased by noise).
        std::vector<float>& near_pts = c.side;
        near_pts.erase(std::remove_if(near_pts.begin(), near_pts.end(), [&](float a) { return a < c.near_top - band; }),
                       near_pts.end());
        const float near = quantile(near_pts, 0.5);
        ha.push_back(near);
        hb.push_back(far);
      }
      // The top's extent along the view: from its nearest to its farthest rim (robustly: a column whose
      // farthest top pixel is missing ends short). Its midpoint is the centre of any centrally
      // symmetric top (a box's corners, a disc's ends).
      if (static_cast<int>(ha.size()) >= 3) {
        const double q_rim = opt.rim_quantile;
        v_mid = -0.5 * (static_cast<double>(quantile(ha, 1.0 - q_rim)) + quantile(hb, q_rim));
      }
    }
    // A round object (cans, bottles, cups: stacks of frusta on one axis): every horizontal slice of its
    // side is a circle about the axis. A least-squares fit of circles with one common centre and a
    // radius per slice, to the side's points (the top face excluded), outliers (flying pixels at the
    // limbs) removed in rounds. Used when it fits: radii plausible, residuals well below a line's.
    // Not tried for the labels known to be boxes (box_labels).
    const bool known_box =
        std::find(opt.box_labels.begin(), opt.box_labels.end(), dets.items[b].label) != opt.box_labels.end();
    if (!known_box) {
      struct SidePoint {
        double v, l;
        int slice;
      };
      std::vector<SidePoint> side;
      const double slice_m = opt.slice_mm * 1e-3;
      double v0 = 0, l0 = 0;
      for (std::size_t k = 0; k < members.size(); ++k) {
        const float h = heights[k];
        if (h >= top - 0.5F * band) continue;
        const Eigen::Vector3f p = (*cloud)[static_cast<std::size_t>(members[k])].getVector3fMap();
        side.push_back({e_v.dot(p), e_l.dot(p), static_cast<int>(h / slice_m)});
        v0 += side.back().v;
        l0 += side.back().l;
      }
      if (side.size() >= 30) {
        v0 /= static_cast<double>(side.size());
        l0 /= static_cast<double>(side.size());
        std::vector<char> keep(side.size(), 1);
        double cv = 0, cl = 0, rms = 0, r_med = 0;
        bool ok = false;
        for (int round = 0; round < 3; ++round) {
          // Slices with enough points get an unknown each.
          std::vector<int> count(512, 0), index(512, -1);
          for (std::size_t k = 0; k < side.size(); ++k)
            if (keep[k] && side[k].slice >= 0 && side[k].slice < 512) ++count[static_cast<std::size_t>(side[k].slice)];
          int slices = 0;
          for (int sl = 0; sl < 512; ++sl)
            if (count[static_cast<std::size_t>(sl)] >= 6) index[static_cast<std::size_t>(sl)] = slices++;
          if (slices < 2) break;
          const int unknowns = 2 + slices;
          Eigen::MatrixXd AtA = Eigen::MatrixXd::Zero(unknowns, unknowns);
          Eigen::VectorXd Atb = Eigen::VectorXd::Zero(unknowns);
          int used = 0;
          for (std::size_t k = 0; k < side.size(); ++k) {
            if (!keep[k] || side[k].slice < 0 || side[k].slice >= 512) continue;
            const int j = index[static_cast<std::size_t>(side[k].slice)];
            if (j < 0) continue;
            const double x = side[k].v - v0, y = side[k].l - l0;
            // x^2 + y^2 = 2 cv x + 2 cl y + c_j
            const double row[3] = {2 * x, 2 * y, 1.0};
            const int col[3] = {0, 1, 2 + j};
            const double rhs = x * x + y * y;
            for (int r = 0; r < 3; ++r) {
              for (int c2 = 0; c2 < 3; ++c2) AtA(col[r], col[c2]) += row[r] * row[c2];
              Atb(col[r]) += row[r] * rhs;
            }
            ++used;
          }
          if (used < 30) break;
          const Eigen::VectorXd sol = AtA.ldlt().solve(Atb);
          if (!sol.allFinite()) break;
          cv = sol(0);
          cl = sol(1);
          std::vector<double> radius(static_cast<std::size_t>(slices));
          bool radii_ok = true;
          for (int j = 0; j < slices; ++j) {
            const double r2 = sol(2 + j) + cv * cv + cl * cl;
            radii_ok = radii_ok && r2 > 0;
            radius[static_cast<std::size_t>(j)] = std::sqrt(std::max(r2, 0.0));
          }
          if (!radii_ok) break;
          std::vector<double> res;
          double ss = 0;
          for (std::size_t k = 0; k < side.size(); ++k) {
            if (!keep[k] || side[k].slice < 0 || side[k].slice >= 512) continue;
            const int j = index[static_cast<std::size_t>(side[k].slice)];
            if (j < 0) continue;
            const double e = norm2(side[k].v - v0 - cv, side[k].l - l0 - cl) - radius[static_cast<std::size_t>(j)];
            ss += e * e;
            res.push_back(std::fabs(e));
          }
          rms = std::sqrt(ss / static_cast<double>(res.size()));
          std::vector<double> rs = radius;
          std::nth_element(rs.begin(), rs.begin() + static_cast<std::ptrdiff_t>(rs.size() / 2), rs.end());
          r_med = rs[rs.size() / 2];
          ok = true;
          // Next round without the points beyond 2.5 rms (at least 2 mm).
          const double cut = std::max(2.5 * rms, 0.002);
          for (std::size_t k = 0; k < side.size(); ++k) {
            if (!keep[k] || side[k].slice < 0 || side[k].slice >= 512) continue;
            const int j = index[static_cast<std::size_t>(side[k].slice)];
            if (j < 0) continue;
            const double e = norm2(side[k].v - v0 - cv, side[k].l - l0 - cl) - radius[static_cast<std::size_t>(j)];
            if (std::fabs(e) > cut) keep[k] = 0;
          }
        }
        // Geometric refinement (the algebraic fit pulls a partial arc's centre towards the arc): Gauss-
        // Newton on the distances to the circles, the kept points and the slices of the last round.
        if (ok) {
          std::vector<int> count(512, 0), index(512, -1);
          for (std::size_t k = 0; k < side.size(); ++k)
            if (keep[k] && side[k].slice >= 0 && side[k].slice < 512) ++count[static_cast<std::size_t>(side[k].slice)];
          int slices = 0;
          for (int sl = 0; sl < 512; ++sl)
            if (count[static_cast<std::size_t>(sl)] >= 6) index[static_cast<std::size_t>(sl)] = slices++;
          Eigen::VectorXd x(2 + slices);
          x(0) = cv;
          x(1) = cl;
          for (int j = 0; j < slices; ++j) x(2 + j) = r_med;
          bool first = true;
          for (int it = 0; it < 8 && slices >= 2; ++it) {
            Eigen::MatrixXd JtJ = Eigen::MatrixXd::Zero(2 + slices, 2 + slices);
            Eigen::VectorXd Jte = Eigen::VectorXd::Zero(2 + slices);
            if (first) {  // per-slice radii from the common centre
              std::vector<double> sum(static_cast<std::size_t>(slices), 0.0);
              std::vector<int> cnt(static_cast<std::size_t>(slices), 0);
              for (std::size_t k = 0; k < side.size(); ++k) {
                if (!keep[k] || side[k].slice < 0 || side[k].slice >= 512) continue;
                const int j = index[static_cast<std::size_t>(side[k].slice)];
                if (j < 0) continue;
                sum[static_cast<std::size_t>(j)] += norm2(side[k].v - v0 - x(0), side[k].l - l0 - x(1));
                ++cnt[static_cast<std::size_t>(j)];
              }
              for (int j = 0; j < slices; ++j) x(2 + j) = sum[static_cast<std::size_t>(j)] / std::max(1, cnt[static_cast<std::size_t>(j)]);
              first = false;
            }
            double ss = 0;
            int m = 0;
            for (std::size_t k = 0; k < side.size(); ++k) {
              if (!keep[k] || side[k].slice < 0 || side[k].slice >= 512) continue;
              const int j = index[static_cast<std::size_t>(side[k].slice)];
              if (j < 0) continue;
              const double dx = side[k].v - v0 - x(0), dy = side[k].l - l0 - x(1);
              const double dist = std::max(norm2(dx, dy), 1e-9);
              const double e = dist - x(2 + j);
              const double g[3] = {-dx / dist, -dy / dist, -1.0};
              const int col[3] = {0, 1, 2 + j};
              for (int r = 0; r < 3; ++r) {
                for (int c2 = 0; c2 < 3; ++c2) JtJ(col[r], col[c2]) += g[r] * g[c2];
                Jte(col[r]) += g[r] * e;
              }
              ss += e * e;
              ++m;
            }
            const Eigen::VectorXd step = JtJ.ldlt().solve(-Jte);
            if (!step.allFinite()) break;
            x += step;
            rms = std::sqrt(ss / std::max(1, m));
            if (step.head<2>().norm() < 1e-6) break;
          }
          if (x.allFinite()) {
            cv = x(0);
            cl = x(1);
            std::vector<double> rs(x.data() + 2, x.data() + x.size());
            if (!rs.empty()) {
              std::nth_element(rs.begin(), rs.begin() + static_cast<std::ptrdiff_t>(rs.size() / 2), rs.end());
              r_med = rs[rs.size() / 2];
            }
          }
        }
        // A line through the same points, for comparison (a box's face is a line in the plane).
        double line_rms = 0;
        {
          Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
          Eigen::Vector2d m = Eigen::Vector2d::Zero();
          int cnt = 0;
          for (std::size_t k = 0; k < side.size(); ++k)
            if (keep[k]) {
              m += Eigen::Vector2d(side[k].v, side[k].l);
              ++cnt;
            }
          if (cnt > 0) {
            m /= cnt;
            for (std::size_t k = 0; k < side.size(); ++k)
              if (keep[k]) {
                const Eigen::Vector2d q2 = Eigen::Vector2d(side[k].v, side[k].l) - m;
                C += q2 * q2.transpose();
              }
            line_rms = std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(C / cnt).eigenvalues()(0)));
          }
        }
        // And a box's corner: two perpendicular lines (its one or two faces that the camera sees), each
        // point on the nearer line; orientations 0 ... 90 degrees, 10 degree steps, then 2 degree steps
        // about the best. On ~120 of the kept points.
        double corner_rms = std::numeric_limits<double>::infinity();
        {
          std::vector<Eigen::Vector2d> pts2;
          std::size_t kept = 0;
          for (std::size_t k = 0; k < side.size(); ++k) kept += keep[k] ? 1 : 0;
          const std::size_t every = std::max<std::size_t>(1, kept / 120);
          std::size_t seen = 0;
          for (std::size_t k = 0; k < side.size(); ++k)
            if (keep[k] && (seen++ % every) == 0) pts2.emplace_back(side[k].v, side[k].l);
          std::vector<float> u(pts2.size()), w(pts2.size()), t(pts2.size());
          auto corner = [&](double th) {
            const double c0 = std::cos(th), s0 = std::sin(th);
            for (std::size_t k = 0; k < pts2.size(); ++k) {
              u[k] = static_cast<float>(c0 * pts2[k].x() + s0 * pts2[k].y());
              w[k] = static_cast<float>(-s0 * pts2[k].x() + c0 * pts2[k].y());
            }
            // Which two faces the camera sees depends on the orientation: try each pair of
            // perpendicular faces (the extremes of the points along u and w).
            t = u;
            const float face_u_hi = quantile(t, 0.95);
            const float face_u_lo = quantile(t, 0.05);
            t = w;
            const float face_w_hi = quantile(t, 0.95);
            const float face_w_lo = quantile(t, 0.05);
            double best = std::numeric_limits<double>::infinity();
            for (const float face_u : {face_u_hi, face_u_lo})
              for (const float face_w : {face_w_hi, face_w_lo}) {
                double ss = 0;
                for (std::size_t k = 0; k < u.size(); ++k) {
                  const double e = std::min(std::fabs(u[k] - face_u), std::fabs(w[k] - face_w));
                  ss += e * e;
                }
                best = std::min(best, std::sqrt(ss / static_cast<double>(u.size())));
              }
            return best;
          };
          if (pts2.size() >= 10) {
            double best_th = 0;
            for (int step = 0; step < 9; ++step) {
              const double th = step * (M_PI / 18.0);
              const double r = corner(th);
              if (r < corner_rms) {
                corner_rms = r;
                best_th = th;
              }
            }
            for (int step = -4; step <= 4; step += 2)
              if (step != 0) corner_rms = std::min(corner_rms, corner(best_th + step * (M_PI / 180.0)));
          }
        }
        det.corner_rms_mm = corner_rms * 1e3;
        det.circle_rms_mm = rms * 1e3;
        det.circle_radius_mm = r_med * 1e3;
        if (ok && r_med > 0.005 && r_med < opt.max_radius_mm * 1e-3 && rms < 0.6 * line_rms && rms < opt.max_circle_rms_mm * 1e-3 &&
            rms < corner_rms) {
          v_mid = v0 + cv;
          l_mid = l0 + cl;
          det.round = true;
        }
      }
    }
    if (!std::isfinite(v_mid)) {  // registered depth, or no rim found: the top face's extent
      ha.clear();
      for (int k : top_face) ha.push_back(e_v.dot((*cloud)[static_cast<std::size_t>(members[static_cast<std::size_t>(k)])].getVector3fMap()));
      tmp = ha;
      v_mid = 0.5 * (static_cast<double>(quantile(tmp, q)) + quantile(ha, 1.0 - q));
    }
    const double a = v_mid;
    const double bb = l_mid;
    const Eigen::Vector3d e_vd = e_v.cast<double>(), e_ld = e_l.cast<double>();
    // The closing direction of a parallel gripper, for an elongated object (a box): across its
    // narrower side. The object's outline in the table plane is the rectangle of least area around
    // its points (the top face, seen whole from above, and the near sides, exact in x and y), its
    // extents taken between the 2nd and 98th percentiles so that a stray point does not count: a
    // search over the orientation, 10 degree steps and then 1 degree about the best.
    Eigen::Vector3d grasp_axis = Eigen::Vector3d::Constant(kNaN);
    if (!det.round && top_face.size() >= 10) {
      std::vector<Eigen::Vector2d> pts2;
      const std::size_t every = std::max<std::size_t>(1, top_face.size() / 300);
      for (std::size_t k = 0; k < top_face.size(); k += every) {
        const Eigen::Vector3f q3 =
            (*cloud)[static_cast<std::size_t>(members[static_cast<std::size_t>(top_face[k])])].getVector3fMap();
        pts2.emplace_back(e_v.dot(q3), e_l.dot(q3));
      }
      // The far rim, where the rim search found it: the top face's own points end short of it (the last
      // row or two beyond a hole, or the rim row itself, are not in the cluster), which would make a box
      // whose long side lies along the view look short along it, and close the jaws along its length.
      pts2.insert(pts2.end(), far_rim.begin(), far_rim.end());
      std::vector<float> pu(pts2.size()), pw(pts2.size());
      auto extents = [&](double th) {
        const double c0 = std::cos(th), s0 = std::sin(th);
        for (std::size_t k = 0; k < pts2.size(); ++k) {
          pu[k] = static_cast<float>(c0 * pts2[k].x() + s0 * pts2[k].y());
          pw[k] = static_cast<float>(-s0 * pts2[k].x() + c0 * pts2[k].y());
        }
        const double hu = quantile(pu, 0.99), hw = quantile(pw, 0.99);
        return Eigen::Vector2d(hu - quantile(pu, 0.01), hw - quantile(pw, 0.01));
      };
      double best_th = 0.0, best_area = std::numeric_limits<double>::infinity();
      for (int step = 0; step < 9; ++step) {
        const Eigen::Vector2d e = extents(step * (M_PI / 18.0));
        if (e.prod() < best_area) {
          best_area = e.prod();
          best_th = step * (M_PI / 18.0);
        }
      }
      const double coarse = best_th;
      for (int step = -9; step <= 9; ++step) {
        const double th = coarse + step * (M_PI / 180.0);
        const Eigen::Vector2d e = extents(th);
        if (e.prod() < best_area) {
          best_area = e.prod();
          best_th = th;
        }
      }
      const Eigen::Vector2d e = extents(best_th);
      const double narrow = e.minCoeff(), wide = e.maxCoeff();
      det.elongation = narrow > 0 ? wide / narrow : std::numeric_limits<double>::infinity();
      if (det.elongation >= opt.min_elongation) {
        const double th = e.x() < e.y() ? best_th : best_th + M_PI / 2;
        grasp_axis = (std::cos(th) * e_vd + std::sin(th) * e_ld).normalized();
      } else {
        // Nearly square as seen: the extent along the view is the one a grazing view shortens (its far
        // rim is resolved to a depth row), so a box that looks square is longer along the view than it
        // looks. Close across the view: the face axis nearer the lateral direction.
        const double th = std::abs(std::sin(best_th)) > std::abs(std::cos(best_th)) ? best_th : best_th + M_PI / 2;
        grasp_axis = (std::cos(th) * e_vd + std::sin(th) * e_ld).normalized();
      }
    }
    const double top_m = top;
    // The grasp point: on the axis, half-way up the object.
    Eigen::Vector3d c = a * e_vd + bb * e_ld + (0.5 * top_m - plane.d) * plane.n;
    if (!ransac) det.axis_B = opt.X_BC * c;
    // pixel_to_base adds the calibration's depth offset along the ray: leave it out here, so that the
    // point it computes is this one.
    const double range = c.norm();
    if (range > 0 && opt.depth_offset_m != 0.0) c *= (range - opt.depth_offset_m) / range;
    s.p_C = {c.x(), c.y(), c.z()};
    s.top_height_m = top_m;
    s.grasp_axis_C = {grasp_axis.x(), grasp_axis.y(), grasp_axis.z()};
    if (!c.allFinite()) {
      s.quality = SampleQuality::kNoDepth;
      s.reason = "no finite position from the object's points";
      s.p_C = {kNaN, kNaN, kNaN};
      s.top_height_m = kNaN;
      s.grasp_axis_C = {kNaN, kNaN, kNaN};
    } else if (det.top_points < opt.min_top_points) {
      s.quality = SampleQuality::kFewPoints;
      s.reason = std::to_string(det.top_points) + " points on the object's top face, fewer than " +
                 std::to_string(opt.min_top_points);
    } else {
      s.quality = SampleQuality::kGood;
    }
    if (details) (*details)[b] = det;
  }
  return out;
}

}  // namespace pipekit::depth
