#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pipekit_dataset/labels.hpp"
#include "pipekit_dataset/name_pattern.hpp"
#include "test_util.hpp"

namespace pipekit::dataset::test {
namespace {

using ::testing::HasSubstr;
using testing::NodeHarness;

GroundTruthObject object(int id, int class_id, const std::string& label, BoxPx box, double visible) {
  GroundTruthObject o;
  o.id = id;
  o.class_id = class_id;
  o.label = label;
  o.box = box;
  o.visible_fraction = visible;
  return o;
}

/// Frame 7: a clear can, a half-hidden bottle, an almost hidden box and a tiny far-away cup.
GroundTruth truth() {
  GroundTruth t;
  t.frame = 7;
  t.objects = {object(11, 1, "pepsi_can", {10, 10, 40, 60}, 0.95), object(12, 2, "water_bottle", {50, 5, 80, 70}, 0.4),
               object(13, 3, "paper_box", {90, 20, 150, 80}, 0.1), object(14, 4, "cup", {100, 100, 105, 104}, 1.0)};
  return t;
}

/// The ids of truth()'s objects, as a camera that labels its pixels draws them (the bottle's left
/// part hidden behind the can: its pixels start at x = 60).
Image labels_of_truth() {
  Image im = Image::allocate(160, 120, PixelFormat::kGray16);
  cv::Mat m = as_mat(im);
  m(cv::Rect(12, 11, 27, 48)).setTo(11);
  m(cv::Rect(60, 5, 20, 65)).setTo(12);
  m(cv::Rect(90, 20, 60, 10)).setTo(13);
  m(cv::Rect(100, 100, 5, 4)).setTo(14);
  return im;
}

TEST(Annotate, KeepsVisibleObjectsAndMarksHalfHiddenOnesDifficult) {
  NodeHarness h("annotate");
  h.push("image", solid(160, 120, cv::Scalar(200, 180, 150)), Timestamp(33));
  h.push("ground_truth", truth(), Timestamp(33));
  h.push("labels", Image{}, Timestamp(33));  // a camera without labels
  ASSERT_TRUE(ran_ok(h.run()));
  const std::vector<AnnotatedImage> out = h.values<AnnotatedImage>("annotated");
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].name, "000007");
  EXPECT_EQ(h.outputs("annotated")[0].timestamp().ns, 33);
  EXPECT_EQ(out[0].boxes.image_width, 160);
  ASSERT_EQ(out[0].boxes.items.size(), 2U);  // the paper box is too hidden, the cup too small
  const Detection& can = out[0].boxes.items[0];
  const Detection& bottle = out[0].boxes.items[1];
  EXPECT_EQ(can.label, "pepsi_can");
  EXPECT_EQ(can.class_id, 1);
  EXPECT_EQ(can.score, kClearScore);
  EXPECT_FLOAT_EQ(can.box.x2, 40);
  EXPECT_EQ(bottle.label, "water_bottle");
  EXPECT_EQ(bottle.score, kClearScore);
  EXPECT_TRUE(bottle.difficult);
  EXPECT_FALSE(can.difficult);
  EXPECT_TRUE(is_difficult(bottle));
  // Without labels there are no masks: an empty image, so that augment is never left waiting.
  ASSERT_EQ(h.outputs("masks").size(), 1U);
  EXPECT_TRUE(h.values<Image>("masks")[0].empty());
}

TEST(Annotate, ThresholdsAndNamesFollowTheParameters) {
  NodeHarness h("annotate", "{min_visible_fraction: 0.05, difficult_visible_fraction: 0.05, min_box_px: 3, "
                            "name_pattern: 'cell_{frame:03}_{seq}'}");
  h.push("image", Packet::make<Image>(Timestamp(33), 41, solid(160, 120, cv::Scalar::all(0))));
  h.push("ground_truth", truth(), Timestamp(33));
  h.push("labels", Image{}, Timestamp(33));
  ASSERT_TRUE(ran_ok(h.run()));
  const AnnotatedImage out = h.values<AnnotatedImage>("annotated").at(0);
  EXPECT_EQ(out.name, "cell_007_41");
  ASSERT_EQ(out.boxes.items.size(), 4U);
  for (const Detection& d : out.boxes.items) EXPECT_EQ(d.score, kClearScore) << d.label;
}

TEST(Annotate, WithLabelsBoxesAreTheObjectsPixelsAndMasksNumberTheBoxes) {
  NodeHarness h("annotate");
  h.push("image", solid(160, 120, cv::Scalar::all(50)), Timestamp(0));
  h.push("ground_truth", truth(), Timestamp(0));
  h.push("labels", labels_of_truth(), Timestamp(0));
  ASSERT_TRUE(ran_ok(h.run()));
  const AnnotatedImage out = h.values<AnnotatedImage>("annotated").at(0);
  ASSERT_EQ(out.boxes.items.size(), 2U);
  const BoxPx can = out.boxes.items[0].box;
  const BoxPx bottle = out.boxes.items[1].box;
  EXPECT_EQ(std::vector<float>({can.x1, can.y1, can.x2, can.y2}), std::vector<float>({12, 11, 39, 59}));
  EXPECT_EQ(std::vector<float>({bottle.x1, bottle.y1, bottle.x2, bottle.y2}), std::vector<float>({60, 5, 80, 70}));
  const Image masks = h.values<Image>("masks").at(0);
  ASSERT_EQ(masks.format, PixelFormat::kGray16);
  const cv::Mat m = as_mat(masks);
  EXPECT_EQ(m.at<std::uint16_t>(20, 20), 1);  // the can is box 0
  EXPECT_EQ(m.at<std::uint16_t>(20, 70), 2);  // the bottle box 1
  EXPECT_EQ(m.at<std::uint16_t>(25, 100), 0);  // the paper box is not labelled
  EXPECT_EQ(cv::countNonZero(m), 27 * 48 + 20 * 65);
}

std::string annotate_error(const std::string& yaml, Image image, GroundTruth t) {
  return run_error("annotate", yaml, [&](NodeHarness& h) {
    h.push("image", image, Timestamp(0));
    h.push("ground_truth", t, Timestamp(0));
    h.push("labels", Image{}, Timestamp(0));
  });
}

TEST(Annotate, RejectsAnEmptyClassLabel) {
  GroundTruth t = truth();
  t.objects[1].label = "";
  EXPECT_THAT(annotate_error("{}", solid(160, 120, {}), t),
              HasSubstr("ground truth of frame 7: object 12 (class 2) has an empty label"));
}

TEST(Annotate, RejectsALabelThatCannotBeAFileName) {
  GroundTruth t = truth();
  t.objects[0].label = "pepsi can";
  EXPECT_THAT(annotate_error("{}", solid(160, 120, {}), t),
              HasSubstr("object 11: class label 'pepsi can' holds ' '; a class label may hold letters, digits"));
}

TEST(Annotate, RejectsABoxOutsideTheImage) {
  GroundTruth t = truth();
  t.objects[0].box = {10, 10, 170, 60};
  EXPECT_THAT(annotate_error("{}", solid(160, 120, {}), t),
              HasSubstr("ground truth of frame 7: object 11 (pepsi_can): box [x1 10, y1 10, x2 170, y2 60] lies "
                        "outside the 160x120 image"));
  // Half a pixel over the border is rounding, and is clipped.
  t.objects[0].box = {10, 10, 160.4F, 60};
  NodeHarness h("annotate");
  h.push("image", solid(160, 120, {}), Timestamp(0));
  h.push("ground_truth", t, Timestamp(0));
  h.push("labels", Image{}, Timestamp(0));
  ASSERT_TRUE(ran_ok(h.run()));
  EXPECT_FLOAT_EQ(h.values<AnnotatedImage>("annotated").at(0).boxes.items.at(0).box.x2, 160);
}

TEST(Annotate, RejectsImagesThatAreNotBgr8) {
  Image gray = Image::allocate(160, 120, PixelFormat::kGray8);
  EXPECT_THAT(annotate_error("{}", gray, truth()), HasSubstr("the image is gray8; annotate needs bgr8"));
}

TEST(Annotate, RejectsLabelsOfAnotherSizeOrFormat) {
  std::string msg = run_error("annotate", "{}", [](NodeHarness& h) {
    h.push("image", solid(160, 120, {}), Timestamp(0));
    h.push("ground_truth", truth(), Timestamp(0));
    h.push("labels", Image::allocate(80, 60, PixelFormat::kGray16), Timestamp(0));
  });
  EXPECT_THAT(msg, HasSubstr("the labels image is 80x60 but the colour image is 160x120"));
  msg = run_error("annotate", "{}", [](NodeHarness& h) {
    h.push("image", solid(160, 120, {}), Timestamp(0));
    h.push("ground_truth", truth(), Timestamp(0));
    h.push("labels", Image::allocate(160, 120, PixelFormat::kGray8), Timestamp(0));
  });
  EXPECT_THAT(msg, HasSubstr("the labels image is gray8; it must be gray16 (an object id per pixel)"));
}

TEST(Annotate, RejectsBadParameters) {
  EXPECT_THAT(annotate_error("{name_pattern: sample}", solid(160, 120, {}), truth()),
              HasSubstr("'sample' holds neither {frame} nor {seq}, so every image would get the same name"));
  EXPECT_THAT(annotate_error("{name_pattern: 'a/{frame}'}", solid(160, 120, {}), truth()),
              HasSubstr("'/' cannot be part of an image name"));
  EXPECT_THAT(annotate_error("{name_pattern: '{time}'}", solid(160, 120, {}), truth()),
              HasSubstr("unknown placeholder '{time}'; known: {frame}, {seq}"));
  EXPECT_THAT(annotate_error("{min_visible_fraction: 0.6, difficult_visible_fraction: 0.5}", solid(160, 120, {}),
                             truth()),
              HasSubstr("must be at least min_visible_fraction (0.6"));
}

TEST(NamePattern, FormatsPaddedNumbers) {
  NamePattern p;
  std::string error;
  ASSERT_TRUE(p.parse("x{frame:06}-{seq}", error)) << error;
  EXPECT_EQ(p.format(42, 7), "x000042-7");
  ASSERT_TRUE(p.parse("{seq:3}", error)) << error;
  EXPECT_EQ(p.format(0, 1234), "1234");
  EXPECT_FALSE(p.parse("{frame:x}", error));
  EXPECT_EQ(error, "bad width 'x' in '{frame:x}'; write a width of 1 to 20 digits as in {frame:06}");
  EXPECT_FALSE(p.parse("{frame", error));
  EXPECT_EQ(error, "unclosed '{' at position 0");
}

}  // namespace
}  // namespace pipekit::dataset::test
