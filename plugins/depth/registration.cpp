#include "registration.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace pipekit::depth {

namespace {

// Brown-Conrady distortion of normalised coordinates (OpenCV's model, k1 k2 p1 p2 k3).
struct Distortion {
  double k1, k2, p1, p2, k3;
  explicit Distortion(const CameraInfo& c)
      : k1(c.distortion[0]), k2(c.distortion[1]), p1(c.distortion[2]), p2(c.distortion[3]), k3(c.distortion[4]) {}
  void apply(double x, double y, double& xd, double& yd) const {
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  }
  /// Inverts apply() by fixed-point iteration; false when it does not converge to `tolerance`.
  bool invert(double xd, double yd, double& x, double& y, double tolerance) const {
    x = xd;
    y = yd;
    for (int i = 0; i < 100; ++i) {
      const double r2 = x * x + y * y;
      const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
      if (!(radial > 0.0)) return false;
      const double dx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
      const double dy = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
      const double xn = (xd - dx) / radial;
      const double yn = (yd - dy) / radial;
      const bool settled = std::fabs(xn - x) + std::fabs(yn - y) < 1e-13;
      x = xn;
      y = yn;
      if (settled) break;
    }
    double ex = 0.0;
    double ey = 0.0;
    apply(x, y, ex, ey);
    return std::isfinite(x) && std::isfinite(y) && std::hypot(ex - xd, ey - yd) <= tolerance;
  }
};

bool same_camera(const CameraInfo& a, const CameraInfo& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy && a.cx == b.cx &&
         a.cy == b.cy && a.distortion == b.distortion;
}

bool same_cameras(const RgbdCameraInfo& a, const RgbdCameraInfo& b) {
  const Pose& p = a.X_CD;
  const Pose& q = b.X_CD;
  return same_camera(a.color, b.color) && same_camera(a.depth, b.depth) && a.depth_unit_m == b.depth_unit_m &&
         p.position_m.x == q.position_m.x && p.position_m.y == q.position_m.y && p.position_m.z == q.position_m.z &&
         p.orientation.w == q.orientation.w && p.orientation.x == q.orientation.x &&
         p.orientation.y == q.orientation.y && p.orientation.z == q.orientation.z;
}

std::string check_camera(const CameraInfo& c, const char* name) {
  std::ostringstream os;
  auto positive = [&](const char* field, double v) {
    if (!(std::isfinite(v) && v > 0.0)) {
      os << "info." << name << '.' << field << " is " << v << ": must be > 0";
      return false;
    }
    return true;
  };
  constexpr int kMaxSide = 16384;
  if (c.width <= 0 || c.height <= 0 || c.width > kMaxSide || c.height > kMaxSide) {
    os << "info." << name << " is " << c.width << "x" << c.height << ": each side must be 1 ... " << kMaxSide
       << " px";
    return os.str();
  }
  if (!positive("fx", c.fx) || !positive("fy", c.fy)) return os.str();
  if (!std::isfinite(c.cx) || !std::isfinite(c.cy)) {
    os << "info." << name << " has a non-finite principal point (" << c.cx << ", " << c.cy << ")";
    return os.str();
  }
  for (double k : c.distortion) {
    if (!std::isfinite(k)) {
      os << "info." << name << ".distortion has a non-finite coefficient";
      return os.str();
    }
  }
  return {};
}

// Writes z [mm] into the z-buffer pixel when it is nearer than what is there (0: empty).
inline void write_nearer(std::uint16_t& dst, float z_mm) {
  const float zr = z_mm + 0.5F;
  const std::uint16_t z = zr >= 65535.0F ? std::uint16_t{65535} : static_cast<std::uint16_t>(zr);
  if (z != 0 && (dst == 0 || z < dst)) dst = z;
}

// Neighbouring depth pixels whose projections are this far apart in the colour image are not joined:
// at Kinect resolutions a depth pixel covers ~3 colour pixels, and a wide gap is a grazing or broken
// surface, not one to fill.
constexpr float kMaxSpanPx = 16.0F;

// ceil() for the pixel range of a footprint (|f| < 2^15): without SSE4.1, std::ceil is a library call,
// and it is four per depth pixel.
inline int ceil_px(float f) { return 32768 - static_cast<int>(32768.0 - static_cast<double>(f)); }
inline int floor_px(float f) { return static_cast<int>(static_cast<double>(f) + 32768.0) - 32768; }

// Fills the colour pixels of rows [band_lo, band_hi) whose centres lie in the triangle (p0, p1, p2),
// depth interpolated linearly (over a triangle of a few pixels, within 0.01 mm of the exact 1/z
// interpolation for the depth steps of one surface).
inline void fill_triangle(float u0, float v0, float z0, float u1, float v1, float z1, float u2, float v2, float z2,
                          std::uint16_t* out, std::size_t stride_px, int width, int band_lo, int band_hi) {
  const float area = (u1 - u0) * (v2 - v0) - (v1 - v0) * (u2 - u0);
  if (std::fabs(area) < 1e-6F) return;
  const float umin = std::min({u0, u1, u2});
  const float umax = std::max({u0, u1, u2});
  const float vmin = std::min({v0, v1, v2});
  const float vmax = std::max({v0, v1, v2});
  const int x0 = std::max(0, ceil_px(umin));
  const int x1 = std::min(width - 1, floor_px(umax));
  const int y0 = std::max(band_lo, ceil_px(vmin));
  const int y1 = std::min(band_hi - 1, floor_px(vmax));
  if (x0 > x1 || y0 > y1) return;
  // Barycentric weights w0, w1 and the depth are affine in (x, y): step them along the row.
  const float ia = 1.0F / area;
  const float a0 = -(v2 - v1) * ia;
  const float a1 = -(v0 - v2) * ia;
  const float za = a0 * (z0 - z2) + a1 * (z1 - z2);
  // A pixel centre exactly on a shared edge must land in at least one of the two triangles.
  constexpr float kEps = -1e-5F;
  for (int y = y0; y <= y1; ++y) {
    std::uint16_t* row = out + stride_px * static_cast<std::size_t>(y);
    const float py = static_cast<float>(y);
    const float px = static_cast<float>(x0);
    float w0 = ((u2 - u1) * (py - v1) - (v2 - v1) * (px - u1)) * ia;
    float w1 = ((u0 - u2) * (py - v2) - (v0 - v2) * (px - u2)) * ia;
    float z = z2 + w0 * (z0 - z2) + w1 * (z1 - z2);
    for (int x = x0; x <= x1; ++x, w0 += a0, w1 += a1, z += za) {
      if (w0 < kEps || w1 < kEps || 1.0F - w0 - w1 < kEps) continue;
      write_nearer(row[x], z);
    }
  }
}

// Fills the colour pixels of rows [band_lo, band_hi) whose centres lie in [u - hu, u + hu) x [v - hv, v + hv).
inline void fill_rect(float u, float v, float hu, float hv, float z, std::uint16_t* out, std::size_t stride_px,
                      int width, int band_lo, int band_hi) {
  const int x0 = std::max(0, ceil_px(u - hu));
  const int x1 = std::min(width - 1, ceil_px(u + hu) - 1);
  const int y0 = std::max(band_lo, ceil_px(v - hv));
  const int y1 = std::min(band_hi - 1, ceil_px(v + hv) - 1);
  for (int y = y0; y <= y1; ++y) {
    std::uint16_t* row = out + stride_px * static_cast<std::size_t>(y);
    for (int x = x0; x <= x1; ++x) write_nearer(row[x], z);
  }
}

/// A depth pixel as a point of the colour camera (ColourProjection::project).
struct ColourPoint {
  float x_mm, y_mm;  ///< p_C [mm]
  float z_mm;        ///< p_C [mm]; 0: no point (see ColourProjection::project)
  float u_px, v_px;  ///< the colour pixel p_C projects to, with the colour distortion [px, centres at integers]
};

/// The per-pixel projection of register_depth() and project(): one depth reading along its undistorted
/// ray, moved into the colour camera's frame and projected with the colour camera's distortion. The
/// constants are gathered once per call; project() is inline and branch-free so that the loops calling
/// it are vectorised.
struct ColourProjection {
  float unit_mm;                                      ///< [mm] per depth count
  float z_min_mm, z_max_mm;                           ///< depth readings outside are no point
  float fx, fy, cx, cy;                               ///< colour intrinsics [px]
  float k1, k2, p1, p2, k3;                           ///< colour distortion (Brown-Conrady)
  float r00, r01, r02, r10, r11, r12, r20, r21, r22;  ///< R_CD
  float tx_mm, ty_mm, tz_mm;                          ///< t_CD [mm]
  float r2_max;                                       ///< undistorted squared radius beyond which there is no point
  float u_min_px, u_max_px, v_min_px, v_max_px;       ///< kept: u_min <= u < u_max, v_min <= v < v_max [px]

  /// `R` (R_CD, row-major) and `t_mm` as DepthRegistration holds them; the colour image window is half-open.
  ColourProjection(const RgbdCameraInfo& info, const float (&R)[9], const float (&t_mm)[3], float r2_max_in,
                   const RegistrationOptions& options, float u_min, float u_max, float v_min, float v_max)
      : unit_mm(static_cast<float>(info.depth_unit_m * 1000.0)),
        z_min_mm(static_cast<float>(options.min_depth_mm)),
        z_max_mm(static_cast<float>(options.max_depth_mm)),
        fx(static_cast<float>(info.color.fx)),
        fy(static_cast<float>(info.color.fy)),
        cx(static_cast<float>(info.color.cx)),
        cy(static_cast<float>(info.color.cy)),
        k1(static_cast<float>(info.color.distortion[0])),
        k2(static_cast<float>(info.color.distortion[1])),
        p1(static_cast<float>(info.color.distortion[2])),
        p2(static_cast<float>(info.color.distortion[3])),
        k3(static_cast<float>(info.color.distortion[4])),
        r00(R[0]), r01(R[1]), r02(R[2]), r10(R[3]), r11(R[4]), r12(R[5]), r20(R[6]), r21(R[7]), r22(R[8]),
        tx_mm(t_mm[0]), ty_mm(t_mm[1]), tz_mm(t_mm[2]),
        r2_max(r2_max_in),
        u_min_px(u_min), u_max_px(u_max), v_min_px(v_min), v_max_px(v_max) {}

  /// The depth reading `counts` (of info.depth_unit_m) along the depth ray (ray_x, ray_y) = (x/z, y/z).
  /// z_mm = 0: no point (no return, out of range, behind the colour camera or outside its window).
  [[nodiscard]] ColourPoint project(float ray_x, float ray_y, std::uint16_t counts) const {
    const float dmm = static_cast<float>(counts) * unit_mm;
    const float X = ray_x * dmm, Y = ray_y * dmm, Z = dmm;
    const float xc = r00 * X + r01 * Y + r02 * Z + tx_mm;
    const float yc = r10 * X + r11 * Y + r12 * Z + ty_mm;
    const float zc = r20 * X + r21 * Y + r22 * Z + tz_mm;
    const float iz = 1.0F / std::max(zc, 1e-3F);  // no branches here: the calling loops are vectorised
    const float a = xc * iz, b = yc * iz;
    const float r2 = a * a + b * b;
    const float radial = 1.0F + r2 * (k1 + r2 * (k2 + r2 * k3));
    const float ad = a * radial + 2.0F * p1 * a * b + p2 * (r2 + 2.0F * a * a);
    const float bd = b * radial + p1 * (r2 + 2.0F * b * b) + 2.0F * p2 * a * b;
    const float u = fx * ad + cx;
    const float v = fy * bd + cy;
    // NaN (a ray that could not be computed) fails every comparison.
    const bool valid = static_cast<bool>(static_cast<int>(dmm >= z_min_mm) & static_cast<int>(dmm <= z_max_mm) &
                                         static_cast<int>(dmm > 0.0F) & static_cast<int>(zc > 1e-3F) &
                                         static_cast<int>(r2 <= r2_max) & static_cast<int>(u >= u_min_px) &
                                         static_cast<int>(u < u_max_px) & static_cast<int>(v >= v_min_px) &
                                         static_cast<int>(v < v_max_px));
    return {xc, yc, valid ? zc : 0.0F, u, v};
  }
};

/// One row of DepthRegistration::project(): depth pixels x0 <= x < x1 to the colour camera. The arrays
/// are distinct (restrict): without that promise the compiler needs more run-time overlap checks for
/// the eight arrays than it makes (--param vect-max-version-for-alias-checks), and leaves the loop scalar.
void project_row(const ColourProjection& proj, const std::uint16_t* __restrict src, const float* __restrict rx,
                 const float* __restrict ry, float* __restrict xo, float* __restrict yo, float* __restrict zo,
                 float* __restrict uo, float* __restrict vo, int x0, int x1) {
  for (int x = x0; x < x1; ++x) {
    const ColourPoint p = proj.project(rx[x], ry[x], src[x]);
    xo[x] = p.x_mm;
    yo[x] = p.y_mm;
    zo[x] = p.z_mm;
    uo[x] = p.u_px;
    vo[x] = p.v_px;
  }
}

}  // namespace

std::string check_cameras(const RgbdCameraInfo& info) {
  if (std::string e = check_camera(info.depth, "depth"); !e.empty()) return e;
  if (std::string e = check_camera(info.color, "color"); !e.empty()) return e;
  const Vec3& t = info.X_CD.position_m;
  const Quat& q = info.X_CD.orientation;
  if (!std::isfinite(t.x) || !std::isfinite(t.y) || !std::isfinite(t.z) || !std::isfinite(q.w) ||
      !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
    return "info.X_CD is not finite";
  }
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (n < 1e-9) return "info.X_CD has a zero quaternion";
  if (!(std::isfinite(info.depth_unit_m) && info.depth_unit_m > 0.0)) {
    std::ostringstream os;
    os << "info.depth_unit_m is " << info.depth_unit_m << ": must be > 0";
    return os.str();
  }
  return {};
}

std::string check_depth_image(const Image& depth, const CameraInfo& depth_camera) {
  std::ostringstream os;
  if (depth.empty()) return "depth image is empty";
  if (depth.format != PixelFormat::kGray16) {
    os << "depth image is " << pixel_format_name(depth.format) << ", expected gray16";
    return os.str();
  }
  if (depth.width != depth_camera.width || depth.height != depth_camera.height) {
    os << "depth image is " << depth.width << "x" << depth.height << " but info.depth is " << depth_camera.width
       << "x" << depth_camera.height;
    return os.str();
  }
  if (depth.stride < static_cast<std::size_t>(depth.width) * 2 || depth.stride % 2 != 0) {
    os << "depth image has a stride of " << depth.stride << " bytes for " << depth.width << " gray16 pixels";
    return os.str();
  }
  return {};
}

void DepthRegistration::set_cameras(const RgbdCameraInfo& info) {
  if (std::string e = check_cameras(info); !e.empty()) throw std::invalid_argument(e);
  if (has_cameras_ && same_cameras(info, info_)) return;
  info_ = info;
  has_cameras_ = true;
  build_table();
}

void DepthRegistration::build_table() {
  ++table_builds_;
  const CameraInfo& d = info_.depth;
  const int w = d.width;
  const int h = d.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  ray_x_.assign(n, 0.0F);
  ray_y_.assign(n, 0.0F);
  step_x_.assign(n, 0.0F);
  step_y_.assign(n, 0.0F);
  ray_ok_.assign(n, 0);
  const Distortion dd(d);
  const double tol = 1e-3 / std::max(d.fx, d.fy);  // a thousandth of a pixel
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double rx = 0.0;
      double ry = 0.0;
      const bool ok = dd.invert((x - d.cx) / d.fx, (y - d.cy) / d.fy, rx, ry, tol);
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      // A ray that cannot be computed is NaN: every point on it fails the validity test.
      ray_x_[i] = ok ? static_cast<float>(rx) : std::numeric_limits<float>::quiet_NaN();
      ray_y_[i] = ok ? static_cast<float>(ry) : std::numeric_limits<float>::quiet_NaN();
      ray_ok_[i] = ok ? 1 : 0;
    }
  }
  // Footprint of one depth pixel on the normalised plane, from the neighbouring rays (one-sided at the
  // border): used for the footprint of pixels at the edge of a surface.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const int xl = std::max(0, x - 1);
      const int xr = std::min(w - 1, x + 1);
      const int yu = std::max(0, y - 1);
      const int yd = std::min(h - 1, y + 1);
      const std::size_t il = static_cast<std::size_t>(y) * w + xl;
      const std::size_t ir = static_cast<std::size_t>(y) * w + xr;
      const std::size_t iu = static_cast<std::size_t>(yu) * w + x;
      const std::size_t id = static_cast<std::size_t>(yd) * w + x;
      const float sx = xr > xl && ray_ok_[il] && ray_ok_[ir] ? (ray_x_[ir] - ray_x_[il]) / static_cast<float>(xr - xl)
                                                              : static_cast<float>(1.0 / d.fx);
      const float sy = yd > yu && ray_ok_[iu] && ray_ok_[id] ? (ray_y_[id] - ray_y_[iu]) / static_cast<float>(yd - yu)
                                                              : static_cast<float>(1.0 / d.fy);
      step_x_[i] = std::fabs(sx);
      step_y_[i] = std::fabs(sy);
    }
  }

  // The transform, as floats in millimetres.
  const Quat& q0 = info_.X_CD.orientation;
  const double qn = std::sqrt(q0.w * q0.w + q0.x * q0.x + q0.y * q0.y + q0.z * q0.z);
  const double qw = q0.w / qn, qx = q0.x / qn, qy = q0.y / qn, qz = q0.z / qn;
  const double R[9] = {1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw),     2 * (qx * qz + qy * qw),
                       2 * (qx * qy + qz * qw),     1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw),
                       2 * (qx * qz - qy * qw),     2 * (qy * qz + qx * qw),     1 - 2 * (qx * qx + qy * qy)};
  for (int k = 0; k < 9; ++k) R_[k] = static_cast<float>(R[k]);
  t_mm_[0] = static_cast<float>(info_.X_CD.position_m.x * 1000.0);
  t_mm_[1] = static_cast<float>(info_.X_CD.position_m.y * 1000.0);
  t_mm_[2] = static_cast<float>(info_.X_CD.position_m.z * 1000.0);

  // The colour camera's field of view on the undistorted plane (with a margin): points beyond it are
  // dropped before the distortion polynomial, which folds back at large radii, can bring them in.
  const CameraInfo& c = info_.color;
  const Distortion dc(c);
  double r2 = 0.0;
  const double tol_c = 1e-3 / std::max(c.fx, c.fy);
  const int steps = 16;
  for (int k = 0; k <= steps; ++k) {
    const double fu = (c.width - 1) * static_cast<double>(k) / steps;
    const double fv = (c.height - 1) * static_cast<double>(k) / steps;
    const double pts[4][2] = {{fu, 0.0}, {fu, c.height - 1.0}, {0.0, fv}, {c.width - 1.0, fv}};
    for (const auto& p : pts) {
      double ux = 0.0;
      double uy = 0.0;
      if (!dc.invert((p[0] - c.cx) / c.fx, (p[1] - c.cy) / c.fy, ux, uy, tol_c)) {
        ux = (p[0] - c.cx) / c.fx;  // not invertible there: fall back to the pinhole bound
        uy = (p[1] - c.cy) / c.fy;
      }
      r2 = std::max(r2, ux * ux + uy * uy);
    }
  }
  r2_max_ = static_cast<float>(r2 * 1.21);  // 10 % beyond the corners in radius

  u_.assign(n, 0.0F);
  v_.assign(n, 0.0F);
  z_.assign(n, 0.0F);
  blocks_.assign(n, 0);
  row_v_min_.assign(static_cast<std::size_t>(h), 0.0F);
  row_v_max_.assign(static_cast<std::size_t>(h), 0.0F);
}

void DepthRegistration::register_depth(const Image& depth, const RegistrationOptions& options, Image& out) {
  if (!has_cameras_) throw std::logic_error("DepthRegistration::register_depth before set_cameras");
  const CameraInfo& dcam = info_.depth;
  const CameraInfo& ccam = info_.color;
  const int w = dcam.width;
  const int h = dcam.height;
  const int cw = ccam.width;
  const int ch = ccam.height;
  if (out.width != cw || out.height != ch || out.format != PixelFormat::kGray16)
    throw std::logic_error("DepthRegistration::register_depth: output is not the colour camera's gray16 image");

  // 1. Every depth pixel to the colour camera: (u, v, z_C); z_C = 0 where there is no point. Points
  // up to kMaxSpanPx outside the colour image are kept, -kMaxSpanPx < u < width + kMaxSpanPx (and so
  // for v): their triangles and footprints can reach into it. The window's lower bound is inclusive,
  // hence the float just above -kMaxSpanPx.
  const float below_margin = std::nextafter(-kMaxSpanPx, 0.0F);
  const ColourProjection proj(info_, R_, t_mm_, r2_max_, options, below_margin, static_cast<float>(cw) + kMaxSpanPx,
                              below_margin, static_cast<float>(ch) + kMaxSpanPx);
  for (int y = 0; y < h; ++y) {
    const auto* src = reinterpret_cast<const std::uint16_t*>(depth.row(y));
    const std::size_t base = static_cast<std::size_t>(y) * w;
    const float* rx = ray_x_.data() + base;
    const float* ry = ray_y_.data() + base;
    float* uo = u_.data() + base;
    float* vo = v_.data() + base;
    float* zo = z_.data() + base;
    for (int x = 0; x < w; ++x) {
      const ColourPoint p = proj.project(rx[x], ry[x], src[x]);
      uo[x] = p.u_px;
      vo[x] = p.v_px;
      zo[x] = p.z_mm;
    }
  }

  auto* dst = reinterpret_cast<std::uint16_t*>(out.mutable_data());
  const std::size_t stride_px = out.stride / 2;
  const float* U = u_.data();
  const float* V = v_.data();
  const float* Zc = z_.data();

  if (options.fill == FillMode::kPoint) {
    for (std::size_t i = 0, n = z_.size(); i < n; ++i) {
      if (Zc[i] <= 0.0F) continue;
      const float fu = std::floor(U[i] + 0.5F);
      const float fv = std::floor(V[i] + 0.5F);
      if (fu < 0.0F || fv < 0.0F || fu >= static_cast<float>(cw) || fv >= static_cast<float>(ch)) continue;
      write_nearer(dst[stride_px * static_cast<std::size_t>(fv) + static_cast<std::size_t>(fu)], Zc[i]);
    }
    return;
  }

  // 2. The mesh. Each 2x2 block of depth pixels is two triangles, (a b d) and (a d c); a triangle is
  // drawn when its three pixels have a point, their depths lie within max_depth_jump_mm of each other
  // and its projection spans less than kMaxSpanPx. Decided first (serially), drawn in bands below.
  const float jump = static_cast<float>(options.max_depth_jump_mm);
  auto joined = [=](std::size_t i0, std::size_t i1, std::size_t i2) {
    const float z0 = Zc[i0], z1 = Zc[i1], z2 = Zc[i2];
    if (z0 <= 0.0F || z1 <= 0.0F || z2 <= 0.0F) return false;
    if (std::max({z0, z1, z2}) - std::min({z0, z1, z2}) > jump) return false;
    return std::max({U[i0], U[i1], U[i2]}) - std::min({U[i0], U[i1], U[i2]}) < kMaxSpanPx &&
           std::max({V[i0], V[i1], V[i2]}) - std::min({V[i0], V[i1], V[i2]}) < kMaxSpanPx;
  };
  std::uint8_t* B = blocks_.data();
  for (int y = 0; y + 1 < h; ++y) {
    for (int x = 0; x + 1 < w; ++x) {
      const std::size_t a = static_cast<std::size_t>(y) * w + x;
      B[a] = static_cast<std::uint8_t>((joined(a, a + 1, a + w + 1) ? 1 : 0) | (joined(a, a + w + 1, a + w) ? 2 : 0));
    }
  }
  // The colour rows each depth row can reach (its triangles and footprints extend less than kMaxSpanPx
  // beyond its points), so that a band of colour rows visits only the depth rows that touch it.
  for (int y = 0; y < h; ++y) {
    float lo = std::numeric_limits<float>::infinity();
    float hi = -std::numeric_limits<float>::infinity();
    const std::size_t base = static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const bool ok = Zc[base + x] > 0.0F;
      lo = std::min(lo, ok ? V[base + x] : lo);
      hi = std::max(hi, ok ? V[base + x] : hi);
    }
    row_v_min_[y] = lo - kMaxSpanPx;
    row_v_max_[y] = hi + kMaxSpanPx;
  }

  // Draws into colour rows [band_lo, band_hi). Bands are disjoint, and the z-buffer keeps the minimum
  // whatever the order: the result does not depend on the number of threads.
  const float unit_mm = proj.unit_mm;
  const float half_fx = proj.fx * 0.5F, half_fy = proj.fy * 0.5F;
  auto fill_band = [=, this, &depth](int band_lo, int band_hi) {
    for (int y = 0; y + 1 < h; ++y) {
      if (std::max(row_v_max_[y], row_v_max_[y + 1]) < static_cast<float>(band_lo) ||
          std::min(row_v_min_[y], row_v_min_[y + 1]) > static_cast<float>(band_hi))
        continue;  // no triangle of this block row reaches the band
      for (int x = 0; x + 1 < w; ++x) {
        const std::size_t a = static_cast<std::size_t>(y) * w + x;
        const std::uint8_t m = B[a];
        if (m == 0) continue;
        const std::size_t b = a + 1, c = a + w, d = a + w + 1;
        if (m & 1) fill_triangle(U[a], V[a], Zc[a], U[b], V[b], Zc[b], U[d], V[d], Zc[d], dst, stride_px, cw, band_lo, band_hi);
        if (m & 2) fill_triangle(U[a], V[a], Zc[a], U[d], V[d], Zc[d], U[c], V[c], Zc[c], dst, stride_px, cw, band_lo, band_hi);
      }
    }
    // 3. Pixels at the edge of a surface (in fewer than the six triangles an inner pixel is part of:
    // next to a hole, a depth jump or the image border): the mesh stops at their centre, half a depth
    // pixel short of where their footprint ends. Fill the footprint, the depth camera's pixel scaled to
    // the colour camera at this depth, at the pixel's own depth.
    for (int y = 0; y < h; ++y) {
      if (row_v_max_[y] < static_cast<float>(band_lo) || row_v_min_[y] > static_cast<float>(band_hi)) continue;
      const auto* src = reinterpret_cast<const std::uint16_t*>(depth.row(y));
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        if (Zc[i] <= 0.0F) continue;
        // Triangles of the four blocks around pixel i that contain it: as a (1, 2), b (1), c (2), d (1, 2).
        int n = 0;
        if (x + 1 < w && y + 1 < h) n += (B[i] & 1) + ((B[i] >> 1) & 1);
        if (x > 0 && y + 1 < h) n += B[i - 1] & 1;
        if (x + 1 < w && y > 0) n += (B[i - w] >> 1) & 1;
        if (x > 0 && y > 0) n += (B[i - w - 1] & 1) + ((B[i - w - 1] >> 1) & 1);
        if (n >= 6) continue;
        const float scale = static_cast<float>(src[x]) * unit_mm / Zc[i];
        // Bounded like the triangles: a footprint this large is a point grazing the colour camera.
        const float hu = std::min(half_fx * step_x_[i] * scale, 0.5F * kMaxSpanPx);
        const float hv = std::min(half_fy * step_y_[i] * scale, 0.5F * kMaxSpanPx);
        fill_rect(U[i], V[i], hu, hv, Zc[i], dst, stride_px, cw, band_lo, band_hi);
      }
    }
  };

  const int threads = std::clamp(options.threads, 1, 8);
  if (threads == 1) {
    fill_band(0, ch);
    return;
  }
  std::vector<std::thread> workers;
  workers.reserve(static_cast<std::size_t>(threads - 1));
  for (int k = 1; k < threads; ++k) workers.emplace_back(fill_band, ch * k / threads, ch * (k + 1) / threads);
  fill_band(0, ch / threads);
  for (std::thread& t : workers) t.join();
}

void DepthRegistration::project(const Image& depth, const RegistrationOptions& options, ProjectedDepth& out, int x0,
                                int y0, int x1, int y1) const {
  if (!has_cameras_) throw std::logic_error("DepthRegistration::project before set_cameras");
  const CameraInfo& dcam = info_.depth;
  const CameraInfo& ccam = info_.color;
  const int w = dcam.width;
  const int h = dcam.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  out.width = w;
  out.height = h;
  out.x_mm.resize(n);
  out.y_mm.resize(n);
  out.z_mm.resize(n);
  out.u_px.resize(n);
  out.v_px.resize(n);
  // The colour image: pixel centres at integers, so it covers [-0.5, width - 0.5).
  const ColourProjection proj(info_, R_, t_mm_, r2_max_, options, -0.5F, static_cast<float>(ccam.width) - 0.5F, -0.5F,
                              static_cast<float>(ccam.height) - 0.5F);
  x0 = std::clamp(x0, 0, w);
  x1 = std::clamp(x1, x0, w);
  y0 = std::clamp(y0, 0, h);
  y1 = std::clamp(y1, y0, h);
  for (int y = y0; y < y1; ++y) {
    const auto* src = reinterpret_cast<const std::uint16_t*>(depth.row(y));
    const std::size_t base = static_cast<std::size_t>(y) * w;
    project_row(proj, src, ray_x_.data() + base, ray_y_.data() + base, out.x_mm.data() + base, out.y_mm.data() + base,
                out.z_mm.data() + base, out.u_px.data() + base, out.v_px.data() + base, x0, x1);
  }
}

}  // namespace pipekit::depth
