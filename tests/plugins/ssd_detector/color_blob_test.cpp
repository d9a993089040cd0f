// color_blob_detector on rendered frames of the simulated cell (sim_world + sim_kinect), against the
// frame's ground truth.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "harness_util.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::ssd {
namespace {

using pipekit::test_support::ran_ok;
using pipekit::testing::HarnessOptions;
using pipekit::testing::NodeHarness;
using ::testing::HasSubstr;

std::string source(const std::string& rel) { return std::string(PIPEKIT_SOURCE_DIR) + "/" + rel; }

float iou(const BoxPx& a, const BoxPx& b) {
  const float iw = std::min(a.x2, b.x2) - std::max(a.x1, b.x1);
  const float ih = std::min(a.y2, b.y2) - std::max(a.y1, b.y1);
  if (iw <= 0 || ih <= 0) return 0;
  const float i = iw * ih;
  return i / (a.width() * a.height() + b.width() * b.height() - i);
}

struct Frame {
  Image color;
  GroundTruth truth;
};

Frame render(const std::string& placement) {
  HarnessOptions o;
  o.resources_yaml = "{world: {type: sim_world, params: {scene: " + source("configs/scenes/paper.yaml") + ", " + placement + "}}}";
  NodeHarness h("sim_kinect", "{camera: " + source("configs/cameras/kinect_v2_sim.yaml") + ", frames: 1, seed: 5}", o);
  const Status s = h.run();
  EXPECT_TRUE(ran_ok(s));
  return {h.values<Image>("color").at(0), h.values<GroundTruth>("ground_truth").at(0)};
}

Detections detect(const Image& im, const std::string& yaml = "{}") {
  NodeHarness h("color_blob_detector", yaml);
  h.push("image", im, Timestamp(42));
  EXPECT_TRUE(ran_ok(h.run()));
  EXPECT_EQ(h.outputs("detections").size(), 1U);
  return h.outputs("detections").empty() ? Detections{} : h.values<Detections>("detections")[0];
}

struct Score {
  int objects = 0;  ///< well-visible objects in the truth
  int found = 0;    ///< ... with a detection of IoU >= 0.5
  int named = 0;    ///< ... of the right class
  std::string report;  ///< what was detected and matched, for failure messages
};

Score score(const Frame& f, const Detections& d) {
  Score s;
  char line[200];
  for (const Detection& det : d.items) {
    std::snprintf(line, sizeof line, "  detected %-20s [%4.0f %4.0f %4.0f %4.0f] %.2f\n", det.label.c_str(), det.box.x1,
                  det.box.y1, det.box.x2, det.box.y2, det.score);
    s.report += line;
  }
  for (const GroundTruthObject& g : f.truth.objects) {
    if (g.visible_fraction < 0.8) continue;
    ++s.objects;
    float best = 0;
    const Detection* match = nullptr;
    for (const Detection& det : d.items) {
      const float v = iou(det.box, g.box);
      if (v > best) best = v, match = &det;
    }
    std::snprintf(line, sizeof line, "  truth %-20s [%4.0f %4.0f %4.0f %4.0f] visible %.2f: best IoU %.2f%s%s\n",
                  g.label.c_str(), g.box.x1, g.box.y1, g.box.x2, g.box.y2, g.visible_fraction, best,
                  match != nullptr ? " as " : "", match != nullptr ? match->label.c_str() : "");
    s.report += line;
    if (best >= 0.5F) {
      ++s.found;
      if (match->class_id == g.class_id) ++s.named;
    }
  }
  return s;
}

TEST(ColorBlobDetector, FindsAndNamesObjectsStandingApart) {
  // Five objects at least 0.10 m apart on the table: apart in the image too. All five are found with
  // IoU >= 0.5 and named right (over seeds 1 ... 6 of this placement: 23 of 26 found, 21 named right;
  // see docs/detector.md).
  const Frame f = render("placement: random, count: [5], min_gap_m: 0.10, seed: 3");
  const Detections d = detect(f.color);
  EXPECT_EQ(d.frame_id, f.color.frame_id);
  EXPECT_EQ(d.image_width, 1920);
  EXPECT_EQ(d.image_height, 1080);
  const Score s = score(f, d);
  EXPECT_EQ(s.objects, 5) << s.report;
  EXPECT_EQ(s.found, 5) << s.report;
  EXPECT_EQ(s.named, 5) << s.report;
}

TEST(ColorBlobDetector, RoiAndClassesRestrictTheSearch) {
  const Frame f = render("placement: paper_position, object: 1, position: 2");
  const Detections all = detect(f.color);
  const Score s = score(f, all);
  EXPECT_EQ(s.found, 1) << s.report;
  EXPECT_EQ(s.named, 1) << s.report;
  ASSERT_EQ(all.items.size(), 1U);
  EXPECT_EQ(all.items[0].label, "pepsi_can");
  // A roi that holds the object finds the same box; one away from it finds nothing.
  const BoxPx b = all.items[0].box;
  const std::string roi = "[" + std::to_string(static_cast<int>(b.x1) - 100) + ", " + std::to_string(static_cast<int>(b.y1) - 100) +
                          ", 400, 400]";
  const Detections in_roi = detect(f.color, "{roi: " + roi + "}");
  ASSERT_EQ(in_roi.items.size(), 1U);
  EXPECT_NEAR(in_roi.items[0].box.x1, b.x1, 2.0);
  EXPECT_NEAR(in_roi.items[0].box.y2, b.y2, 2.0);
  EXPECT_TRUE(detect(f.color, "{roi: [0, 0, 200, 200]}").items.empty());
  EXPECT_EQ(detect(f.color, "{classes: [pepsi_can]}").items.size(), 1U);
  EXPECT_TRUE(detect(f.color, "{classes: [coke_can]}").items.empty());
}

// A synthetic table: the cover's colour, with coloured rectangles on it.
Image table_with(const std::vector<std::array<int, 4>>& rects) {
  Image im = Image::allocate(640, 360, PixelFormat::kBgr8, "color");
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      std::uint8_t* p = im.mutable_row(y) + 3 * x;
      p[0] = 222, p[1] = 199, p[2] = 161;
      for (const auto& r : rects)
        if (x >= r[0] && x < r[0] + r[2] && y >= r[1] && y < r[1] + r[3]) p[0] = 40, p[1] = 40, p[2] = 200;
    }
  return im;
}

TEST(ColorBlobDetector, ObjectsThatTouchInTheImageBecomeOneBox) {
  // The known limit: two objects apart give two boxes; touching, one box around both.
  const Detections apart = detect(table_with({{100, 100, 40, 80}, {200, 100, 40, 80}}), "{max_distance: 1000}");
  ASSERT_EQ(apart.items.size(), 2U);
  const Detections touching = detect(table_with({{100, 100, 40, 80}, {140, 120, 40, 80}}), "{max_distance: 1000}");
  ASSERT_EQ(touching.items.size(), 1U);
  EXPECT_FLOAT_EQ(touching.items[0].box.x1, 100.0F);
  EXPECT_FLOAT_EQ(touching.items[0].box.x2, 180.0F);
  EXPECT_FLOAT_EQ(touching.items[0].box.y2, 200.0F);
  // With the default max_distance, a blob unlike every class (flat red-blue paint) is dropped.
  EXPECT_TRUE(detect(table_with({{100, 100, 40, 80}})).items.empty());
}

TEST(ColorBlobDetector, Errors) {
  const auto error_of = [](const std::string& yaml, const Image& im) {
    try {
      NodeHarness h("color_blob_detector", yaml);
      h.push("image", im, Timestamp(1));
      const Status s = h.run();
      return s.is_error() ? s.message() : std::string();
    } catch (const Error& e) {
      return std::string(e.what());
    }
  };
  const Image bgr = Image::allocate(64, 48, PixelFormat::kBgr8);
  EXPECT_EQ(error_of("{}", Image::allocate(64, 48, PixelFormat::kGray8)),
            "<harness>: error: node 'node' (color_blob_detector): process() failed: input image is gray8; color_blob_detector takes bgr8 or rgb8");
  EXPECT_THAT(error_of("{stats: /nonexistent/stats.yaml}", bgr),
              HasSubstr("parameter 'stats': file '/nonexistent/stats.yaml' does not exist"));
  EXPECT_THAT(error_of("{classes: [spaceship]}", bgr), HasSubstr("parameter 'classes': 'spaceship' is not a class of"));
  EXPECT_THAT(error_of("{roi: [10, 10, 64, 48]}", bgr), HasSubstr("roi [10, 10, 64, 48] does not fit in the 64 x 48 input image"));
  const std::string f = (std::filesystem::temp_directory_path() / ("blob_stats_" + std::to_string(::getpid()) + ".yaml")).string();
  std::ofstream(f) << "table: {bgr: [1, 2, 3], hue_tol_deg: 10, sat_tol: 0.1, min_value: 0.3}\ndownscale: 2\nopen_px: 1\n"
                      "classes:\n  - {id: 1, label: a, samples: 3, mean: [1, 2, 3], stddev: [1, 1, 1, 1, 1, 1, 1]}\n";
  EXPECT_THAT(error_of("{stats: " + f + "}", bgr), HasSubstr(f + ":5: class 1 (a): 'mean' needs 7 values, has 3"));
  std::filesystem::remove(f);
  // An empty table: no blobs, an empty list.
  EXPECT_TRUE(error_of("{}", bgr).empty());
}

}  // namespace
}  // namespace pipekit::ssd
