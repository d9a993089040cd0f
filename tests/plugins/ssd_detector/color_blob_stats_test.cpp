// color-blob-stats on a small synthetic VOC dataset: the statistics it writes are those of the blob
// pixels inside the labelled boxes, and the node reads them back.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "color_blob_core.hpp"

namespace pipekit::ssd::blob {
namespace {

namespace fs = std::filesystem;

// The L*a*b* (OpenCV 8-bit) of a BGR colour.
cv::Vec3b lab_of(cv::Vec3b bgr) {
  cv::Mat m(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2]));
  cv::Mat lab;
  cv::cvtColor(m, lab, cv::COLOR_BGR2Lab);
  return lab.at<cv::Vec3b>(0, 0);
}

class ColorBlobStats : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("blob_voc_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "Annotations");
    fs::create_directories(dir_ / "JPEGImages");
    fs::create_directories(dir_ / "ImageSets/Main");
    std::ofstream(dir_ / "labels.txt") << "red_box\ngreen_box\n";
    std::ofstream list(dir_ / "ImageSets/Main/train.txt");
    // Three images: a red 40 x 80 box and a green 60 x 60 box on the cover, at different places.
    for (int i = 0; i < 3; ++i) {
      cv::Mat im(360, 640, CV_8UC3, cv::Scalar(222, 199, 161));
      const cv::Rect red(100 + 40 * i, 100, 40, 80);
      const cv::Rect green(400, 120 + 20 * i, 60, 60);
      im(red).setTo(cv::Scalar(40, 40, 200));
      im(green).setTo(cv::Scalar(40, 180, 40));
      const std::string name = "img" + std::to_string(i);
      cv::imwrite((dir_ / "JPEGImages" / (name + ".jpg")).string(), im, {cv::IMWRITE_JPEG_QUALITY, 100});
      std::ofstream xml(dir_ / "Annotations" / (name + ".xml"));
      xml << "<annotation>\n";
      for (const auto& [label, r] : {std::pair{"red_box", red}, std::pair{"green_box", green}})
        xml << "<object><name>" << label << "</name><difficult>0</difficult><bndbox><xmin>" << r.x << "</xmin><ymin>"
            << r.y << "</ymin><xmax>" << r.x + r.width << "</xmax><ymax>" << r.y + r.height << "</ymax></bndbox></object>\n";
      xml << "</annotation>\n";
      list << name << "\n";
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  int run(const std::string& args) const {
    return std::system((std::string(COLOR_BLOB_STATS) + " " + args + " 2>" + (dir_ / "err.txt").string()).c_str());
  }
  fs::path dir_;
};

TEST_F(ColorBlobStats, LearnsEachClassFromTheBlobPixelsInItsBoxes) {
  const std::string out = (dir_ / "stats.yaml").string();
  ASSERT_EQ(run("--voc " + dir_.string() + " --set train --out " + out), 0);
  const StatsFile s = load_stats(out);
  ASSERT_EQ(s.classes.size(), 2U);
  EXPECT_EQ(s.classes[0].label, "red_box");
  EXPECT_EQ(s.classes[0].id, 1);
  EXPECT_EQ(s.classes[0].samples, 3);
  const cv::Vec3b red = lab_of({40, 40, 200});
  const cv::Vec3b green = lab_of({40, 180, 40});
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(s.classes[0].mean[static_cast<std::size_t>(c)], red[c], 3.0) << c;
    EXPECT_NEAR(s.classes[1].mean[static_cast<std::size_t>(c)], green[c], 3.0) << c;
  }
  EXPECT_NEAR(s.classes[0].mean[6], std::log(80.0 / 40.0), 0.05);  // log(height / width)
  EXPECT_NEAR(s.classes[1].mean[6], 0.0, 0.05);
  // The spread is floored: three equal boxes must not make a class infinitely strict.
  EXPECT_GE(s.classes[0].stddev[0], 2.0);
  EXPECT_GE(s.classes[0].stddev[6], 0.05);
}

TEST_F(ColorBlobStats, ErrorsNameTheFile) {
  std::ofstream(dir_ / "Annotations" / "img1.xml") << "<annotation><object><name>blue_box</name><bndbox><xmin>1</xmin>"
                                                       "<ymin>1</ymin><xmax>5</xmax><ymax>5</ymax></bndbox></object></annotation>";
  EXPECT_NE(run("--voc " + dir_.string() + " --out " + (dir_ / "s.yaml").string()), 0);
  std::ifstream err(dir_ / "err.txt");
  std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, ::testing::HasSubstr("color-blob-stats: img1: class 'blue_box' is not in labels.txt"));
}

}  // namespace
}  // namespace pipekit::ssd::blob
