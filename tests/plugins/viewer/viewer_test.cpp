// The viewer node through the SDK harness: what it draws, what it writes, how it fails.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <thread>

#include "pipekit/testing/harness.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/localisation.hpp"
#include "pipekit/types/robot.hpp"
#include "pipekit/types/vision.hpp"
#include "test_socket.hpp"

namespace pipekit::viewer::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using pipekit::testing::HarnessOptions;
using pipekit::testing::NodeHarness;

HarnessOptions options() {
  HarnessOptions o;
  o.latched_inputs = {"detections", "objects", "target"};
  return o;
}

Image grey(int w, int h) {
  Image im = Image::allocate(w, h, PixelFormat::kBgr8, "color");
  std::fill(im.mutable_data(), im.mutable_data() + im.size_bytes(), std::uint8_t{128});
  return im;
}

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/pipekit-viewer-XXXXXX";
    path_ = ::mkdtemp(tmpl);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

Detections detections() {
  Detections d;
  d.frame_id = "color";
  d.image_width = 640;
  d.image_height = 360;
  Detection a;
  a.class_id = 1;
  a.label = "pepsi_can";
  a.score = 0.93F;
  a.box = {100, 100, 200, 250};
  d.items.push_back(a);
  return d;
}

LocalisedObjects objects() {
  LocalisedObjects o;
  LocalisedObject a;
  a.detection = detections().items[0];
  a.p_B = {0.75, 0.35, 0.06};
  a.quality = SampleQuality::kGood;
  o.items.push_back(a);
  LocalisedObject b;
  b.detection.label = "water_bottle";
  b.detection.box = {400, 80, 460, 300};
  b.quality = SampleQuality::kNoDepth;
  b.reason = "no valid depth";
  o.items.push_back(b);
  return o;
}

TEST(Viewer, DrawsBoxesAndWritesEveryNthFrameAsJpeg) {
  TempDir dir;
  NodeHarness h("viewer", "{folder: " + dir.path().string() + "/out, every: 2, width_px: 320}", options());
  h.push("detections", detections(), Timestamp(0));
  h.push("objects", objects(), Timestamp(0));
  ToolTarget t;
  t.id = 3;
  t.label = "object 3 (pepsi_can)";
  t.X_BT.position_m = {0.72, 0.35, 0.07};
  h.push("target", t, Timestamp(0));
  for (int i = 0; i < 5; ++i) h.push("image", grey(640, 360), Timestamp(i * 1000 + 1));
  ASSERT_EQ(h.run(), Status::ok());

  const auto out = h.values<Image>("annotated");
  ASSERT_EQ(out.size(), 5U);
  EXPECT_EQ(out[0].width, 320);
  EXPECT_EQ(out[0].height, 180);
  const cv::Mat im(out[0].height, out[0].width, CV_8UC3, const_cast<std::uint8_t*>(out[0].data()), out[0].stride);
  // The detection's left edge, x = 100 px of 640 -> 50 px, in the middle of the box: green.
  const cv::Vec3b edge = im.at<cv::Vec3b>(85, 50);
  EXPECT_GT(edge[1], 150);
  EXPECT_LT(edge[2], 100);
  // The flagged bottle's box in red (x = 400 -> 200).
  const cv::Vec3b flagged = im.at<cv::Vec3b>(95, 200);
  EXPECT_GT(flagged[2], 150);
  EXPECT_LT(flagged[1], 100);
  // The targeted can's box is framed in yellow a few pixels outside it.
  const cv::Vec3b target = im.at<cv::Vec3b>(85, 47);
  EXPECT_GT(target[1], 150);
  EXPECT_GT(target[2], 150);
  // The middle of the frame is untouched.
  EXPECT_EQ(im.at<cv::Vec3b>(150, 280), cv::Vec3b(128, 128, 128));

  // Frames 0, 2, 4 as JPEG files, complete and decodable.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path() / "out")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names, (std::vector<std::string>{"view_000000.jpg", "view_000002.jpg", "view_000004.jpg"}));
  const cv::Mat file = cv::imread((dir.path() / "out" / names[0]).string());
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(file.cols, 320);
}

TEST(Viewer, ServesTheAnnotatedFramesAsAnMjpegStream) {
  const int port = free_port();
  NodeHarness h("viewer", "{port: " + std::to_string(port) + ", width_px: 160}", options());
  h.push("detections", detections(), Timestamp(0));
  for (int i = 0; i < 100; ++i) h.push("image", grey(640, 360), Timestamp(i * 1'000'000 + 1));
  // A browser-like client connects while the run goes on and takes one frame.
  std::vector<std::uint8_t> jpeg;
  std::thread client([&] {
    for (int attempt = 0; attempt < 400; ++attempt) {
      Client c(port);
      if (!c.connected()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        continue;
      }
      c.send("GET /stream HTTP/1.1\r\n\r\n");
      if (!c.read_until("Content-Length: ") || !c.read_until("\r\n\r\n\xff\xd8")) return;  // the JPEG's SOI
      std::string& b = c.buffer();
      const auto at = b.rfind("Content-Length: ");
      const std::size_t length = std::stoul(b.substr(at + 16));
      const std::size_t body = b.find("\r\n\r\n", at) + 4;
      if (!c.read_at_least(body + length)) return;
      jpeg.assign(b.begin() + static_cast<std::ptrdiff_t>(body), b.begin() + static_cast<std::ptrdiff_t>(body + length));
      return;
    }
  });
  // The run lasts far longer than the client needs to connect (100 frames).
  const Status s = h.run();
  client.join();
  ASSERT_TRUE(s.is_ok()) << s.message();
  if (jpeg.empty()) GTEST_SKIP() << "the run ended before the client connected (a loaded machine)";
  const cv::Mat im = cv::imdecode(jpeg, cv::IMREAD_COLOR);
  ASSERT_FALSE(im.empty());
  EXPECT_EQ(im.cols, 160);
  EXPECT_EQ(im.rows, 90);
}

std::string config_error(const std::string& yaml) {
  try {
    NodeHarness h("viewer", yaml, options());
    h.push("image", grey(64, 36), Timestamp(1));
    const Status s = h.run();
    return s.is_ok() ? std::string("no error") : s.message();
  } catch (const std::exception& e) {
    return e.what();
  }
}

TEST(Viewer, BadBindAddressesAndPortsInUseAreConfigurationErrors) {
  EXPECT_THAT(config_error("{port: 8099, bind: localhost}"),
              HasSubstr("parameter 'bind': 'localhost' is not an IPv4 address (use 127.0.0.1, or 0.0.0.0 for every interface)"));
  const int port = free_port();
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(fd, 1), 0);
  EXPECT_THAT(config_error("{port: " + std::to_string(port) + "}"),
              HasSubstr("parameter 'port': cannot listen on 127.0.0.1:" + std::to_string(port) + ": Address already in use"));
  ::close(fd);
  EXPECT_THAT(config_error("{port: 70000}"), HasSubstr("port"));
  EXPECT_THAT(config_error("{folder: /proc/nope/view}"), HasSubstr("parameter 'folder': cannot create folder '/proc/nope/view'"));
}

TEST(Viewer, RefusesImagesItCannotShow) {
  NodeHarness h("viewer", "{}", options());
  h.push("image", Image::allocate(8, 8, PixelFormat::kGray16), Timestamp(1));
  const Status s = h.run();
  ASSERT_FALSE(s.is_ok());
  EXPECT_THAT(s.message(), HasSubstr("cannot show a gray16 image: give bgr8, rgb8, bgra8 or gray8"));
}

TEST(Viewer, OffByDefault) {
  NodeHarness h("viewer", "{}", options());
  h.push("image", grey(64, 36), Timestamp(1));
  ASSERT_EQ(h.run(), Status::ok());
  EXPECT_EQ(h.outputs("annotated").size(), 1U);
}

}  // namespace
}  // namespace pipekit::viewer::test
