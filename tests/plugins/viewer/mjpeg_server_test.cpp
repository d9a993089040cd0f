// The MJPEG server against real sockets on 127.0.0.1.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "jpeg.hpp"
#include "mjpeg_server.hpp"
#include "test_socket.hpp"

namespace pipekit::viewer::test {
namespace {

using ::testing::HasSubstr;

/// The JPEG (quality 90) of a packed BGR image.
std::shared_ptr<const std::vector<std::uint8_t>> encode(const std::vector<std::uint8_t>& px, int width, int height) {
  auto out = std::make_shared<std::vector<std::uint8_t>>();
  std::string error;
  EXPECT_TRUE(encode_jpeg_bgr(px.data(), width, height, static_cast<std::size_t>(width) * 3, 90, *out, error)) << error;
  return out;
}

std::shared_ptr<const std::vector<std::uint8_t>> jpeg_of(int width, int height, std::uint8_t b, std::uint8_t g, std::uint8_t r) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(width * height * 3));
  for (std::size_t i = 0; i < px.size(); i += 3) {
    px[i] = b;
    px[i + 1] = g;
    px[i + 2] = r;
  }
  return encode(px, width, height);
}

/// A JPEG of uniform noise, which barely compresses.
std::shared_ptr<const std::vector<std::uint8_t>> noise_jpeg(int width, int height, unsigned seed) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(width * height * 3));
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> value(0, 255);
  for (auto& p : px) p = static_cast<std::uint8_t>(value(rng));
  return encode(px, width, height);
}

bool wait_for_clients(const MjpegServer& s, int n) {
  for (int i = 0; i < 400 && s.stream_clients() != n; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return s.stream_clients() == n;
}

/// Reads one multipart part from a client on /stream; returns the JPEG bytes (empty on failure).
std::vector<std::uint8_t> read_part(Client& c) {
  std::string& buf = c.buffer();
  if (!c.read_at_least(5)) return {};
  if (buf.rfind("HTTP/", 0) == 0) {  // the response header, once
    if (!c.read_until("\r\n\r\n")) return {};
    buf.erase(0, buf.find("\r\n\r\n") + 4);
  }
  if (!c.read_until("\r\n\r\n")) return {};  // the part's header
  const std::string head = buf.substr(0, buf.find("\r\n\r\n"));
  EXPECT_THAT(head, HasSubstr("--pipekitframe"));
  EXPECT_THAT(head, HasSubstr("Content-Type: image/jpeg"));
  const auto at = head.find("Content-Length: ");
  if (at == std::string::npos) return {};
  const std::size_t length = std::stoul(head.substr(at + 16));
  const std::size_t body = head.size() + 4;
  if (!c.read_at_least(body + length + 2)) return {};
  std::vector<std::uint8_t> jpeg(buf.begin() + static_cast<std::ptrdiff_t>(body),
                                 buf.begin() + static_cast<std::ptrdiff_t>(body + length));
  EXPECT_EQ(buf.substr(body + length, 2), "\r\n");
  buf.erase(0, body + length + 2);
  return jpeg;
}

TEST(MjpegServer, StreamsMultipartJpegsABrowserCanShow) {
  const int port = free_port();
  MjpegServer server({"127.0.0.1", port, 4, "cell view"});
  Client c(port);
  ASSERT_TRUE(c.connected());
  c.send("GET /stream HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  ASSERT_TRUE(wait_for_clients(server, 1));
  server.publish(jpeg_of(64, 48, 0, 0, 255));  // red
  ASSERT_TRUE(c.read_until("\r\n\r\n"));
  const std::string header = c.buffer().substr(0, c.buffer().find("\r\n\r\n"));
  EXPECT_THAT(header, HasSubstr("HTTP/1.0 200 OK"));
  EXPECT_THAT(header, HasSubstr("Content-Type: multipart/x-mixed-replace; boundary=pipekitframe"));
  const std::vector<std::uint8_t> jpeg = read_part(c);
  ASSERT_FALSE(jpeg.empty());
  const cv::Mat im = cv::imdecode(jpeg, cv::IMREAD_COLOR);
  ASSERT_FALSE(im.empty());
  EXPECT_EQ(im.cols, 64);
  EXPECT_EQ(im.rows, 48);
  const cv::Vec3b px = im.at<cv::Vec3b>(24, 32);
  EXPECT_GT(px[2], 240);
  EXPECT_LT(px[0], 15);
  // The next frame follows on the same connection.
  server.publish(jpeg_of(32, 16, 255, 0, 0));
  const cv::Mat second = cv::imdecode(read_part(c), cv::IMREAD_COLOR);
  ASSERT_FALSE(second.empty());
  EXPECT_EQ(second.cols, 32);
  EXPECT_GE(server.frames_sent(), 2U);
}

TEST(MjpegServer, ServesThePageAnd404s) {
  const int port = free_port();
  MjpegServer server({"127.0.0.1", port, 4, "cell <view>"});
  {
    Client c(port);
    c.send("GET / HTTP/1.1\r\n\r\n");
    ASSERT_TRUE(c.read_to_end());
    EXPECT_THAT(c.buffer(), HasSubstr("200 OK"));
    EXPECT_THAT(c.buffer(), HasSubstr("text/html"));
    EXPECT_THAT(c.buffer(), HasSubstr("<img src=\"/stream\""));
    EXPECT_THAT(c.buffer(), HasSubstr("<title>cell &lt;view&gt;</title>"));
  }
  {
    Client c(port);
    c.send("GET /nope HTTP/1.1\r\n\r\n");
    ASSERT_TRUE(c.read_to_end());
    EXPECT_THAT(c.buffer(), HasSubstr("404 Not Found"));
  }
  {
    Client c(port);
    c.send("POST / HTTP/1.1\r\n\r\n");
    ASSERT_TRUE(c.read_to_end());
    EXPECT_THAT(c.buffer(), HasSubstr("405"));
  }
}

TEST(MjpegServer, ASlowClientNeverHoldsUpPublishAndGetsWholeFrames) {
  const int port = free_port();
  MjpegServer server({"127.0.0.1", port, 4, "v"});
  Client slow(port);
  slow.send("GET /stream HTTP/1.0\r\n\r\n");
  ASSERT_TRUE(wait_for_clients(server, 1));
  // 200 frames of noise (a few hundred KB each: noise does not compress) while the client reads
  // nothing: many times what the loopback socket buffers hold, so the server must drop frames. Flat
  // frames of a few KB would all fit in the buffers and prove nothing. publish() waiting for the
  // client would hang here, which ctest's timeout reports.
  std::vector<std::shared_ptr<const std::vector<std::uint8_t>>> frames;
  for (int i = 0; i < 4; ++i) frames.push_back(noise_jpeg(640, 480, static_cast<unsigned>(i)));
  ASSERT_GT(frames[0]->size(), 100'000U);
  for (int i = 0; i < 200; ++i) server.publish(frames[static_cast<std::size_t>(i % 4)]);
  // What the client then reads is whole frames; a new one after the burst still reaches it.
  const cv::Mat first = cv::imdecode(read_part(slow), cv::IMREAD_COLOR);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first.cols, 640);
  const std::uint64_t sent = server.frames_sent();
  EXPECT_LT(sent, 200U) << "frames in between are dropped for a slow client";
  server.publish(jpeg_of(320, 240, 0, 0, 0));
  std::vector<std::uint8_t> jpeg;
  for (int k = 0; k < 200 && jpeg.empty(); ++k) {  // drain what was in flight, up to the new one
    const std::vector<std::uint8_t> part = read_part(slow);
    ASSERT_FALSE(part.empty());
    const cv::Mat im = cv::imdecode(part, cv::IMREAD_COLOR);
    ASSERT_FALSE(im.empty());
    if (im.cols == 320) jpeg = part;
  }
  EXPECT_FALSE(jpeg.empty());
}

TEST(MjpegServer, RefusesClientsBeyondTheLimit) {
  const int port = free_port();
  MjpegServer server({"127.0.0.1", port, 1, "v"});
  Client first(port);
  first.send("GET /stream HTTP/1.0\r\n\r\n");
  ASSERT_TRUE(wait_for_clients(server, 1));
  Client second(port);
  ASSERT_TRUE(second.read_to_end());
  EXPECT_THAT(second.buffer(), HasSubstr("503"));
}

TEST(MjpegServer, StopClosesEveryConnection) {
  const int port = free_port();
  auto server = std::make_unique<MjpegServer>(MjpegServer::Options{"127.0.0.1", port, 4, "v"});
  Client c(port);
  c.send("GET /stream HTTP/1.0\r\n\r\n");
  ASSERT_TRUE(wait_for_clients(*server, 1));
  server->stop();
  EXPECT_TRUE(c.read_to_end()) << "the client sees the connection closed";
  server.reset();
  Client after(port);
  EXPECT_FALSE(after.connected()) << "nothing listens any more";
}

TEST(MjpegServer, BadAddressesAndPortsInUseAreClearErrors) {
  try {
    MjpegServer s({"localhost", 8080, 4, "v"});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'localhost' is not an IPv4 address (use 127.0.0.1, or 0.0.0.0 for every interface)"));
  }
  const int port = free_port();
  MjpegServer holder({"127.0.0.1", port, 4, "v"});
  try {
    MjpegServer s({"127.0.0.1", port, 4, "v"});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot listen on 127.0.0.1:" + std::to_string(port) + ": Address already in use"));
  }
}

}  // namespace
}  // namespace pipekit::viewer::test
