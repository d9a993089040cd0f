#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace pipekit::dataset::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::NodeHarness;

std::string yaml_for(const fs::path& folder, const std::string& extra = "") {
  return "{folder: '" + folder.string() + "', progress: off" + (extra.empty() ? "" : ", " + extra) + "}";
}

AnnotatedImage can_sample(const std::string& name) {
  return sample(name, solid(32, 24, cv::Scalar(10, 20, 30)), {detection(1, "can", {4, 4, 20, 20})});
}

/// Runs the writer on `samples`; the status, and what it printed in `printed`.
Status write(const std::string& yaml, const std::vector<AnnotatedImage>& samples, std::string* printed = nullptr) {
  NodeHarness h("voc_writer", yaml);
  std::int64_t t = 0;
  for (const AnnotatedImage& s : samples) h.push("annotated", s, Timestamp(t++));
  ::testing::internal::CaptureStderr();
  const Status st = h.run();
  const std::string err = ::testing::internal::GetCapturedStderr();
  if (printed != nullptr) *printed = err;
  return st;
}

std::string write_error(const std::string& yaml, const std::vector<AnnotatedImage>& samples) {
  try {
    const Status s = write(yaml, samples);
    return s.is_error() ? s.message() : std::string();
  } catch (const Error& e) {
    return e.what();
  }
}

TEST(VocWriter, RefusesAFolderThatIsNotEmptyUnlessToldToOverwrite) {
  ScratchDir dir;
  ASSERT_TRUE(ran_ok(write(yaml_for(dir.path()), {can_sample("a"), can_sample("b")})));
  EXPECT_THAT(write_error(yaml_for(dir.path()), {can_sample("c")}),
              HasSubstr("'" + dir.path().string() +
                        "' is not empty; write into an empty folder, or set overwrite: true to replace the dataset "
                        "there"));
  EXPECT_TRUE(fs::exists(dir.path() / "JPEGImages" / "a.jpg"));  // nothing was touched

  // Overwriting replaces the dataset, not just the files of the same name, and nothing else.
  std::ofstream(dir.path() / "notes.txt") << "keep me";
  ASSERT_TRUE(ran_ok(write(yaml_for(dir.path(), "overwrite: true"), {can_sample("c")})));
  EXPECT_FALSE(fs::exists(dir.path() / "JPEGImages" / "a.jpg"));
  EXPECT_FALSE(fs::exists(dir.path() / "Annotations" / "b.xml"));
  EXPECT_TRUE(fs::exists(dir.path() / "JPEGImages" / "c.jpg"));
  EXPECT_EQ(read_lines(dir.path() / "ImageSets" / "Main" / "trainval.txt"), std::vector<std::string>({"c"}));
  EXPECT_EQ(read_text(dir.path() / "notes.txt"), "keep me");
}

TEST(VocWriter, RefusesAFolderThatCannotBeWritten) {
  ScratchDir dir;
  std::ofstream(dir.path() / "file") << "x";
  EXPECT_THAT(write_error(yaml_for(dir.path() / "file" / "voc"), {can_sample("a")}),
              HasSubstr("cannot create folder '" + (dir.path() / "file" / "voc").string() + "': Not a directory"));
}

TEST(VocWriter, RejectsAnUnknownClassLabel) {
  ScratchDir dir;
  AnnotatedImage s = can_sample("a");
  s.boxes.items[0].label = "bottle";
  EXPECT_THAT(write_error(yaml_for(dir.path(), "classes: [can, cup]"), {s}),
              HasSubstr("image 'a': box 0 (bottle): unknown class label 'bottle'; the classes are: can, cup"));
  ScratchDir dir2;
  s.boxes.items[0].label = "cup";
  EXPECT_THAT(write_error(yaml_for(dir2.path(), "classes: [can, cup]"), {s}),
              HasSubstr("image 'a': box 0 (cup) has class_id 1 but 'cup' is class 2 in classes"));
}

TEST(VocWriter, RejectsAnEmptyClassLabel) {
  ScratchDir dir;
  AnnotatedImage s = can_sample("a");
  s.boxes.items[0].label = "";
  EXPECT_THAT(write_error(yaml_for(dir.path()), {s}), HasSubstr("image 'a': box 0 (no label): the class label is empty"));
}

TEST(VocWriter, RejectsOneIdForTwoClasses) {
  ScratchDir dir;
  AnnotatedImage b = can_sample("b");
  b.boxes.items[0].label = "cup";
  EXPECT_THAT(write_error(yaml_for(dir.path()), {can_sample("a"), b}),
              HasSubstr("image 'b': box 0 (cup): class_id 1 is 'can' in earlier images"));
}

TEST(VocWriter, RejectsABoxOutsideTheImage) {
  ScratchDir dir;
  AnnotatedImage s = can_sample("a");
  s.boxes.items[0].box = {-3, 4, 20, 20};
  EXPECT_THAT(write_error(yaml_for(dir.path()), {s}),
              HasSubstr("image 'a': box 0 (can): box [x1 -3, y1 4, x2 20, y2 20] lies outside the 32x24 image"));
}

TEST(VocWriter, RejectsImagesThatAreNotBgr8) {
  ScratchDir dir;
  AnnotatedImage s = can_sample("a");
  s.image = Image::allocate(32, 24, PixelFormat::kGray8);
  EXPECT_THAT(write_error(yaml_for(dir.path()), {s}), HasSubstr("image 'a': the image is gray8; voc_writer needs bgr8"));
}

TEST(VocWriter, RejectsDuplicateAndUnusableNames) {
  ScratchDir dir;
  EXPECT_THAT(write_error(yaml_for(dir.path()), {can_sample("a"), can_sample("a")}),
              HasSubstr("image 'a' was already written (names must be unique)"));
  ScratchDir dir2;
  EXPECT_THAT(write_error(yaml_for(dir2.path()), {can_sample("a/b")}), HasSubstr("image name 'a/b' holds '/'"));
}

TEST(VocWriter, RejectsBadParameters) {
  ScratchDir dir;
  EXPECT_THAT(write_error(yaml_for(dir.path(), "group_suffix: '(_noise'"), {can_sample("a")}),
              HasSubstr("'(_noise' is not a regular expression"));
  EXPECT_THAT(write_error(yaml_for(dir.path(), "classes: [can, can]"), {can_sample("a")}),
              HasSubstr("'can' is listed twice"));
  EXPECT_THAT(write_error(yaml_for(dir.path(), "layout: devkit, year: next"), {can_sample("a")}),
              HasSubstr("'next' is not a year such as 2007 or 2012"));
  EXPECT_THAT(write_error(yaml_for(dir.path(), "train_fraction: 1.5"), {can_sample("a")}), HasSubstr("train_fraction"));
}

TEST(VocWriter, PrintsAProgressLineEveryNImagesWhenNotOnATerminal) {
  ScratchDir dir;
  std::vector<AnnotatedImage> samples;
  for (int i = 0; i < 5; ++i) samples.push_back(can_sample("s" + std::to_string(i)));
  std::string printed;
  ASSERT_TRUE(ran_ok(write("{folder: '" + dir.path().string() + "', progress: lines, progress_every: 2, "
                           "expected_images: 5}",
                           samples, &printed)));
  EXPECT_THAT(printed, HasSubstr("node: 2 images written of 5"));
  EXPECT_THAT(printed, HasSubstr("node: 4 images written of 5"));
  EXPECT_THAT(printed, Not(HasSubstr("node: 5 images written")));
  EXPECT_THAT(printed, Not(HasSubstr("\r")));
  EXPECT_THAT(printed, HasSubstr("node: wrote 5 images (5 originals) with 5 boxes to " + dir.path().string()));
  // The same summary lands in the dataset.
  EXPECT_THAT(read_text(dir.path() / "summary.txt"), HasSubstr("wrote 5 images (5 originals)"));
}

TEST(VocWriter, DrawsABarWhenAskedTo) {
  ScratchDir dir;
  std::string printed;
  ASSERT_TRUE(ran_ok(write("{folder: '" + dir.path().string() + "', progress: bar, expected_images: 3}",
                           {can_sample("a"), can_sample("b"), can_sample("c")}, &printed)));
  EXPECT_THAT(printed, HasSubstr("\rnode: ["));
  EXPECT_THAT(printed, HasSubstr("3/3"));
}

TEST(VocWriter, ProgressOffPrintsOnlyTheSummary) {
  ScratchDir dir;
  std::string printed;
  ASSERT_TRUE(ran_ok(write(yaml_for(dir.path()), {can_sample("a"), can_sample("b")}, &printed)));
  EXPECT_THAT(printed, Not(HasSubstr("images written")));
  EXPECT_THAT(printed, HasSubstr("node: wrote 2 images"));
}

TEST(VocWriter, LeavesNoTemporaryFilesBehind) {
  ScratchDir dir;
  ASSERT_TRUE(ran_ok(write(yaml_for(dir.path()), {can_sample("a"), can_sample("b")})));
  for (const auto& e : fs::recursive_directory_iterator(dir.path()))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
}

TEST(VocWriter, KeepsTheLabelMapNumberingWhenAnIdIsMissing) {
  ScratchDir dir;
  AnnotatedImage s = can_sample("a");
  s.boxes.items.push_back(detection(3, "cup", {1, 1, 9, 9}));
  ASSERT_TRUE(ran_ok(write(yaml_for(dir.path()), {s})));
  EXPECT_EQ(read_lines(dir.path() / "labels.txt"), std::vector<std::string>({"can", "unused_2", "cup"}));
  EXPECT_TRUE(fs::exists(dir.path() / "ImageSets" / "Main" / "cup_val.txt"));
  EXPECT_FALSE(fs::exists(dir.path() / "ImageSets" / "Main" / "unused_2_val.txt"));
}

}  // namespace
}  // namespace pipekit::dataset::test
