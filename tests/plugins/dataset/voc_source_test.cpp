// voc_source on a small dataset the test writes itself, and detection_eval on what it sends: the
// boxes' pixel convention, the flags, timestamps, limits, the report, min_map, and the errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "test_util.hpp"

namespace pipekit::dataset::test {
namespace {

using ::testing::HasSubstr;
using testing::NodeHarness;

struct Obj {
  std::string name;
  int xmin, ymin, xmax, ymax;
  bool difficult = false;
};

void write_xml(const fs::path& file, int w, int h, const std::vector<Obj>& objs) {
  std::ofstream o(file);
  o << "<annotation><folder>VOC2007</folder><filename>" << file.stem().string() << ".jpg</filename><size><width>"
    << w << "</width><height>" << h << "</height><depth>3</depth></size>";
  for (const Obj& b : objs)
    o << "<object><name>" << b.name << "</name><truncated>0</truncated><difficult>" << (b.difficult ? 1 : 0)
      << "</difficult><bndbox><xmin>" << b.xmin << "</xmin><ymin>" << b.ymin << "</ymin><xmax>" << b.xmax
      << "</xmax><ymax>" << b.ymax << "</ymax></bndbox></object>";
  o << "</annotation>\n";
}

/// A 3-image dataset: a: can + difficult cup, b: cup, c: nothing. Split "val" lists a, b, c.
fs::path make_dataset(const fs::path& root) {
  for (const char* d : {"Annotations", "JPEGImages", "ImageSets/Main"}) fs::create_directories(root / d);
  std::ofstream(root / "labels.txt") << "can\ncup\n";
  std::ofstream(root / "ImageSets/Main/val.txt") << "a\nb\n\nc\n";
  for (const char* n : {"a", "b", "c"})
    cv::imwrite((root / "JPEGImages" / (std::string(n) + ".jpg")).string(), as_mat(solid(64, 48, {20, 40, 60})));
  write_xml(root / "Annotations/a.xml", 64, 48, {{"can", 11, 5, 20, 30}, {"cup", 30, 10, 40, 20, true}});
  write_xml(root / "Annotations/b.xml", 64, 48, {{"cup", 1, 1, 64, 48}});
  write_xml(root / "Annotations/c.xml", 64, 48, {});
  return root;
}

std::string source_yaml(const fs::path& root, const std::string& extra = "") {
  return "{folder: '" + root.string() + "'" + (extra.empty() ? "" : ", " + extra) + "}";
}

std::string error_of(const std::string& type, const std::string& yaml) {
  try {
    NodeHarness h(type, yaml);
    const Status s = h.run();
    return s.is_error() ? s.message() : std::string("(no error)");
  } catch (const Error& e) {
    return e.what();
  }
}

TEST(VocSource, SendsImagesAndGroundTruthInListOrder) {
  ScratchDir dir;
  const fs::path root = make_dataset(dir.path());
  NodeHarness h("voc_source", source_yaml(root));
  ASSERT_TRUE(ran_ok(h.run()));
  const auto images = h.values<Image>("image");
  const auto gts = h.values<Detections>("ground_truth");
  ASSERT_EQ(images.size(), 3U);
  ASSERT_EQ(gts.size(), 3U);
  EXPECT_EQ(images[0].width, 64);
  EXPECT_EQ(images[0].format, PixelFormat::kBgr8);
  EXPECT_EQ(gts[0].image_width, 64);
  EXPECT_EQ(gts[0].frame_id, "kinect_color");
  ASSERT_EQ(gts[0].items.size(), 2U);
  const Detection& can = gts[0].items[0];
  EXPECT_EQ(can.class_id, 1);
  EXPECT_EQ(can.label, "can");
  EXPECT_FALSE(can.difficult);
  // VOC xmin 11 ... xmax 20 (1-based, inclusive) is columns 10 ... 19: x1 10, x2 20.
  EXPECT_FLOAT_EQ(can.box.x1, 10.0F);
  EXPECT_FLOAT_EQ(can.box.y1, 4.0F);
  EXPECT_FLOAT_EQ(can.box.x2, 20.0F);
  EXPECT_FLOAT_EQ(can.box.y2, 30.0F);
  EXPECT_EQ(gts[0].items[1].class_id, 2);
  EXPECT_TRUE(gts[0].items[1].difficult);
  EXPECT_FLOAT_EQ(gts[1].items[0].box.x2, 64.0F);  // the whole image
  EXPECT_TRUE(gts[2].items.empty());
  // Image and ground truth share a timestamp; one frame period apart.
  const auto& ip = h.outputs("image");
  const auto& gp = h.outputs("ground_truth");
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(ip[i].timestamp(), gp[i].timestamp());
  EXPECT_EQ((ip[1].timestamp() - ip[0].timestamp()).count(), 33333333);
}

TEST(VocSource, FirstAndMaxImages) {
  ScratchDir dir;
  const fs::path root = make_dataset(dir.path());
  NodeHarness h("voc_source", source_yaml(root, "first: 1, max_images: 1, frame_period_s: 0.5"));
  ASSERT_TRUE(ran_ok(h.run()));
  const auto gts = h.values<Detections>("ground_truth");
  ASSERT_EQ(gts.size(), 1U);
  EXPECT_EQ(gts[0].items.at(0).label, "cup");
  EXPECT_THAT(error_of("voc_source", source_yaml(root, "first: 3")),
              HasSubstr("is 3 but " + (root / "ImageSets/Main/val.txt").string() + " lists 3 images"));
}

TEST(VocSource, ErrorsNameTheFile) {
  ScratchDir dir;
  const fs::path root = make_dataset(dir.path());
  EXPECT_THAT(error_of("voc_source", source_yaml(root, "split: test")),
              HasSubstr((root / "ImageSets/Main/test.txt").string() + ": no such split list"));
  EXPECT_THAT(error_of("voc_source", source_yaml(root / "nowhere")), HasSubstr("' is not a folder"));

  write_xml(root / "Annotations/b.xml", 64, 48, {{"plate", 1, 1, 10, 10}});
  EXPECT_THAT(error_of("voc_source", source_yaml(root)),
              HasSubstr((root / "Annotations/b.xml").string() +
                        ": object 0 has class 'plate', which the class list does not have"));
  write_xml(root / "Annotations/b.xml", 64, 48, {{"cup", 0, 1, 10, 10}});
  EXPECT_THAT(error_of("voc_source", source_yaml(root)),
              HasSubstr("object 0 (cup) <bndbox> [xmin 0, ymin 1, xmax 10, ymax 10] is empty or outside the 64x48 "
                        "image (VOC pixels are 1 ... size)"));
  std::ofstream(root / "Annotations/b.xml") << "<annotation><size><width>64</width>";
  EXPECT_THAT(error_of("voc_source", source_yaml(root)), HasSubstr((root / "Annotations/b.xml").string() + ": not valid XML"));
  write_xml(root / "Annotations/b.xml", 32, 48, {});
  EXPECT_THAT(error_of("voc_source", source_yaml(root)),
              HasSubstr((root / "JPEGImages/b.jpg").string() + ": the image is 64x48, its annotation says 32x48"));
  write_xml(root / "Annotations/b.xml", 64, 48, {});
  fs::remove(root / "JPEGImages/c.jpg");
  EXPECT_THAT(error_of("voc_source", source_yaml(root)), HasSubstr((root / "JPEGImages/c.jpg").string() + ": no such image"));
  std::ofstream(root / "ImageSets/Main/val.txt") << "a\nb\na\n";
  EXPECT_THAT(error_of("voc_source", source_yaml(root)),
              HasSubstr((root / "ImageSets/Main/val.txt").string() + ":3: 'a' is listed twice"));
  EXPECT_THAT(error_of("voc_source", source_yaml(root, "frame_period_s: 0")), HasSubstr("must be > 0 s"));
}

// ----------------------------------------------------------------------------- detection_eval

Detections dets(std::vector<Detection> items, int w = 64, int h = 48) {
  Detections d;
  d.image_width = w;
  d.image_height = h;
  d.items = std::move(items);
  return d;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DetectionEval, GroundTruthAsDetectionsScoresOne) {
  ScratchDir dir;
  const fs::path root = make_dataset(dir.path() / "voc");
  NodeHarness src("voc_source", source_yaml(root));
  ASSERT_TRUE(ran_ok(src.run()));
  NodeHarness ev("detection_eval", "{folder: '" + (dir.path() / "eval").string() + "', labels: '" +
                                       (root / "labels.txt").string() + "', min_map: 0.99, title: GT check}");
  for (const Packet& p : src.outputs("ground_truth")) {
    Detections d = p.get<Detections>();
    std::erase_if(d.items, [](const Detection& x) { return x.difficult; });  // a detector does not flag
    ev.push("detections", d, p.timestamp());
    ev.push("ground_truth", p.get<Detections>(), p.timestamp());
  }
  ASSERT_TRUE(ran_ok(ev.run()));
  const std::string md = read_text(dir.path() / "eval/report.md");
  EXPECT_THAT(md, HasSubstr("# GT check"));
  EXPECT_THAT(md, HasSubstr("| **mAP (all points, VOC2010)** | **1.0000** |"));
  EXPECT_THAT(md, HasSubstr("| **mAP (11-point, VOC2007)** | **1.0000** |"));
  EXPECT_THAT(md, HasSubstr("| 1 | can | 1 | 0 | 1 | 1 | 0 | 1.0000 | 1.0000 | 1.0000 | 1.0000 |"));
  EXPECT_THAT(md, HasSubstr("| 2 | cup | 1 | 1 | 1 | 1 | 0 |"));
  const std::string csv = read_text(dir.path() / "eval/per_class.csv");
  EXPECT_THAT(csv, HasSubstr("class_id,class,gt,difficult,detections,tp,fp,ignored,recall,precision,ap_all_points,ap_voc07\n"
                             "1,can,1,0,1,1,0,0,1.000000,1.000000,1.000000,1.000000\n"));
  EXPECT_THAT(csv, HasSubstr("0,mAP,,,,,,,,,1.000000,1.000000\n"));
}

TEST(DetectionEval, MinMapFailsTheRunAfterTheReport) {
  ScratchDir dir;
  NodeHarness ev("detection_eval", "{folder: '" + dir.path().string() + "', min_map: 0.9, metric: voc07}");
  Detection gt = detection(1, "can", {0, 0, 10, 10});
  Detection miss = detection(1, "can", {30, 30, 40, 40});
  ev.push("detections", dets({miss}), Timestamp(1));
  ev.push("ground_truth", dets({gt}), Timestamp(1));
  ev.push("detections", dets({gt}), Timestamp(2));
  ev.push("ground_truth", dets({gt}), Timestamp(2));
  const Status s = ev.run();
  ASSERT_TRUE(s.is_error());
  // Two boxes; ranked miss, hit (equal scores keep arrival order): recall 0, 1/2; precision 0, 1/2.
  // 11-point: 0.5 for r <= 0.5 (6 points) -> 3/11 = 0.2727.
  EXPECT_THAT(s.message(), HasSubstr("mAP 0.2727 (voc07) is below min_map 0.9000; see " +
                                     (dir.path() / "report.md").string()));
  EXPECT_TRUE(fs::exists(dir.path() / "report.md"));
}

TEST(DetectionEval, BadInputsAndParameters) {
  ScratchDir dir;
  const std::string folder = "folder: '" + dir.path().string() + "'";
  {
    NodeHarness ev("detection_eval", "{" + folder + "}");
    ev.push("detections", dets({detection(1, "can", {0, 0, 10, 10})}, 640, 480), Timestamp(1));
    ev.push("ground_truth", dets({}), Timestamp(1));
    const Status s = ev.run();
    ASSERT_TRUE(s.is_error());
    EXPECT_THAT(s.message(), HasSubstr("image 0: the detections are for a 640x480 image, the ground truth for a 64x48 one"));
  }
  {
    NodeHarness ev("detection_eval", "{" + folder + "}");
    ev.push("detections", dets({detection(0, "bg", {0, 0, 10, 10})}), Timestamp(1));
    ev.push("ground_truth", dets({}), Timestamp(1));
    const Status s = ev.run();
    ASSERT_TRUE(s.is_error());
    EXPECT_THAT(s.message(), HasSubstr("detection of image 0, box 0 has class id 0 (ids start at 1)"));
  }
  {
    NodeHarness ev("detection_eval", "{" + folder + "}");
    const Status s = ev.run();
    ASSERT_TRUE(s.is_error());
    EXPECT_THAT(s.message(), HasSubstr("no image was evaluated"));
  }
  EXPECT_THAT(error_of("detection_eval", "{" + folder + ", iou_threshold: 1.0}"),
              HasSubstr("must be between 0 and 1 (exclusive)"));
  EXPECT_THAT(error_of("detection_eval", "{" + folder + ", labels: '" + (dir.path() / "none.txt").string() + "'}"),
              HasSubstr((dir.path() / "none.txt").string() + ": no such labels file"));
  std::ofstream(dir.path() / "file") << "x";
  EXPECT_THAT(error_of("detection_eval", "{folder: '" + (dir.path() / "file" / "sub").string() + "'}"),
              HasSubstr("cannot create folder"));
}

}  // namespace
}  // namespace pipekit::dataset::test
