#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "pipekit_dataset/augmentation.hpp"
#include "test_util.hpp"

namespace pipekit::dataset::test {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::NodeHarness;

constexpr int kW = 320;
constexpr int kH = 240;
const cv::Scalar kGrey(100, 100, 100);
const cv::Scalar kRed(0, 0, 255);
const cv::Scalar kGreen(0, 255, 0);

/// The tight box of the pixels whose channel `c` is past the midpoint between the background (100)
/// and the full colour (255): the rectangle as the rotated image shows it. nullopt if none.
std::optional<BoxPx> box_of_channel(const Image& im, int c) {
  const cv::Mat m = as_mat(im);
  int x1 = kW, y1 = kH, x2 = -1, y2 = -1;
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) {
      const cv::Vec3b px = m.at<cv::Vec3b>(y, x);
      const int other = c == 2 ? px[1] : px[2];
      if (px[c] > 177 && other < 60) {
        x1 = std::min(x1, x);
        x2 = std::max(x2, x);
        y1 = std::min(y1, y);
        y2 = std::max(y2, y);
      }
    }
  if (x2 < 0) return std::nullopt;
  return BoxPx{static_cast<float>(x1), static_cast<float>(y1), static_cast<float>(x2 + 1), static_cast<float>(y2 + 1)};
}

std::string text_of(const BoxPx& b) {
  return "[" + std::to_string(b.x1) + ", " + std::to_string(b.y1) + ", " + std::to_string(b.x2) + ", " +
         std::to_string(b.y2) + "]";
}

void expect_near(const BoxPx& got, const BoxPx& want, float tolerance_px) {
  EXPECT_NEAR(got.x1, want.x1, tolerance_px) << text_of(got) << " vs " << text_of(want);
  EXPECT_NEAR(got.y1, want.y1, tolerance_px) << text_of(got) << " vs " << text_of(want);
  EXPECT_NEAR(got.x2, want.x2, tolerance_px) << text_of(got) << " vs " << text_of(want);
  EXPECT_NEAR(got.y2, want.y2, tolerance_px) << text_of(got) << " vs " << text_of(want);
}

/// Red rectangle A in the upper left, green rectangle B in the lower right corner (rotation pushes it
/// partly out of the image), a small box C in the very corner (rotation pushes it out entirely).
struct Scene {
  AnnotatedImage annotated;
  Image masks;
};

Scene rectangles() {
  Image im = solid(kW, kH, kGrey);
  cv::Mat m = as_mat(im);
  cv::rectangle(m, cv::Rect(60, 50, 60, 40), kRed, cv::FILLED);
  cv::rectangle(m, cv::Rect(270, 200, 42, 32), kGreen, cv::FILLED);
  cv::rectangle(m, cv::Rect(0, 0, 10, 10), cv::Scalar(255, 0, 0), cv::FILLED);
  Scene s;
  s.masks = Image::allocate(kW, kH, PixelFormat::kGray16);
  cv::Mat mk = as_mat(s.masks);
  mk(cv::Rect(60, 50, 60, 40)).setTo(1);
  mk(cv::Rect(270, 200, 42, 32)).setTo(2);
  mk(cv::Rect(0, 0, 10, 10)).setTo(3);
  s.annotated = sample("s7", std::move(im),
                       {detection(1, "a", {60, 50, 120, 90}), detection(2, "b", {270, 200, 312, 232}),
                        detection(3, "c", {0, 0, 10, 10})});
  return s;
}

std::vector<AnnotatedImage> augment(const Scene& s, bool with_masks, const std::string& yaml = "{}") {
  NodeHarness h("augment", yaml);
  h.push("annotated", s.annotated, Timestamp(1'000'000));
  // An empty masks image is what annotate sends without labels: "no masks for this sample".
  h.push("masks", with_masks ? s.masks : Image{}, Timestamp(1'000'000));
  const Status st = h.run();
  EXPECT_TRUE(ran_ok(st));
  return h.values<AnnotatedImage>("augmented");
}

const Detection* find(const AnnotatedImage& a, const std::string& label) {
  for (const Detection& d : a.boxes.items)
    if (d.label == label) return &d;
  return nullptr;
}

TEST(Augment, MakesTheNineDocumentedImagesWithTimestampsOneNanosecondApart) {
  NodeHarness h("augment");
  h.push("annotated", rectangles().annotated, Timestamp(1'000'000));
  h.push("masks", Image{}, Timestamp(1'000'000));
  ASSERT_TRUE(ran_ok(h.run()));
  std::vector<std::string> names;
  std::vector<std::int64_t> ts;
  for (const Packet& p : h.outputs("augmented")) {
    names.push_back(p.get<AnnotatedImage>().name);
    ts.push_back(p.timestamp().ns);
  }
  EXPECT_THAT(names, ElementsAre("s7", "s7_noise", "s7_blur", "s7_r+10", "s7_r+10_noise", "s7_r+10_blur", "s7_r-10",
                                 "s7_r-10_noise", "s7_r-10_blur"));
  EXPECT_THAT(ts, ElementsAre(1'000'000, 1'000'001, 1'000'002, 1'000'003, 1'000'004, 1'000'005, 1'000'006, 1'000'007,
                              1'000'008));
}

TEST(Augment, TheOriginalIsPassedOnWithoutCopyingItsPixels) {
  const Scene s = rectangles();
  const std::vector<AnnotatedImage> out = augment(s, false);
  ASSERT_EQ(out.size(), 9U);
  EXPECT_EQ(out[0].image.data(), s.annotated.image.data());
  EXPECT_EQ(out[0].boxes.items.size(), 3U);
  EXPECT_NE(out[1].image.data(), s.annotated.image.data());
}

TEST(Augment, RotatedBoxesMatchTheRotatedRectanglesPixels) {
  for (const bool with_masks : {false, true}) {
    SCOPED_TRACE(with_masks ? "rotating the masks" : "rotating the boxes");
    const std::vector<AnnotatedImage> out = augment(rectangles(), with_masks);
    ASSERT_EQ(out.size(), 9U);
    for (const std::size_t k : {3U, 6U}) {  // s7_r+10, s7_r-10
      SCOPED_TRACE(out[k].name);
      const std::optional<BoxPx> red = box_of_channel(out[k].image, 2);
      const std::optional<BoxPx> green = box_of_channel(out[k].image, 1);
      ASSERT_TRUE(red && green);
      const Detection* a = find(out[k], "a");
      const Detection* b = find(out[k], "b");
      ASSERT_NE(a, nullptr);
      ASSERT_NE(b, nullptr);
      expect_near(a->box, *red, 1.5F);
      expect_near(b->box, *green, 1.5F);
      // C was in the corner that the rotation fills with black: it is gone, and so is its box.
      EXPECT_EQ(find(out[k], "c"), nullptr);
      // Noise and blur do not move anything: the same boxes.
      for (const std::size_t j : {k + 1, k + 2}) {
        ASSERT_EQ(out[j].boxes.items.size(), out[k].boxes.items.size());
        for (std::size_t i = 0; i < out[k].boxes.items.size(); ++i)
          expect_near(out[j].boxes.items[i].box, out[k].boxes.items[i].box, 0.0F);
      }
    }
    // B goes out of the right border at +10 deg and out of the bottom at -10 deg: clipped there.
    EXPECT_FLOAT_EQ(find(out[3], "b")->box.x2, static_cast<float>(kW));
    EXPECT_FLOAT_EQ(find(out[6], "b")->box.y2, static_cast<float>(kH));
  }
}

TEST(Augment, MasksGiveTheTightBoxOfARotatedTriangleWhereCornersOvershoot) {
  Image im = solid(kW, kH, kGrey);
  const std::vector<cv::Point> triangle = {{100, 60}, {180, 60}, {100, 160}};
  cv::fillConvexPoly(as_mat(im), triangle, kRed);
  Image masks = Image::allocate(kW, kH, PixelFormat::kGray16);
  cv::fillConvexPoly(as_mat(masks), triangle, cv::Scalar(1));
  const std::optional<BoxPx> drawn = box_of_channel(im, 2);
  ASSERT_TRUE(drawn);
  Scene s{sample("t", std::move(im), {detection(1, "a", *drawn)}), masks};

  const std::vector<AnnotatedImage> with_masks = augment(s, true);
  const std::vector<AnnotatedImage> without = augment(s, false);
  ASSERT_EQ(with_masks.size(), 9U);
  ASSERT_EQ(without.size(), 9U);
  for (const std::size_t k : {3U, 6U}) {
    const std::optional<BoxPx> pixels = box_of_channel(with_masks[k].image, 2);
    ASSERT_TRUE(pixels);
    ASSERT_EQ(with_masks[k].boxes.items.size(), 1U);
    expect_near(with_masks[k].boxes.items[0].box, *pixels, 1.5F);
    // The rotated box's corners reach well beyond the triangle's hypotenuse.
    ASSERT_EQ(without[k].boxes.items.size(), 1U);
    const BoxPx& loose = without[k].boxes.items[0].box;
    EXPECT_GT(box_area(loose), box_area(*pixels) * 1.1);
    EXPECT_LE(loose.x1, pixels->x1 + 1);
    EXPECT_GE(loose.x2, pixels->x2 - 1);
  }
}

TEST(Augment, NoiseHasTheConfiguredStandardDeviation) {
  Scene s{sample("grey", solid(kW, kH, cv::Scalar::all(128)), {}), {}};
  const std::vector<AnnotatedImage> out = augment(s, false, "{noise_sigma: 10}");
  ASSERT_EQ(out.size(), 9U);
  ASSERT_EQ(out[1].name, "grey_noise");
  cv::Mat diff;
  as_mat(out[1].image).convertTo(diff, CV_32FC3);
  diff -= cv::Scalar::all(128);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  EXPECT_NEAR(stddev[0], 10.0, 1.0);  // within 10%
  EXPECT_NEAR(mean[0], 0.0, 0.2);
  // The channels are drawn independently: blue and red noise do not correlate.
  std::vector<cv::Mat> ch;
  cv::split(diff, ch);
  const double corr = ch[0].dot(ch[2]) / (cv::norm(ch[0]) * cv::norm(ch[2]));
  EXPECT_LT(std::abs(corr), 0.05);
}

double high_frequency_energy(const Image& im) {
  cv::Mat grey, lap;
  cv::cvtColor(as_mat(im), grey, cv::COLOR_BGR2GRAY);
  cv::Laplacian(grey, lap, CV_32F);
  return lap.dot(lap);
}

TEST(Augment, BlurRemovesMostHighFrequencyEnergy) {
  Image im = Image::allocate(kW, kH, PixelFormat::kBgr8);
  cv::RNG rng(7);
  rng.fill(as_mat(im), cv::RNG::UNIFORM, 0, 256);
  Scene s{sample("n", std::move(im), {}), {}};
  const std::vector<AnnotatedImage> out = augment(s, false, "{blur_kernel_px: 5, blur_sigma_px: 1.5}");
  ASSERT_EQ(out[2].name, "n_blur");
  const double before = high_frequency_energy(out[0].image);
  const double after = high_frequency_energy(out[2].image);
  EXPECT_LT(after, 0.1 * before) << before << " -> " << after;
  // Mean brightness is kept.
  EXPECT_NEAR(cv::mean(as_mat(out[2].image))[0], cv::mean(as_mat(out[0].image))[0], 1.0);
}

std::vector<std::vector<std::uint8_t>> bytes_of(const std::vector<AnnotatedImage>& images) {
  std::vector<std::vector<std::uint8_t>> out;
  for (const AnnotatedImage& a : images) out.emplace_back(a.image.data(), a.image.data() + a.image.size_bytes());
  return out;
}

TEST(Augment, TheSameSeedGivesTheSameBytesWhateverElseIsInTheRun) {
  const Scene s = rectangles();
  const auto first = bytes_of(augment(s, true, "{seed: 3}"));
  const auto again = bytes_of(augment(s, true, "{seed: 3}"));
  const auto other = bytes_of(augment(s, true, "{seed: 4}"));
  EXPECT_EQ(first, again);
  EXPECT_NE(first[1], other[1]);  // the noise differs
  EXPECT_EQ(first[2], other[2]);  // the blur does not depend on the seed

  // Another sample before this one changes nothing of this one's noise.
  NodeHarness h("augment", "{seed: 3}");
  AnnotatedImage before = s.annotated;
  before.name = "s6";
  h.push("annotated", before, Timestamp(0));
  h.push("masks", s.masks, Timestamp(0));
  h.push("annotated", s.annotated, Timestamp(1'000'000));
  h.push("masks", s.masks, Timestamp(1'000'000));
  ASSERT_TRUE(ran_ok(h.run()));
  const auto both = bytes_of(h.values<AnnotatedImage>("augmented"));
  ASSERT_EQ(both.size(), 18U);
  EXPECT_EQ(both[10], first[1]);
  EXPECT_NE(both[1], first[1]);  // and two samples do not share noise
}

TEST(Augment, VariantsCanBeSwitchedOff) {
  const std::vector<AnnotatedImage> out =
      augment(rectangles(), false, "{angles_deg: [7.5], noise_sigma: 0, blur_kernel_px: 0}");
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].name, "s7");
  EXPECT_EQ(out[1].name, "s7_r+7.5");
}

TEST(Augment, RejectsNonBgr8Images) {
  Scene s = rectangles();
  s.annotated.image.format = PixelFormat::kRgb8;
  const std::string msg = run_error("augment", "{}", [&](NodeHarness& h) {
    h.push("annotated", s.annotated, Timestamp(0));
    h.push("masks", Image{}, Timestamp(0));
  });
  EXPECT_THAT(msg, HasSubstr("sample 's7': the image is rgb8; augment needs bgr8"));
}

TEST(Augment, RejectsABoxOutsideTheImage) {
  Scene s = rectangles();
  s.annotated.boxes.items[1].box.x2 = 330;
  const std::string msg = run_error("augment", "{}", [&](NodeHarness& h) {
    h.push("annotated", s.annotated, Timestamp(0));
    h.push("masks", Image{}, Timestamp(0));
  });
  EXPECT_THAT(msg, HasSubstr("sample 's7': box 1 (b): box [x1 270, y1 200, x2 330, y2 232] lies outside the "
                             "320x240 image"));
}

TEST(Augment, RejectsMasksThatDoNotFitTheSample) {
  Scene s = rectangles();
  as_mat(s.masks).at<std::uint16_t>(100, 100) = 9;
  std::string msg = run_error("augment", "{}", [&](NodeHarness& h) {
    h.push("annotated", s.annotated, Timestamp(0));
    h.push("masks", s.masks, Timestamp(0));
  });
  EXPECT_THAT(msg, HasSubstr("sample 's7': the masks hold value 9 but the sample has 3 boxes"));
  msg = run_error("augment", "{}", [&](NodeHarness& h) {
    h.push("annotated", s.annotated, Timestamp(0));
    h.push("masks", Image::allocate(10, 10, PixelFormat::kGray16), Timestamp(0));
  });
  EXPECT_THAT(msg, HasSubstr("sample 's7': the masks image is 10x10 but the image is 320x240"));
}

TEST(Augment, RejectsBadParameters) {
  const auto error = [](const std::string& yaml) {
    return run_error("augment", yaml, [](NodeHarness& h) {
      h.push("annotated", rectangles().annotated, Timestamp(0));
      h.push("masks", Image{}, Timestamp(0));
    });
  };
  EXPECT_THAT(error("{blur_kernel_px: 4}"), HasSubstr("must be odd (or 0 for no blur), not 4"));
  EXPECT_THAT(error("{angles_deg: [10, 10]}"), HasSubstr("angle +10 deg is listed twice"));
  EXPECT_THAT(error("{angles_deg: [0]}"), HasSubstr("every angle must be non-zero and within -180 ... 180 deg"));
  EXPECT_THAT(error("{noise_sigma: -1}"), HasSubstr("noise_sigma"));
}

TEST(AugmentFunctions, RotatingByZeroKeepsTheBoxAndTheInverseRotationUndoesIt) {
  const BoxPx box{10, 20, 50, 60};
  const BoxPx same = rotate_box(box, rotation_about_centre(kW, kH, 0.0));
  expect_near(same, box, 1e-4F);
  // A quarter turn of a square image maps the box's outline exactly onto another axis-aligned box.
  const BoxPx turned = rotate_box(box, rotation_about_centre(100, 100, 90.0));
  EXPECT_NEAR(turned.width(), box.height(), 1e-3);
  EXPECT_NEAR(turned.height(), box.width(), 1e-3);
  // Counter-clockwise as viewed: the top-left box goes to the bottom-left.
  EXPECT_NEAR(turned.x1, 20, 1e-3);
  EXPECT_NEAR(turned.y1, 50, 1e-3);
}

TEST(AugmentFunctions, NamesTheAnglesWithTheirSign) {
  EXPECT_EQ(angle_tag(10), "+10");
  EXPECT_EQ(angle_tag(-10), "-10");
  EXPECT_EQ(angle_tag(2.5), "+2.5");
  EXPECT_EQ(make_variants({10, -10}, true, true).size(), 9U);
  EXPECT_EQ(make_variants({}, false, true).size(), 2U);
}

}  // namespace
}  // namespace pipekit::dataset::test
