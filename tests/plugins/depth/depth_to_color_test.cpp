// depth_to_color on synthetic scenes. The scenes are ray-cast here from both cameras, with OpenCV's
// camera model (undistortPoints / projectPoints) as the independent reference for the distortion
// maths; the expected registered depth of a colour pixel is the analytic depth, along the colour
// axis, of the surface its ray hits, when the depth camera sees that point too.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "pipekit/testing/harness.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "registration.hpp"

namespace {

using pipekit::CameraInfo;
using pipekit::Image;
using pipekit::PixelFormat;
using pipekit::RgbdCameraInfo;
using pipekit::Timestamp;
using pipekit::testing::NodeHarness;
using ::testing::HasSubstr;

// ---------------------------------------------------------------------------------------------
// Cameras

CameraInfo kinect_color(double k1 = 0.0) {
  CameraInfo c;
  c.frame_id = "color";
  c.width = 1920;
  c.height = 1080;
  c.fx = 1059.4;
  c.fy = 1068.3;
  c.cx = 965.24;
  c.cy = 523.77;
  c.distortion = {k1, 0.0, 0.0, 0.0, 0.0};
  return c;
}

CameraInfo kinect_depth(double k1 = 0.0) {
  CameraInfo c;
  c.frame_id = "depth";
  c.width = 512;
  c.height = 424;
  c.fx = 365.5;
  c.fy = 365.5;
  c.cx = 254.9;
  c.cy = 205.4;
  c.distortion = {k1, 0.0, 0.0, 0.0, 0.0};
  return c;
}

// The Kinect v2 layout: depth camera 52 mm to the colour camera's left, slightly misaligned.
RgbdCameraInfo kinect_info(double k1_color = 0.0, double k1_depth = 0.0) {
  RgbdCameraInfo info;
  info.color = kinect_color(k1_color);
  info.depth = kinect_depth(k1_depth);
  info.X_CD.position_m = {-0.052, 0.0002, 0.0006};
  const double n = std::sqrt(0.9999981 * 0.9999981 + 0.000873 * 0.000873 + 0.001745 * 0.001745);
  info.X_CD.orientation = {0.9999981 / n, 0.000873 / n, 0.001745 / n, 0.0};
  return info;
}

cv::Matx33d K_of(const CameraInfo& c) { return {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1}; }
std::vector<double> D_of(const CameraInfo& c) { return {c.distortion.begin(), c.distortion.end()}; }

cv::Matx33d R_CD(const RgbdCameraInfo& info) {
  const auto& q = info.X_CD.orientation;
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  return {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
          2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
          2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
}
cv::Vec3d t_CD_mm(const RgbdCameraInfo& info) {
  return {info.X_CD.position_m.x * 1000, info.X_CD.position_m.y * 1000, info.X_CD.position_m.z * 1000};
}

std::vector<cv::Point2d> compute_rays(const CameraInfo& c) {
  std::vector<cv::Point2d> px;
  px.reserve(static_cast<std::size_t>(c.width) * c.height);
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) px.emplace_back(u, v);
  std::vector<cv::Point2d> out;
  cv::undistortPoints(px, out, K_of(c), D_of(c), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  return out;
}

/// Undistorted rays (x/z, y/z) of every pixel of `c`, row-major (memoised: 2 M colour pixels).
const std::vector<cv::Point2d>& rays(const CameraInfo& c) {
  struct Entry {
    CameraInfo camera;
    std::vector<cv::Point2d> rays;
  };
  static std::vector<Entry> cache;
  for (const Entry& e : cache) {
    if (e.camera.width == c.width && e.camera.height == c.height && e.camera.fx == c.fx && e.camera.fy == c.fy &&
        e.camera.cx == c.cx && e.camera.cy == c.cy && e.camera.distortion == c.distortion)
      return e.rays;
  }
  cache.push_back({c, compute_rays(c)});
  return cache.back().rays;
}

// ---------------------------------------------------------------------------------------------
// Scenes, in the colour camera's frame [mm]

/// A plane n . p = d (n unit) and, optionally, an axis-aligned box in front of it.
struct Scene {
  cv::Vec3d n{0, 0, 1};
  double d = 1500;
  bool has_box = false;
  cv::Vec3d box_min, box_max;

  /// Ray parameter of the nearest hit of o + s * dir (s > 0), or nullopt.
  [[nodiscard]] std::optional<double> hit(const cv::Vec3d& o, const cv::Vec3d& dir) const {
    std::optional<double> best;
    const double nd = n.dot(dir);
    if (std::fabs(nd) > 1e-12) {
      const double s = (d - n.dot(o)) / nd;
      if (s > 0) best = s;
    }
    if (has_box) {
      double s0 = 0.0;
      double s1 = std::numeric_limits<double>::infinity();
      bool miss = false;
      for (int k = 0; k < 3; ++k) {
        if (std::fabs(dir[k]) < 1e-15) {
          if (o[k] < box_min[k] || o[k] > box_max[k]) miss = true;
          continue;
        }
        double a = (box_min[k] - o[k]) / dir[k];
        double b = (box_max[k] - o[k]) / dir[k];
        if (a > b) std::swap(a, b);
        s0 = std::max(s0, a);
        s1 = std::min(s1, b);
      }
      if (!miss && s0 <= s1 && s0 > 0 && (!best || s0 < *best)) best = s0;
    }
    return best;
  }
};

/// The depth camera's image of the scene: depth along the depth camera's axis, rounded to mm.
Image render_depth(const RgbdCameraInfo& info, const Scene& scene) {
  const CameraInfo& c = info.depth;
  Image im = Image::allocate(c.width, c.height, PixelFormat::kGray16, "depth");
  const auto& r = rays(c);
  const cv::Matx33d R = R_CD(info);
  const cv::Vec3d o = t_CD_mm(info);
  for (int v = 0; v < c.height; ++v) {
    auto* row = reinterpret_cast<std::uint16_t*>(im.mutable_row(v));
    for (int u = 0; u < c.width; ++u) {
      const cv::Point2d& p = r[static_cast<std::size_t>(v) * c.width + u];
      const cv::Vec3d dir = R * cv::Vec3d(p.x, p.y, 1.0);  // z_D = 1 along this direction
      const auto s = scene.hit(o, dir);
      row[u] = s ? static_cast<std::uint16_t>(std::lround(*s)) : 0;
    }
  }
  return im;
}

/// What a colour pixel should read: the depth along the colour axis of the point it sees, when the
/// depth camera sees the same point (inside its image, by more than `margin_px`, and not hidden).
struct Expected {
  enum Kind { kOutside, kShadow, kSeen } kind = kOutside;
  double z_mm = 0.0;
  bool on_box = false;
};

std::vector<Expected> expected_registration(const RgbdCameraInfo& info, const Scene& scene, double margin_px) {
  const CameraInfo& c = info.color;
  const auto& r = rays(c);
  const cv::Matx33d R = R_CD(info);
  const cv::Vec3d o_D = t_CD_mm(info);
  std::vector<Expected> out(r.size());
  std::vector<cv::Point3d> pts_D;
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const cv::Vec3d dir(r[i].x, r[i].y, 1.0);
    const auto s = scene.hit(cv::Vec3d(0, 0, 0), dir);
    if (!s) continue;
    const cv::Vec3d P = dir * *s;
    out[i].z_mm = P[2];
    out[i].on_box = scene.has_box && P[0] >= scene.box_min[0] - 1e-6 && P[0] <= scene.box_max[0] + 1e-6 &&
                    P[1] >= scene.box_min[1] - 1e-6 && P[1] <= scene.box_max[1] + 1e-6 &&
                    P[2] <= scene.box_max[2] + 1e-6 && P[2] >= scene.box_min[2] - 1e-6;
    // Seen from the depth camera? Cast back from it towards P.
    const cv::Vec3d to = P - o_D;
    const auto sd = scene.hit(o_D, to);  // P is at parameter 1
    out[i].kind = sd && *sd < 1.0 - 1e-6 ? Expected::kShadow : Expected::kSeen;
    pts_D.emplace_back(R.t() * to);
    idx.push_back(i);
  }
  std::vector<cv::Point2d> uv;
  cv::projectPoints(pts_D, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K_of(info.depth), D_of(info.depth), uv);
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const bool inside = uv[k].x >= margin_px && uv[k].y >= margin_px && uv[k].x <= info.depth.width - 1 - margin_px &&
                        uv[k].y <= info.depth.height - 1 - margin_px && pts_D[k].z > 0;
    if (!inside) out[idx[k]].kind = Expected::kOutside;
  }
  return out;
}

std::uint16_t at(const Image& im, int u, int v) {
  return reinterpret_cast<const std::uint16_t*>(im.row(v))[u];
}

/// Runs depth_to_color once; the registered image.
Image register_once(const RgbdCameraInfo& info, const Image& depth, const std::string& params = "{}") {
  NodeHarness h("depth_to_color", params);
  h.push("depth", depth, Timestamp(1000));
  h.push("info", info, Timestamp(1000));
  const auto st = h.run();
  EXPECT_TRUE(st.is_ok()) << st.message();
  const auto out = h.values<Image>("registered");
  EXPECT_EQ(out.size(), 1U);
  return out.empty() ? Image{} : out.front();
}

/// A tilted plane ~1.5 m away, facing the cameras.
Scene tilted_plane() {
  Scene s;
  s.n = cv::normalize(cv::Vec3d(0.25, -0.15, -1.0));
  s.d = s.n.dot(cv::Vec3d(0, 0, 1500));
  return s;
}

// Checks that every colour pixel the depth camera sees (away from its border) reads the plane's depth.
void expect_plane_registered(const RgbdCameraInfo& info, const Scene& scene, const Image& reg) {
  const auto exp = expected_registration(info, scene, 1.0);
  std::size_t seen = 0;
  std::size_t holes = 0;
  std::size_t wrong = 0;
  double worst = 0.0;
  for (int v = 0; v < info.color.height; ++v) {
    for (int u = 0; u < info.color.width; ++u) {
      const Expected& e = exp[static_cast<std::size_t>(v) * info.color.width + u];
      if (e.kind != Expected::kSeen) continue;
      ++seen;
      const std::uint16_t z = at(reg, u, v);
      if (z == 0) {
        ++holes;
        continue;
      }
      const double err = std::fabs(z - e.z_mm);
      worst = std::max(worst, err);
      if (err > 1.0) ++wrong;
    }
  }
  EXPECT_GT(seen, 1000000U);  // most of the 1920x1080 image
  EXPECT_EQ(holes, 0U);
  EXPECT_EQ(wrong, 0U) << "worst error " << worst << " mm";
}

// ---------------------------------------------------------------------------------------------

TEST(DepthToColor, TiltedPlaneIsRegisteredWithinOneMillimetreAndWithoutHoles) {
  const RgbdCameraInfo info = kinect_info();
  const Scene scene = tilted_plane();
  const Image reg = register_once(info, render_depth(info, scene));
  ASSERT_FALSE(reg.empty());
  EXPECT_EQ(reg.width, 1920);
  EXPECT_EQ(reg.height, 1080);
  EXPECT_EQ(reg.format, PixelFormat::kGray16);
  EXPECT_EQ(reg.frame_id, "color");
  expect_plane_registered(info, scene, reg);
  // The colour image's corners lie outside the depth camera's view: unknown.
  EXPECT_EQ(at(reg, 0, 0), 0);
  EXPECT_EQ(at(reg, 1919, 1079), 0);
}

TEST(DepthToColor, DistortedCamerasStillRegisterAPlaneWithinOneMillimetre) {
  // Kinect-like: strong barrel-type radial distortion in the depth camera, mild in the colour camera.
  RgbdCameraInfo info = kinect_info(0.04, 0.09);
  info.depth.distortion = {0.0905, -0.268, 0.0004, -0.0003, 0.0951};
  info.color.distortion = {0.04, -0.03, 0.0002, 0.0001, 0.0};
  const Scene scene = tilted_plane();
  expect_plane_registered(info, scene, register_once(info, render_depth(info, scene)));
}

TEST(DepthToColor, DistortionK1OnlyRoundTripsAPlane) {
  const RgbdCameraInfo info = kinect_info(0.05, 0.05);
  Scene scene;
  scene.n = cv::Vec3d(0, 0, 1);
  scene.d = 1200;
  expect_plane_registered(info, scene, register_once(info, render_depth(info, scene)));
}

struct BoxScene {
  RgbdCameraInfo info = kinect_info();
  Scene scene;
  BoxScene() {
    scene.n = cv::Vec3d(0, 0, 1);
    scene.d = 2000;
    scene.has_box = true;
    scene.box_min = cv::Vec3d(-200, -150, 1200);
    scene.box_max = cv::Vec3d(200, 150, 2000);
  }
};

TEST(DepthToColor, BoxEdgesLieWhereTheColourCameraSeesThemAndTheShadowStaysEmpty) {
  const BoxScene bs;
  const RgbdCameraInfo& info = bs.info;
  const Image reg = register_once(info, render_depth(info, bs.scene));
  ASSERT_FALSE(reg.empty());
  const auto exp = expected_registration(info, bs.scene, 1.0);
  const int w = info.color.width;
  auto E = [&](int u, int v) -> const Expected& { return exp[static_cast<std::size_t>(v) * w + u]; };

  // Pixels more than 2 px away from a change of what they see read exactly that.
  std::size_t box_px = 0, wall_px = 0, shadow_px = 0, bad = 0;
  for (int v = 2; v < info.color.height - 2; ++v) {
    for (int u = 2; u < w - 2; ++u) {
      const Expected& e = E(u, v);
      bool uniform = true;
      for (int dv = -2; dv <= 2 && uniform; ++dv)
        for (int du = -2; du <= 2 && uniform; ++du) {
          const Expected& f = E(u + du, v + dv);
          uniform = f.kind == e.kind && f.on_box == e.on_box;
        }
      if (!uniform || e.kind == Expected::kOutside) continue;
      const std::uint16_t z = at(reg, u, v);
      if (e.kind == Expected::kShadow) {
        ++shadow_px;
        if (z != 0) ++bad;
      } else {
        ++(e.on_box ? box_px : wall_px);
        if (std::fabs(z - e.z_mm) > 1.0) ++bad;
      }
    }
  }
  EXPECT_GT(box_px, 80000U);
  EXPECT_GT(wall_px, 500000U);
  EXPECT_GT(shadow_px, 3000U);  // ~18 px wide, right of the box (the depth camera is on the left)
  EXPECT_EQ(bad, 0U);

  // Along the middle row: the box's left and right edges and the shadow's far edge, within 2 px.
  const int v = 524;
  auto first = [&](auto pred, int from, int to) {
    for (int u = from; u < to; ++u)
      if (pred(u)) return u;
    return -1;
  };
  const int left_exp = first([&](int u) { return E(u, v).on_box; }, 0, w);
  const int left_got = first([&](int u) { return at(reg, u, v) != 0 && at(reg, u, v) < 1600; }, 0, w);
  const int right_exp = first([&](int u) { return !E(u, v).on_box; }, left_exp, w);
  const int right_got = first([&](int u) { return at(reg, u, v) >= 1600 || at(reg, u, v) == 0; }, left_got, w);
  const int shadow_end_exp = first([&](int u) { return E(u, v).kind == Expected::kSeen; }, right_exp, w);
  const int shadow_end_got = first([&](int u) { return at(reg, u, v) != 0; }, right_got, w);
  ASSERT_GT(left_exp, 0);
  EXPECT_NEAR(left_got, left_exp, 2);
  EXPECT_NEAR(right_got, right_exp, 2);
  EXPECT_NEAR(shadow_end_got, shadow_end_exp, 2);
  EXPECT_GT(shadow_end_exp - right_exp, 10);  // a real shadow, not an edge artefact
  for (int u = right_got; u < shadow_end_got; ++u) EXPECT_EQ(at(reg, u, v), 0) << "u " << u;
}

TEST(DepthToColor, NearerSurfaceWinsWhereBothProjectToTheSamePixels) {
  // Left of the box the depth camera sees wall that the colour camera sees hidden behind the box: those
  // wall points project onto the box's pixels, and the box (nearer) must win.
  const BoxScene bs;
  const RgbdCameraInfo& info = bs.info;
  const Image depth = render_depth(info, bs.scene);
  const Image reg = register_once(info, depth);
  const auto& r = rays(info.depth);
  const cv::Matx33d R = R_CD(info);
  const cv::Vec3d o = t_CD_mm(info);
  std::vector<cv::Point3d> hidden_wall;
  for (int v = 150; v < 260; ++v) {
    for (int u = 0; u < info.depth.width; ++u) {
      const std::uint16_t d = at(depth, u, v);
      if (d < 1900) continue;  // wall only
      const cv::Point2d& p = r[static_cast<std::size_t>(v) * info.depth.width + u];
      const cv::Vec3d P = o + R * cv::Vec3d(p.x * d, p.y * d, d);
      if (const auto s = bs.scene.hit(cv::Vec3d(0, 0, 0), P); s && *s < 1.0 - 1e-3) hidden_wall.emplace_back(P[0], P[1], P[2]);
    }
  }
  ASSERT_GT(hidden_wall.size(), 100U);
  std::vector<cv::Point2d> uv;
  cv::projectPoints(hidden_wall, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K_of(info.color), D_of(info.color), uv);
  std::size_t checked = 0;
  for (const auto& p : uv) {
    const int u = static_cast<int>(std::lround(p.x));
    const int v = static_cast<int>(std::lround(p.y));
    const std::uint16_t z = at(reg, u, v);
    EXPECT_LT(z, 1300) << "wall depth at (" << u << ", " << v << ")";
    EXPECT_GT(z, 1150);
    ++checked;
  }
  EXPECT_GT(checked, 100U);
}

TEST(DepthToColor, DepthJumpParameterDecidesWhatIsJoined) {
  // With a huge threshold the box is joined to the wall: the shadow (here ~7 px: the box is 0.4 m in
  // front of the wall) gets filled by stretched triangles.
  BoxScene bs;
  bs.scene.box_min[2] = 1600;
  const Image depth = render_depth(bs.info, bs.scene);
  const Image strict = register_once(bs.info, depth);
  const Image smeared = register_once(bs.info, depth, "{max_depth_jump_mm: 2000}");
  const int v = 524;
  int zeros_strict = 0, zeros_smeared = 0;
  for (int u = 1000; u < 1300; ++u) {  // the box's right edge is at u ~ 1097
    zeros_strict += at(strict, u, v) == 0;
    zeros_smeared += at(smeared, u, v) == 0;
  }
  EXPECT_GE(zeros_strict, 2);
  EXPECT_EQ(zeros_smeared, 0);
}

TEST(DepthToColor, IdentityTransformAndEqualIntrinsicsReproduceTheInput) {
  RgbdCameraInfo info;
  info.depth = kinect_depth();
  info.color = kinect_depth();
  info.color.frame_id = "color";
  Image depth = Image::allocate(512, 424, PixelFormat::kGray16, "depth");
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> value(600, 4000);
  std::uniform_int_distribution<int> hole(0, 9);
  for (int v = 0; v < 424; ++v) {
    auto* row = reinterpret_cast<std::uint16_t*>(depth.mutable_row(v));
    for (int u = 0; u < 512; ++u) {
      // Smooth patches, random jumps and 10 % holes.
      const int base = 1000 + 10 * (u / 40) + 300 * ((u / 64 + v / 53) % 3);
      row[u] = hole(rng) == 0 ? 0 : static_cast<std::uint16_t>(u % 97 == 0 ? value(rng) : base + (v % 5));
    }
  }
  for (const char* fill : {"{fill: footprint}", "{fill: point}"}) {
    const Image reg = register_once(info, depth, fill);
    ASSERT_EQ(reg.width, 512);
    ASSERT_EQ(reg.height, 424);
    int diff = 0;
    for (int v = 0; v < 424; ++v)
      for (int u = 0; u < 512; ++u) diff += at(reg, u, v) != at(depth, u, v);
    EXPECT_EQ(diff, 0) << fill;
  }
}

TEST(DepthToColor, ThreadsDoNotChangeTheResult) {
  const BoxScene bs;
  const Image depth = render_depth(bs.info, bs.scene);
  const Image one = register_once(bs.info, depth);
  const Image three = register_once(bs.info, depth, "{threads: 3}");
  ASSERT_EQ(one.size_bytes(), three.size_bytes());
  EXPECT_EQ(std::memcmp(one.data(), three.data(), one.size_bytes()), 0);
}

TEST(DepthToColor, PointFillIsSparseAndFootprintFillIsDense) {
  const RgbdCameraInfo info = kinect_info();
  const Image depth = render_depth(info, tilted_plane());
  const Image dense = register_once(info, depth);
  const Image point = register_once(info, depth, "{fill: point}");
  std::size_t n_dense = 0, n_point = 0;
  for (int v = 0; v < 1080; ++v)
    for (int u = 0; u < 1920; ++u) {
      n_dense += at(dense, u, v) != 0;
      n_point += at(point, u, v) != 0;
      if (at(point, u, v) != 0) {
        ASSERT_NEAR(at(point, u, v), at(dense, u, v), 3) << u << ", " << v;
      }
    }
  EXPECT_GT(n_point, 150000U);  // about one colour pixel per depth pixel in view
  EXPECT_LT(n_point, 220000U);
  EXPECT_GT(n_dense, 6 * n_point);
}

TEST(DepthToColor, NoReturnAndOutOfRangeReadingsStayUnknown) {
  const RgbdCameraInfo info = kinect_info();
  Image depth = render_depth(info, tilted_plane());
  // A 40x40 hole of no return, and a 40x40 patch nearer than min_depth_mm.
  for (int v = 100; v < 140; ++v) {
    auto* row = reinterpret_cast<std::uint16_t*>(depth.mutable_row(v));
    for (int u = 100; u < 140; ++u) row[u] = 0;
    for (int u = 300; u < 340; ++u) row[u] = 300;
  }
  const Image reg = register_once(info, depth);
  // Centres of both patches in the colour image (depth ~1.5 m): no depth there.
  const auto project = [&](double u, double v, double z) {
    const auto r = cv::Vec3d((u - info.depth.cx) / info.depth.fx * z, (v - info.depth.cy) / info.depth.fy * z, z);
    const cv::Vec3d P = R_CD(info) * r + t_CD_mm(info);
    return cv::Point(static_cast<int>(std::lround(info.color.fx * P[0] / P[2] + info.color.cx)),
                     static_cast<int>(std::lround(info.color.fy * P[1] / P[2] + info.color.cy)));
  };
  const int z_hole = at(depth, 99, 120);
  for (const cv::Point& p : {project(120, 120, z_hole), project(320, 120, at(depth, 299, 120))}) {
    for (int dv = -40; dv <= 40; ++dv)
      for (int du = -40; du <= 40; ++du) EXPECT_EQ(at(reg, p.x + du, p.y + dv), 0) << p.x + du << ", " << p.y + dv;
  }
  // All zeros in, all zeros out.
  const Image empty = register_once(info, Image::allocate(512, 424, PixelFormat::kGray16, "depth"));
  int nonzero = 0;
  for (int v = 0; v < 1080; ++v)
    for (int u = 0; u < 1920; ++u) nonzero += at(empty, u, v) != 0;
  EXPECT_EQ(nonzero, 0);
}

TEST(DepthToColor, PairsFramesByTimestampAndEmitsOnePerPair) {
  const RgbdCameraInfo info = kinect_info();
  const Image depth = render_depth(info, tilted_plane());
  NodeHarness h("depth_to_color");
  for (int k = 0; k < 3; ++k) {
    h.push("depth", depth, Timestamp(1000 + 33000000LL * k));
    h.push("info", info, Timestamp(1000 + 33000000LL * k));
  }
  ASSERT_EQ(h.run(), pipekit::Status::ok());
  const auto& out = h.outputs("registered");
  ASSERT_EQ(out.size(), 3U);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(out[k].timestamp(), Timestamp(1000 + 33000000LL * k));
}

// ---------------------------------------------------------------------------------------------
// Bad input

std::string run_error(const RgbdCameraInfo& info, const Image& depth) {
  NodeHarness h("depth_to_color");
  h.push("depth", depth, Timestamp(1000));
  h.push("info", info, Timestamp(1000));
  const auto st = h.run();
  EXPECT_TRUE(st.is_error());
  EXPECT_TRUE(h.outputs("registered").empty());
  return st.message();
}

TEST(DepthToColor, RejectsADepthImageThatIsNotGray16) {
  const auto e = run_error(kinect_info(), Image::allocate(512, 424, PixelFormat::kGray8, "depth"));
  EXPECT_THAT(e, HasSubstr("depth_to_color"));
  EXPECT_THAT(e, HasSubstr("depth image is gray8, expected gray16"));
}

TEST(DepthToColor, RejectsADepthImageOfTheWrongSize) {
  const auto e = run_error(kinect_info(), Image::allocate(640, 480, PixelFormat::kGray16, "depth"));
  EXPECT_THAT(e, HasSubstr("depth image is 640x480 but info.depth is 512x424"));
}

TEST(DepthToColor, RejectsCamerasWithoutAFocalLength) {
  RgbdCameraInfo info = kinect_info();
  info.depth.fx = 0.0;
  EXPECT_THAT(run_error(info, Image::allocate(512, 424, PixelFormat::kGray16)),
              HasSubstr("info.depth.fx is 0: must be > 0"));
  info = kinect_info();
  info.color.fy = -3.0;
  EXPECT_THAT(run_error(info, Image::allocate(512, 424, PixelFormat::kGray16)),
              HasSubstr("info.color.fy is -3: must be > 0"));
  info = kinect_info();
  info.color.fx = std::nan("");
  EXPECT_THAT(run_error(info, Image::allocate(512, 424, PixelFormat::kGray16)),
              HasSubstr("info.color.fx is nan: must be > 0"));
}

TEST(DepthToColor, RejectsANonFiniteTransform) {
  RgbdCameraInfo info = kinect_info();
  info.X_CD.position_m.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(run_error(info, Image::allocate(512, 424, PixelFormat::kGray16)), HasSubstr("info.X_CD is not finite"));
  info = kinect_info();
  info.X_CD.orientation.x = std::numeric_limits<double>::infinity();
  EXPECT_THAT(run_error(info, Image::allocate(512, 424, PixelFormat::kGray16)), HasSubstr("info.X_CD is not finite"));
  info = kinect_info();
  info.X_CD.orientation = {0, 0, 0, 0};
  EXPECT_THAT(run_error(info, Image::allocate(512, 424, PixelFormat::kGray16)),
              HasSubstr("info.X_CD has a zero quaternion"));
}

TEST(DepthToColor, RejectsOtherBadCameras) {
  RgbdCameraInfo info = kinect_info();
  info.color.width = 0;
  EXPECT_THAT(run_error(info, Image::allocate(512, 424, PixelFormat::kGray16)),
              HasSubstr("info.color is 0x1080: each side must be 1 ... 16384 px"));
  info = kinect_info();
  info.depth.distortion[1] = std::numeric_limits<double>::infinity();
  EXPECT_THAT(run_error(info, Image::allocate(512, 424, PixelFormat::kGray16)),
              HasSubstr("info.depth.distortion has a non-finite coefficient"));
  info = kinect_info();
  info.depth_unit_m = 0.0;
  EXPECT_THAT(run_error(info, Image::allocate(512, 424, PixelFormat::kGray16)),
              HasSubstr("info.depth_unit_m is 0: must be > 0"));
}

std::string configure_error(const std::string& params) {
  try {
    NodeHarness h("depth_to_color", params);
    h.push("depth", Image::allocate(512, 424, PixelFormat::kGray16, "depth"), Timestamp(1000));
    h.push("info", kinect_info(), Timestamp(1000));
    const auto st = h.run();
    EXPECT_TRUE(st.is_error()) << params;
    return st.message();
  } catch (const std::exception& e) {
    return e.what();
  }
}

TEST(DepthToColor, RejectsBadParameters) {
  EXPECT_THAT(configure_error("{min_depth_mm: 900, max_depth_mm: 800}"),
              HasSubstr("max_depth_mm must be greater than min_depth_mm (900)"));
  EXPECT_THAT(configure_error("{max_depth_mm: 70000}"), HasSubstr("max_depth_mm must be at most 65535"));
  EXPECT_THAT(configure_error("{fill: splat}"), HasSubstr("fill"));
  EXPECT_THAT(configure_error("{max_depth_jump_mm: -1}"), HasSubstr("max_depth_jump_mm"));
  EXPECT_THAT(configure_error("{threads: 0}"), HasSubstr("threads"));
}

// ---------------------------------------------------------------------------------------------
// The ray table is built once per cameras

TEST(DepthRegistration, BuildsTheRayTableOnlyWhenTheCamerasChange) {
  pipekit::depth::DepthRegistration reg;
  RgbdCameraInfo info = kinect_info();
  const Image depth = render_depth(info, tilted_plane());
  const pipekit::depth::RegistrationOptions options;
  for (int k = 0; k < 3; ++k) {
    reg.set_cameras(info);
    Image out = Image::allocate(1920, 1080, PixelFormat::kGray16, "color");
    reg.register_depth(depth, options, out);
  }
  EXPECT_EQ(reg.table_builds(), 1U);
  info.depth.cx += 0.5;
  reg.set_cameras(info);
  EXPECT_EQ(reg.table_builds(), 2U);
  reg.set_cameras(info);
  EXPECT_EQ(reg.table_builds(), 2U);
  info.X_CD.position_m.x = -0.05;
  reg.set_cameras(info);
  EXPECT_EQ(reg.table_builds(), 3U);
  info.depth.fx = 0;
  EXPECT_THROW(reg.set_cameras(info), std::invalid_argument);
  EXPECT_EQ(reg.table_builds(), 3U);
}

}  // namespace
