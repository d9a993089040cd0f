// The three nodes in the order the pipeline runs them (annotate -> augment -> voc_writer), each
// through the harness, the packets of one handed to the next: what a pipeline without the simulator
// would do, on three synthetic frames.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <tinyxml2.h>

#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "test_util.hpp"

namespace pipekit::dataset::test {
namespace {

using ::testing::HasSubstr;
using testing::NodeHarness;

struct Frame {
  Image color;
  Image labels;
  GroundTruth truth;
};

/// Frame n: a red box (object 5, class 1 "red_box") and a green box (object 6, class 2
/// "green_box") on grey, moving with n.
Frame frame(int n) {
  Frame f;
  f.color = solid(320, 240, cv::Scalar(100, 100, 100));
  f.labels = Image::allocate(320, 240, PixelFormat::kGray16);
  const cv::Rect red(60 + 10 * n, 50, 60, 40);
  const cv::Rect green(180, 120 + 5 * n, 40, 70);
  cv::rectangle(as_mat(f.color), red, cv::Scalar(0, 0, 255), cv::FILLED);
  cv::rectangle(as_mat(f.color), green, cv::Scalar(0, 255, 0), cv::FILLED);
  as_mat(f.labels)(red).setTo(5);
  as_mat(f.labels)(green).setTo(6);
  f.truth.frame = static_cast<std::uint64_t>(n);
  for (const auto& [id, cls, label, r] : {std::tuple{5, 1, "red_box", red}, std::tuple{6, 2, "green_box", green}}) {
    GroundTruthObject o;
    o.id = id;
    o.class_id = cls;
    o.label = label;
    o.box = {static_cast<float>(r.x), static_cast<float>(r.y), static_cast<float>(r.x + r.width),
             static_cast<float>(r.y + r.height)};
    o.visible_fraction = 1.0;
    f.truth.objects.push_back(o);
  }
  return f;
}

TEST(Chain, ThreeFramesBecomeTwentySevenLabelledImages) {
  NodeHarness annotate("annotate");
  for (int n = 0; n < 3; ++n) {
    const Timestamp t(n * 33'333'333LL);
    Frame f = frame(n);
    annotate.push("image", f.color, t);
    annotate.push("ground_truth", f.truth, t);
    annotate.push("labels", f.labels, t);
  }
  ASSERT_TRUE(ran_ok(annotate.run()));

  NodeHarness augment("augment", "{seed: 1}");
  for (const Packet& p : annotate.outputs("annotated")) augment.push("annotated", p);
  for (const Packet& p : annotate.outputs("masks")) augment.push("masks", p);
  ASSERT_TRUE(ran_ok(augment.run()));
  ASSERT_EQ(augment.outputs("augmented").size(), 27U);

  ScratchDir dir;
  NodeHarness writer("voc_writer", "{folder: '" + dir.path().string() + "', seed: 1, progress: off}");
  for (const Packet& p : augment.outputs("augmented")) writer.push("annotated", p);
  ::testing::internal::CaptureStderr();
  const Status s = writer.run();
  const std::string summary = ::testing::internal::GetCapturedStderr();
  ASSERT_TRUE(ran_ok(s));
  EXPECT_THAT(summary, HasSubstr("node: wrote 27 images (3 originals) with 54 boxes"));
  EXPECT_THAT(summary, HasSubstr("train: 18 images (2 originals); val: 9 images (1 original)"));

  // The boxes of a rotated, noisy image, read back from the files, frame the boxes' pixels in the
  // decoded JPEG (within JPEG's blur and a pixel of rounding).
  const cv::Mat jpg = cv::imread((dir.path() / "JPEGImages" / "000001_r-10_noise.jpg").string());
  ASSERT_FALSE(jpg.empty());
  cv::Mat red_pixels;
  cv::inRange(jpg, cv::Scalar(0, 0, 200), cv::Scalar(90, 90, 255), red_pixels);
  const cv::Rect red = cv::boundingRect(red_pixels);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile((dir.path() / "Annotations" / "000001_r-10_noise.xml").c_str()), tinyxml2::XML_SUCCESS);
  const tinyxml2::XMLElement* object = doc.RootElement()->FirstChildElement("object");
  ASSERT_NE(object, nullptr);
  EXPECT_STREQ(object->FirstChildElement("name")->GetText(), "red_box");
  const tinyxml2::XMLElement* b = object->FirstChildElement("bndbox");
  EXPECT_NEAR(b->FirstChildElement("xmin")->IntText() - 1, red.x, 2);
  EXPECT_NEAR(b->FirstChildElement("ymin")->IntText() - 1, red.y, 2);
  EXPECT_NEAR(b->FirstChildElement("xmax")->IntText(), red.x + red.width, 2);
  EXPECT_NEAR(b->FirstChildElement("ymax")->IntText(), red.y + red.height, 2);
}

}  // namespace
}  // namespace pipekit::dataset::test
