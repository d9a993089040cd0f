#include "pipekit_dataset/augmentation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace pipekit::dataset {

std::vector<Variant> make_variants(const std::vector<double>& angles_deg, bool noise, bool blur) {
  std::vector<double> angles{0.0};
  angles.insert(angles.end(), angles_deg.begin(), angles_deg.end());
  std::vector<Variant> out;
  for (const double a : angles) {
    const std::string rot = a == 0.0 ? std::string() : "_r" + angle_tag(a);
    out.push_back({a, Variant::Effect::kPlain, rot});
    if (noise) out.push_back({a, Variant::Effect::kNoise, rot + "_noise"});
    if (blur) out.push_back({a, Variant::Effect::kBlur, rot + "_blur"});
  }
  return out;
}

std::string angle_tag(double angle_deg) {
  char text[32];
  std::snprintf(text, sizeof text, "%+g", angle_deg);
  return text;
}

cv::Matx23d rotation_about_centre(int width, int height, double angle_deg) {
  // Pixel centres are at integer coordinates in OpenCV's warps, so the middle of the image is at
  // ((w - 1) / 2, (h - 1) / 2).
  const cv::Point2f centre(0.5F * static_cast<float>(width - 1), 0.5F * static_cast<float>(height - 1));
  const cv::Mat m = cv::getRotationMatrix2D(centre, angle_deg, 1.0);
  cv::Matx23d M;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = m.at<double>(r, c);
  return M;
}

void rotate_image(const cv::Mat& src, const cv::Matx23d& M, cv::Mat& dst) {
  cv::warpAffine(src, dst, cv::Mat(M), src.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
}

cv::Mat rotate_labels(const cv::Mat& labels, const cv::Matx23d& M) {
  cv::Mat out;
  cv::warpAffine(labels, out, cv::Mat(M), labels.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return out;
}

BoxPx rotate_box(const BoxPx& box, const cv::Matx23d& M) {
  // The box's outline in OpenCV's coordinates (pixel centres at integers): its edges are half a
  // pixel outside the centres of its first and last pixels.
  const double xs[2] = {box.x1 - 0.5, box.x2 - 0.5};
  const double ys[2] = {box.y1 - 0.5, box.y2 - 0.5};
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  for (const double x : xs)
    for (const double y : ys) {
      const double u = M(0, 0) * x + M(0, 1) * y + M(0, 2);
      const double v = M(1, 0) * x + M(1, 1) * y + M(1, 2);
      lo_x = std::min(lo_x, u);
      hi_x = std::max(hi_x, u);
      lo_y = std::min(lo_y, v);
      hi_y = std::max(hi_y, v);
    }
  return {static_cast<float>(lo_x + 0.5), static_cast<float>(lo_y + 0.5), static_cast<float>(hi_x + 0.5),
          static_cast<float>(hi_y + 0.5)};
}

namespace {

using Polygon = std::vector<cv::Point2d>;

// One step of Sutherland-Hodgman: the part of `in` where inside(p) holds, `cut` giving the point
// where the edge from a to b crosses the boundary.
template <class Inside, class Cut>
Polygon clip_polygon(const Polygon& in, Inside inside, Cut cut) {
  Polygon out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const cv::Point2d& a = in[i];
    const cv::Point2d& b = in[(i + 1) % in.size()];
    const bool ia = inside(a);
    const bool ib = inside(b);
    if (ia) out.push_back(a);
    if (ia != ib) out.push_back(cut(a, b));
  }
  return out;
}

double polygon_area(const Polygon& p) {
  double twice = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const cv::Point2d& a = p[i];
    const cv::Point2d& b = p[(i + 1) % p.size()];
    twice += a.x * b.y - b.x * a.y;
  }
  return 0.5 * std::abs(twice);
}

}  // namespace

std::optional<ClippedBox> rotate_and_clip_box(const BoxPx& box, const cv::Matx23d& M, int width, int height) {
  // The outline in BoxPx coordinates (edges at 0 and width): through OpenCV's pixel-centre
  // coordinates and back.
  const auto map = [&M](double x, double y) {
    const double u = x - 0.5;
    const double v = y - 0.5;
    return cv::Point2d(M(0, 0) * u + M(0, 1) * v + M(0, 2) + 0.5, M(1, 0) * u + M(1, 1) * v + M(1, 2) + 0.5);
  };
  Polygon p = {map(box.x1, box.y1), map(box.x2, box.y1), map(box.x2, box.y2), map(box.x1, box.y2)};
  const double whole = polygon_area(p);
  const double w = width;
  const double h = height;
  const auto at_x = [](double x) {
    return [x](const cv::Point2d& a, const cv::Point2d& b) {
      return cv::Point2d(x, a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x));
    };
  };
  const auto at_y = [](double y) {
    return [y](const cv::Point2d& a, const cv::Point2d& b) {
      return cv::Point2d(a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y), y);
    };
  };
  p = clip_polygon(p, [](const cv::Point2d& q) { return q.x >= 0.0; }, at_x(0.0));
  p = clip_polygon(p, [w](const cv::Point2d& q) { return q.x <= w; }, at_x(w));
  p = clip_polygon(p, [](const cv::Point2d& q) { return q.y >= 0.0; }, at_y(0.0));
  p = clip_polygon(p, [h](const cv::Point2d& q) { return q.y <= h; }, at_y(h));
  if (p.size() < 3) return std::nullopt;
  double lo_x = w, lo_y = h, hi_x = 0.0, hi_y = 0.0;
  for (const cv::Point2d& q : p) {
    lo_x = std::min(lo_x, q.x);
    hi_x = std::max(hi_x, q.x);
    lo_y = std::min(lo_y, q.y);
    hi_y = std::max(hi_y, q.y);
  }
  ClippedBox out;
  out.box = {static_cast<float>(std::clamp(lo_x, 0.0, w)), static_cast<float>(std::clamp(lo_y, 0.0, h)),
             static_cast<float>(std::clamp(hi_x, 0.0, w)), static_cast<float>(std::clamp(hi_y, 0.0, h))};
  if (!(out.box.x2 > out.box.x1) || !(out.box.y2 > out.box.y1)) return std::nullopt;
  out.kept_fraction = whole > 0 ? std::min(1.0, polygon_area(p) / whole) : 0.0;
  return out;
}

std::optional<BoxPx> clip_box(const BoxPx& box, int width, int height) {
  BoxPx b;
  b.x1 = std::clamp(box.x1, 0.0F, static_cast<float>(width));
  b.x2 = std::clamp(box.x2, 0.0F, static_cast<float>(width));
  b.y1 = std::clamp(box.y1, 0.0F, static_cast<float>(height));
  b.y2 = std::clamp(box.y2, 0.0F, static_cast<float>(height));
  if (!(b.x2 > b.x1) || !(b.y2 > b.y1)) return std::nullopt;
  return b;
}

bool boxes_from_mask(const cv::Mat& mask, std::size_t count, MaskBoxes& out, int& bad_value) {
  CV_Assert(mask.type() == CV_16UC1);
  struct Extent {
    int x1 = 1 << 30, y1 = 1 << 30, x2 = -1, y2 = -1;
    std::int64_t n = 0;
  };
  std::vector<Extent> ext(count + 1);
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint16_t* row = mask.ptr<std::uint16_t>(y);
    for (int x = 0; x < mask.cols; ++x) {
      const std::uint16_t v = row[x];
      if (v == 0) continue;
      if (v > count) {
        bad_value = v;
        return false;
      }
      Extent& e = ext[v];
      e.x1 = std::min(e.x1, x);
      e.x2 = std::max(e.x2, x);
      e.y1 = std::min(e.y1, y);
      e.y2 = std::max(e.y2, y);
      ++e.n;
    }
  }
  out.boxes.assign(count, BoxPx{});
  out.pixels.assign(count, 0);
  for (std::size_t k = 0; k < count; ++k) {
    const Extent& e = ext[k + 1];
    if (e.n == 0) continue;
    out.boxes[k] = {static_cast<float>(e.x1), static_cast<float>(e.y1), static_cast<float>(e.x2 + 1),
                    static_cast<float>(e.y2 + 1)};
    out.pixels[k] = e.n;
  }
  return true;
}

void add_gaussian_noise(const cv::Mat& src, double sigma, std::uint64_t seed, cv::Mat& dst) {
  CV_Assert(src.depth() == CV_8U);
  // Integer noise: rounding it here or rounding the sum later adds the same 1/12 to the variance.
  cv::Mat noise(src.size(), CV_MAKETYPE(CV_16S, src.channels()));
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
  cv::add(src, noise, dst, cv::noArray(), src.type());
}

void gaussian_blur(const cv::Mat& src, int kernel_px, double sigma_px, cv::Mat& dst) {
  cv::GaussianBlur(src, dst, cv::Size(kernel_px, kernel_px), sigma_px, sigma_px, cv::BORDER_REFLECT_101);
}

std::uint64_t hash64(std::string_view text, std::uint64_t seed) {
  std::uint64_t h = 0xcbf29ce484222325ULL ^ (seed * 0x9e3779b97f4a7c15ULL);
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  // splitmix64's finaliser: FNV's low bits are weak on their own.
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  return h;
}

std::uint64_t seed_for(std::uint64_t seed, std::string_view name) { return hash64(name, seed); }

}  // namespace pipekit::dataset
