#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "harness_util.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/image.hpp"

namespace pipekit::core::test {
using namespace pipekit::test_support;
namespace {

using ::testing::HasSubstr;
using testing::NodeHarness;

bool same_pixels(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.format != b.format) return false;
  const std::size_t row_bytes = static_cast<std::size_t>(a.width) * bytes_per_pixel(a.format);
  for (int y = 0; y < a.height; ++y)
    if (std::memcmp(a.row(y), b.row(y), row_bytes) != 0) return false;
  return true;
}

std::vector<Image> run_source(NodeHarness& h) {
  EXPECT_TRUE(ran_ok(h.run()));
  return h.values<Image>("image");
}

TEST(ImageSource, EmitsCountFramesOfTheRequestedSize) {
  NodeHarness h("image_source", "{width: 64, height: 48, count: 3, frame_id: left}");
  const std::vector<Image> frames = run_source(h);
  ASSERT_EQ(frames.size(), 3U);
  for (const Image& im : frames) {
    EXPECT_EQ(im.width, 64);
    EXPECT_EQ(im.height, 48);
    EXPECT_EQ(im.format, PixelFormat::kBgr8);
    EXPECT_EQ(im.stride, 64U * 3U);
    EXPECT_EQ(im.frame_id, "left");
    ASSERT_FALSE(im.empty());
  }
}

TEST(ImageSource, DefaultsTo640x480FromTheCamera) {
  NodeHarness h("image_source", "{count: 1}");
  const std::vector<Image> frames = run_source(h);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0].width, 640);
  EXPECT_EQ(frames[0].height, 480);
  EXPECT_EQ(frames[0].frame_id, "camera");
}

TEST(ImageSource, IsDeterministic) {
  NodeHarness ha("image_source", "{width: 97, height: 31, count: 4}");
  const std::vector<Image> a = run_source(ha);
  NodeHarness hb("image_source", "{width: 97, height: 31, count: 4}");
  const std::vector<Image> b = run_source(hb);
  ASSERT_EQ(a.size(), 4U);
  ASSERT_EQ(b.size(), 4U);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_pixels(a[i], b[i])) << "frame " << i;
}

TEST(ImageSource, ConsecutiveFramesDifferAndOwnTheirBuffers) {
  NodeHarness h("image_source", "{width: 80, height: 60, count: 3}");
  const std::vector<Image> frames = run_source(h);
  ASSERT_EQ(frames.size(), 3U);
  EXPECT_FALSE(same_pixels(frames[0], frames[1]));
  EXPECT_FALSE(same_pixels(frames[1], frames[2]));
  // An emitted image is immutable: the source must not paint the next frame into it.
  EXPECT_NE(frames[0].buffer.get(), frames[1].buffer.get());
  EXPECT_NE(frames[1].buffer.get(), frames[2].buffer.get());
}

TEST(ImageSource, HandlesOnePixelFrames) {
  NodeHarness h("image_source", "{width: 1, height: 1, count: 2}");
  const std::vector<Image> frames = run_source(h);
  ASSERT_EQ(frames.size(), 2U);
  EXPECT_EQ(frames[0].size_bytes(), 3U);
}

TEST(ImageSource, PacedFramesAreSpacedByThePeriod) {
  NodeHarness h("image_source", "{width: 8, height: 8, count: 4, rate_hz: 25}");
  ASSERT_TRUE(ran_ok(h.run()));
  const std::vector<std::int64_t> ts = timestamps_ns(h.outputs("image"));
  ASSERT_EQ(ts.size(), 4U);
  for (std::size_t i = 1; i < ts.size(); ++i) EXPECT_EQ(ts[i] - ts[i - 1], 40'000'000) << "frame " << i;
}

TEST(ImageSource, RejectsSizesOutsideTheRange) {
  EXPECT_THAT(configure_error("image_source", "{width: 0}"), HasSubstr("width"));
  EXPECT_THAT(configure_error("image_source", "{height: 16385}"), HasSubstr("height"));
}

}  // namespace
}  // namespace pipekit::core::test
