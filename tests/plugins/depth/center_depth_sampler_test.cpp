#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "pipekit/testing/harness.hpp"
#include "pipekit/types/camera.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::depth::test {
namespace {

using ::testing::HasSubstr;
using pipekit::testing::NodeHarness;

RgbdCameraInfo info(double k1 = 0.0) {
  RgbdCameraInfo i;
  i.color = {"color", 1920, 1080, 1059.4, 1068.3, 965.24, 523.77, {k1, 0, 0, 0, 0}};
  i.depth = {"depth", 512, 424, 365.5, 365.5, 254.9, 205.4, {}};
  i.depth_unit_m = 0.001;
  return i;
}

Image plane(std::uint16_t mm, int w = 1920, int h = 1080) {
  Image im = Image::allocate(w, h, PixelFormat::kGray16, "color");
  for (int y = 0; y < h; ++y) {
    auto* row = reinterpret_cast<std::uint16_t*>(im.mutable_row(y));
    for (int x = 0; x < w; ++x) row[x] = mm;
  }
  return im;
}

void set(Image& im, int x, int y, std::uint16_t mm) { reinterpret_cast<std::uint16_t*>(im.mutable_row(y))[x] = mm; }

Detection box(float x1, float y1, float x2, float y2) {
  Detection d;
  d.class_id = 1;
  d.label = "pepsi_can";
  d.score = 0.9F;
  d.box = {x1, y1, x2, y2};
  return d;
}

Detections detections(std::vector<Detection> items) {
  Detections d;
  d.frame_id = "color";
  d.image_width = 1920;
  d.image_height = 1080;
  d.items = std::move(items);
  return d;
}

struct Sampled {
  Status status;
  ObjectSamples samples;
};

Sampled sample(const Detections& d, const Image& depth, const RgbdCameraInfo& i, const std::string& params = "{}") {
  NodeHarness h("center_depth_sampler", params);
  h.push("detections", d, Timestamp(7));
  h.push("depth", depth, Timestamp(7));
  h.push("info", i, Timestamp(7));
  Sampled r;
  r.status = h.run();
  if (r.status.is_ok()) r.samples = h.values<ObjectSamples>("samples").at(0);
  return r;
}

TEST(CenterDepthSampler, BackProjectsTheBoxCentreAtItsDepth) {
  // Box over pixels 1000 ... 1019 x 600 ... 639: its centre is pixel (1009.5, 619.5).
  const Sampled r = sample(detections({box(1000, 600, 1020, 640)}), plane(1200), info());
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  ASSERT_EQ(r.samples.items.size(), 1u);
  const ObjectSample& s = r.samples.items[0];
  EXPECT_EQ(s.quality, SampleQuality::kGood);
  EXPECT_EQ(s.points, 25);
  EXPECT_NEAR(s.p_C.z, 1.2, 1e-12);
  EXPECT_NEAR(s.p_C.x, (1009.5 - 965.24) / 1059.4 * 1.2, 1e-12);
  EXPECT_NEAR(s.p_C.y, (619.5 - 523.77) / 1068.3 * 1.2, 1e-12);
  EXPECT_TRUE(std::isnan(s.top_height_m));
  EXPECT_EQ(s.detection.label, "pepsi_can");
  EXPECT_EQ(r.samples.frame_id, "color");
}

TEST(CenterDepthSampler, TheMedianIgnoresFlyingPixelsAndHoles) {
  Image d = plane(1200);
  // Around the centre (1010, 620) of the window: three flying pixels far behind, two holes.
  set(d, 1008, 618, 2500);
  set(d, 1009, 619, 3100);
  set(d, 1012, 622, 900);
  set(d, 1010, 620, 0);
  set(d, 1011, 620, 0);
  const Sampled r = sample(detections({box(1001, 611, 1020, 630)}), d, info());
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  EXPECT_EQ(r.samples.items[0].points, 23);
  EXPECT_NEAR(r.samples.items[0].p_C.z, 1.2, 1e-12);
}

TEST(CenterDepthSampler, FlagsBoxesWithoutEnoughDepth) {
  Image d = plane(0);
  set(d, 500, 500, 1300);
  set(d, 501, 500, 1310);
  const Sampled r = sample(detections({box(491, 491, 510, 510), box(100, 100, 140, 140)}), d, info());
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  const ObjectSample& few = r.samples.items[0];
  EXPECT_EQ(few.quality, SampleQuality::kFewPoints);
  EXPECT_EQ(few.points, 2);
  EXPECT_NEAR(few.p_C.z, 1.305, 1e-12);
  EXPECT_EQ(few.reason, "2 valid depth pixels at the box centre, fewer than 5");
  const ObjectSample& none = r.samples.items[1];
  EXPECT_EQ(none.quality, SampleQuality::kNoDepth);
  EXPECT_EQ(none.reason, "no valid depth in the 5 px window at the box centre");
  EXPECT_FALSE(has_position(none.quality));
}

TEST(CenterDepthSampler, IgnoresReturnsOutsideTheRange) {
  const Sampled r = sample(detections({box(100, 100, 140, 140)}), plane(400), info());
  ASSERT_EQ(r.status, pipekit::Status::ok());
  EXPECT_EQ(r.samples.items[0].quality, SampleQuality::kNoDepth);
  const Sampled r2 = sample(detections({box(100, 100, 140, 140)}), plane(400), info(), "{min_depth_mm: 300}");
  EXPECT_EQ(r2.samples.items[0].quality, SampleQuality::kGood);
}

TEST(CenterDepthSampler, FlagsBoxesOutsideTheImage) {
  const Sampled r = sample(detections({box(1900, 100, 1930, 140), box(10, 10, 5, 20)}), plane(1200), info());
  ASSERT_EQ(r.status, pipekit::Status::ok());
  EXPECT_EQ(r.samples.items[0].quality, SampleQuality::kOutsideImage);
  EXPECT_THAT(r.samples.items[0].reason, HasSubstr("is not inside the 1920x1080 image"));
  EXPECT_EQ(r.samples.items[1].quality, SampleQuality::kOutsideImage);
}

TEST(CenterDepthSampler, UndoesTheColourCamerasDistortion) {
  // A point seen through k1 = 0.1: project it with the forward model, sample there, get it back.
  const RgbdCameraInfo i = info(0.1);
  const double X = -0.35, Y = 0.22, Z = 1.1;
  const double x = X / Z, y = Y / Z, r2 = x * x + y * y, radial = 1 + 0.1 * r2;
  const double u = i.color.fx * x * radial + i.color.cx;
  const double v = i.color.fy * y * radial + i.color.cy;
  // A 1-px box centred on (u, v) in the camera's pixel-centre convention.
  const auto bu = static_cast<float>(u + 0.5), bv = static_cast<float>(v + 0.5);
  const Sampled r = sample(detections({box(bu - 0.5F, bv - 0.5F, bu + 0.5F, bv + 0.5F)}), plane(1100), i, "{min_valid: 1}");
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  const ObjectSample& s = r.samples.items[0];
  // float boxes hold u to ~6e-5 px: ~6e-8 m at this distance.
  EXPECT_NEAR(s.p_C.x, X, 1e-6);
  EXPECT_NEAR(s.p_C.y, Y, 1e-6);
  EXPECT_NEAR(s.p_C.z, Z, 1e-12);
}

TEST(CenterDepthSampler, RefusesDepthThatIsNotRegisteredToTheColourCamera) {
  const Sampled r = sample(detections({box(10, 10, 20, 20)}), plane(1200, 512, 424), info());
  ASSERT_FALSE(r.status.is_ok());
  EXPECT_THAT(r.status.message(),
              HasSubstr("depth is 512x424, but the colour camera is 1920x1080: register it to the colour camera first"));
  Image rgb = Image::allocate(1920, 1080, PixelFormat::kBgr8);
  const Sampled r2 = sample(detections({}), rgb, info());
  EXPECT_THAT(r2.status.message(), HasSubstr("depth must be gray16, got bgr8"));
}

TEST(CenterDepthSampler, RefusesAnEvenWindow) {
  const Sampled r = sample(detections({}), plane(1200), info(), "{window_px: 4}");
  ASSERT_FALSE(r.status.is_ok());
  EXPECT_THAT(r.status.message(), HasSubstr("parameter 'window_px': must be odd"));
}

}  // namespace
}  // namespace pipekit::depth::test
