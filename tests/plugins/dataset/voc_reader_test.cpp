// Reads a dataset the writer made the way a training tool would, following the layout the VOC
// devkit documents (VOCdevkit/VOC2007/{Annotations,JPEGImages,ImageSets/Main}), not the writer's
// code: every required XML element, 1-based inclusive boxes inside the image, JPEGs that decode to
// the size the XML states, ImageSets lists that agree with the files and with the objects. Then,
// when python3 has torchvision, torchvision's own VOCDetection loads it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <tinyxml2.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "test_util.hpp"

namespace pipekit::dataset::test {
namespace {

using testing::NodeHarness;

struct XmlObject {
  std::string name;
  bool truncated = false;
  bool difficult = false;
  int xmin = 0, ymin = 0, xmax = 0, ymax = 0;
};
struct XmlAnnotation {
  std::string folder, filename;
  int width = 0, height = 0, depth = 0;
  std::vector<XmlObject> objects;
};

/// The text of a required child element; records a failure when it is missing.
std::string child_text(const tinyxml2::XMLElement* parent, const char* name, const std::string& where) {
  const tinyxml2::XMLElement* e = parent == nullptr ? nullptr : parent->FirstChildElement(name);
  if (e == nullptr) {
    ADD_FAILURE() << where << ": no <" << name << ">";
    return {};
  }
  return e->GetText() == nullptr ? std::string() : std::string(e->GetText());
}

int child_int(const tinyxml2::XMLElement* parent, const char* name, const std::string& where) {
  const std::string text = child_text(parent, name, where);
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0') ADD_FAILURE() << where << ": <" << name << "> is not an integer: '" << text << "'";
  return static_cast<int>(v);
}

bool child_flag(const tinyxml2::XMLElement* parent, const char* name, const std::string& where) {
  const int v = child_int(parent, name, where);
  EXPECT_TRUE(v == 0 || v == 1) << where << ": <" << name << "> is " << v;
  return v == 1;
}

XmlAnnotation read_annotation(const fs::path& file) {
  const std::string where = file.filename().string();
  tinyxml2::XMLDocument doc;
  XmlAnnotation a;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) {
    ADD_FAILURE() << where << ": " << doc.ErrorStr();
    return a;
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  EXPECT_STREQ(root->Name(), "annotation") << where;
  a.folder = child_text(root, "folder", where);
  a.filename = child_text(root, "filename", where);
  const tinyxml2::XMLElement* source = root->FirstChildElement("source");
  EXPECT_NE(source, nullptr) << where << ": no <source>";
  EXPECT_FALSE(child_text(source, "database", where).empty());
  const tinyxml2::XMLElement* size = root->FirstChildElement("size");
  EXPECT_NE(size, nullptr) << where << ": no <size>";
  a.width = child_int(size, "width", where);
  a.height = child_int(size, "height", where);
  a.depth = child_int(size, "depth", where);
  (void)child_flag(root, "segmented", where);
  for (const tinyxml2::XMLElement* o = root->FirstChildElement("object"); o != nullptr;
       o = o->NextSiblingElement("object")) {
    XmlObject x;
    x.name = child_text(o, "name", where);
    EXPECT_FALSE(child_text(o, "pose", where).empty());
    x.truncated = child_flag(o, "truncated", where);
    x.difficult = child_flag(o, "difficult", where);
    const tinyxml2::XMLElement* b = o->FirstChildElement("bndbox");
    EXPECT_NE(b, nullptr) << where << ": an <object> without <bndbox>";
    x.xmin = child_int(b, "xmin", where);
    x.ymin = child_int(b, "ymin", where);
    x.xmax = child_int(b, "xmax", where);
    x.ymax = child_int(b, "ymax", where);
    // 1-based and inclusive: 1 <= min <= max <= size.
    EXPECT_GE(x.xmin, 1) << where;
    EXPECT_GE(x.ymin, 1) << where;
    EXPECT_LE(x.xmin, x.xmax) << where;
    EXPECT_LE(x.ymin, x.ymax) << where;
    EXPECT_LE(x.xmax, a.width) << where;
    EXPECT_LE(x.ymax, a.height) << where;
    a.objects.push_back(x);
  }
  return a;
}

std::set<std::string> stems_in(const fs::path& dir, const std::string& extension) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().extension(), extension) << "unexpected file " << e.path();
    out.insert(e.path().stem().string());
  }
  return out;
}

class VocReader : public ::testing::Test {
 protected:
  /// Five originals, three images each; "can" (class 1) in every image, "bottle" (class 2) only in
  /// the s2 group and only as a difficult object, one can touching the left border in s4.
  void SetUp() override {
    NodeHarness h("voc_writer", "{folder: '" + dir_.path().string() +
                                    "', layout: devkit, year: '2007', seed: 3, progress: off, jpeg_quality: 90}");
    cv::RNG rng(1);
    std::int64_t t = 0;
    for (int s = 0; s < 5; ++s)
      for (const std::string suffix : {"", "_noise", "_r+10"}) {
        Image im = Image::allocate(64, 48, PixelFormat::kBgr8);
        rng.fill(as_mat(im), cv::RNG::UNIFORM, 0, 256);
        std::vector<Detection> boxes = {detection(1, "can", {2, 3, 20, 30})};
        if (s == 2) boxes.push_back(detection(2, "bottle", {30, 10, 50, 40}, /*difficult=*/true));
        if (s == 4) boxes.push_back(detection(1, "can", {0, 20, 10, 47.6F}));
        h.push("annotated", sample("s" + std::to_string(s) + suffix, std::move(im), boxes), Timestamp(t++));
      }
    ::testing::internal::CaptureStderr();
    const Status st = h.run();
    summary_ = ::testing::internal::GetCapturedStderr();
    ASSERT_TRUE(ran_ok(st));
    root_ = dir_.path() / "VOCdevkit" / "VOC2007";
  }

  ScratchDir dir_;
  fs::path root_;
  std::string summary_;
};

TEST_F(VocReader, EveryImageHasACompleteAnnotationAndADecodableJpegOfThatSize) {
  const std::vector<std::string> ids = read_lines(root_ / "ImageSets" / "Main" / "trainval.txt");
  ASSERT_EQ(ids.size(), 15U);
  EXPECT_EQ(stems_in(root_ / "JPEGImages", ".jpg"), std::set<std::string>(ids.begin(), ids.end()));
  EXPECT_EQ(stems_in(root_ / "Annotations", ".xml"), std::set<std::string>(ids.begin(), ids.end()));
  for (const std::string& id : ids) {
    SCOPED_TRACE(id);
    const XmlAnnotation a = read_annotation(root_ / "Annotations" / (id + ".xml"));
    EXPECT_EQ(a.folder, "VOC2007");
    EXPECT_EQ(a.filename, id + ".jpg");
    EXPECT_EQ(a.depth, 3);
    const cv::Mat jpg = cv::imread((root_ / "JPEGImages" / a.filename).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(jpg.empty());
    EXPECT_EQ(jpg.cols, a.width);
    EXPECT_EQ(jpg.rows, a.height);
    EXPECT_EQ(jpg.channels(), a.depth);
    ASSERT_FALSE(a.objects.empty());
    // Columns 2 ... 19, rows 3 ... 29 are VOC's 3 ... 20 and 4 ... 30.
    const XmlObject& can = a.objects[0];
    EXPECT_EQ(can.name, "can");
    EXPECT_EQ(std::vector<int>({can.xmin, can.ymin, can.xmax, can.ymax}), std::vector<int>({3, 4, 20, 30}));
    EXPECT_FALSE(can.truncated);
    EXPECT_FALSE(can.difficult);
    if (id.rfind("s2", 0) == 0) {
      ASSERT_EQ(a.objects.size(), 2U);
      EXPECT_TRUE(a.objects[1].difficult);
    }
    if (id.rfind("s4", 0) == 0) {
      ASSERT_EQ(a.objects.size(), 2U);
      EXPECT_TRUE(a.objects[1].truncated);
      EXPECT_EQ(std::vector<int>({a.objects[1].xmin, a.objects[1].xmax, a.objects[1].ymax}),
                std::vector<int>({1, 10, 48}));
    }
  }
}

TEST_F(VocReader, ImageSetsAgreeWithTheFilesAndTheObjects) {
  const fs::path main = root_ / "ImageSets" / "Main";
  const std::map<std::string, std::vector<std::string>> sets = {{"train", read_lines(main / "train.txt")},
                                                                {"val", read_lines(main / "val.txt")},
                                                                {"trainval", read_lines(main / "trainval.txt")}};
  std::set<std::string> both(sets.at("train").begin(), sets.at("train").end());
  for (const std::string& v : sets.at("val")) EXPECT_TRUE(both.insert(v).second) << v << " is in train and val";
  EXPECT_EQ(both, std::set<std::string>(sets.at("trainval").begin(), sets.at("trainval").end()));
  // round(0.7 * 5 originals) = 4 originals of 3 images in training, 1 in validation.
  EXPECT_EQ(sets.at("train").size(), 12U);
  EXPECT_EQ(sets.at("val").size(), 3U);

  // The classes, in id order, from the label map; a per-class list for each of them and each set,
  // naming the set's images in the set's order with 1 (holds the class), 0 (only difficult ones)
  // or -1 (does not hold it).
  EXPECT_EQ(read_lines(root_ / "labels.txt"), std::vector<std::string>({"can", "bottle"}));
  for (const std::string cls : {"can", "bottle"})
    for (const auto& [set, ids] : sets) {
      SCOPED_TRACE(cls + "_" + set);
      const std::vector<std::string> lines = read_lines(main / (cls + "_" + set + ".txt"));
      ASSERT_EQ(lines.size(), ids.size());
      for (std::size_t i = 0; i < ids.size(); ++i) {
        char id[64];
        int flag = 99;
        ASSERT_EQ(std::sscanf(lines[i].c_str(), "%63s %d", id, &flag), 2) << lines[i];
        EXPECT_EQ(id, ids[i]);
        int want = -1;
        for (const XmlObject& o : read_annotation(root_ / "Annotations" / (ids[i] + ".xml")).objects)
          if (o.name == cls) want = std::max(want, o.difficult ? 0 : 1);
        EXPECT_EQ(flag, want) << lines[i];
      }
    }
  // The bottle is only ever difficult: 0 for its images, never 1.
  const std::string bottles = read_text(main / "bottle_trainval.txt");
  EXPECT_NE(bottles.find("s2  0\n"), std::string::npos) << bottles;
  EXPECT_EQ(bottles.find("  1\n"), std::string::npos) << bottles;
}

TEST_F(VocReader, TheSummarySaysWhatWasWritten) {
  EXPECT_THAT(summary_, ::testing::HasSubstr("node: wrote 15 images (5 originals) with 21 boxes to " + root_.string()));
  EXPECT_THAT(summary_, ::testing::HasSubstr("node:   train: 12 images (4 originals); val: 3 images (1 original)"));
  EXPECT_THAT(summary_, ::testing::ContainsRegex("node: +2 +bottle +[0-9]+ +[0-9]+ +3\n"));
  EXPECT_EQ(read_text(root_ / "label_map.pbtxt"), "item {\n  id: 1\n  name: 'can'\n}\nitem {\n  id: 2\n  name: 'bottle'\n}\n");
}

TEST_F(VocReader, TorchvisionLoadsIt) {
  // The python3 on PATH may be another installation (pyenv, a virtualenv) than the system's, where
  // Debian's python3-torchvision goes: the first of the two that has torchvision. find_spec looks for
  // the package without importing it (importing torch takes seconds).
  std::string python;
  for (const std::string candidate : {"python3", "/usr/bin/python3"}) {
    const std::string probe = candidate +
                              " -c \"import importlib.util, sys; sys.exit(importlib.util.find_spec('torchvision') is None)\""
                              " >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) {
      python = candidate;
      break;
    }
  }
  if (python.empty()) GTEST_SKIP() << "no python3 with torchvision (Debian: python3-torchvision)";
  const fs::path script = dir_.path() / "load.py";
  {
    std::FILE* f = std::fopen(script.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(
        "import sys, torchvision\n"
        "n = 0\n"
        "for image_set in ('train', 'val', 'trainval'):\n"
        "    ds = torchvision.datasets.VOCDetection(sys.argv[1], year='2007', image_set=image_set, download=False)\n"
        "    for img, target in ds:\n"
        "        a = target['annotation']\n"
        "        assert int(a['size']['width']) == img.size[0] and int(a['size']['height']) == img.size[1]\n"
        "        assert len(a['object']) >= 1\n"
        "        n += 1\n"
        "print(n)\n",
        f);
    std::fclose(f);
  }
  const std::string cmd = python + " '" + script.string() + "' '" + dir_.path().string() + "'";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char out[64] = {};
  const bool read = std::fgets(out, sizeof out, p) != nullptr;
  const int rc = ::pclose(p);
  ASSERT_EQ(rc, 0) << cmd;
  ASSERT_TRUE(read);
  EXPECT_EQ(std::string(out), "30\n");  // 12 + 3 + 15
}

}  // namespace
}  // namespace pipekit::dataset::test
