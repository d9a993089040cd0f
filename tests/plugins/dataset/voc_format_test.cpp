#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "pipekit_dataset/labels.hpp"
#include "pipekit_dataset/progress.hpp"
#include "pipekit_dataset/voc_format.hpp"

namespace pipekit::dataset {
namespace {

using ::testing::HasSubstr;

TEST(VocFormat, BoxesBecomeOneBasedInclusivePixels) {
  // Columns 0 ... 9 and rows 5 ... 14: VOC's 1 ... 10 and 6 ... 15.
  const std::optional<VocBox> b = to_voc_box({0, 5, 10, 15}, 100, 50);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->xmin, 1);
  EXPECT_EQ(b->ymin, 6);
  EXPECT_EQ(b->xmax, 10);
  EXPECT_EQ(b->ymax, 15);
  // The whole image.
  const std::optional<VocBox> all = to_voc_box({0, 0, 100, 50}, 100, 50);
  ASSERT_TRUE(all);
  EXPECT_EQ(all->xmax, 100);
  EXPECT_EQ(all->ymax, 50);
  // Sub-pixel edges round to the nearest pixel boundary; less than a pixel is nothing.
  const std::optional<VocBox> r = to_voc_box({10.4F, 10.6F, 20.5F, 20.4F}, 100, 50);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->xmin, 11);
  EXPECT_EQ(r->ymin, 12);
  EXPECT_EQ(r->xmax, 21);
  EXPECT_EQ(r->ymax, 20);
  EXPECT_FALSE(to_voc_box({10.1F, 10, 10.3F, 20}, 100, 50));
}

TEST(VocFormat, TruncatedMeansTheBoxReachesTheBorder) {
  EXPECT_TRUE(touches_border({0, 10, 20, 20}, 100, 50));
  EXPECT_TRUE(touches_border({10, 10, 99.6F, 20}, 100, 50));
  EXPECT_TRUE(touches_border({10, 10, 20, 50}, 100, 50));
  EXPECT_FALSE(touches_border({1, 1, 99, 49}, 100, 50));
}

TEST(VocFormat, XmlEscapesTextAndListsLookLikeTheDevkits) {
  EXPECT_EQ(xml_escape("a<b & 'c'>"), "a&lt;b &amp; &apos;c&apos;&gt;");
  EXPECT_EQ(class_list_line("000005", -1), "000005 -1\n");
  EXPECT_EQ(class_list_line("000007", 1), "000007  1\n");
  EXPECT_EQ(class_list_line("000009", 0), "000009  0\n");
}

TEST(VocFormat, NamesMustBeUsableAsFileNames) {
  EXPECT_EQ(class_name_problem("pepsi_can"), "");
  EXPECT_EQ(class_name_problem(""), "the class label is empty");
  EXPECT_THAT(class_name_problem("a/b"), HasSubstr("class label 'a/b' holds '/'"));
  EXPECT_EQ(image_name_problem("000001_r+10_noise"), "");
  EXPECT_THAT(image_name_problem("a b"), HasSubstr("image name 'a b' holds ' '"));
  EXPECT_EQ(image_name_problem(".hidden"), "image name '.hidden' starts with '.'");
}

TEST(Progress, DrawsCountRateAndEta) {
  EXPECT_EQ(progress_bar(50, 100, 10.0, 10), "[#####.....]  50/100  5.0 img/s  ETA 0:10");
  EXPECT_EQ(progress_bar(100, 100, 20.0, 10), "[##########]  100/100  5.0 img/s");
  EXPECT_EQ(progress_bar(7, 0, 2.0, 10), "7 images  3.5 img/s");
  EXPECT_EQ(progress_line(1200, 4041, 60.0), "1200 images written of 4041, ETA 2:22 (20.0/s)");
  EXPECT_EQ(progress_line(1200, 0, 60.0), "1200 images written (20.0/s)");
  EXPECT_EQ(duration_text(3723), "1:02:03");
}

}  // namespace
}  // namespace pipekit::dataset
