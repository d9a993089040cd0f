#pragma once
// A small HTTP server for a live view: GET / is an HTML page with the stream in an <img>, GET /stream
// a multipart/x-mixed-replace stream of JPEG frames (what browsers show as live video). One thread
// serves every client with poll(); publish() never blocks the caller: each client is sent the newest
// frame once it has taken the previous one, the frames in between are dropped for it.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace pipekit::viewer {

class MjpegServer {
 public:
  struct Options {
    std::string bind = "127.0.0.1";  ///< IPv4 address to listen on
    int port = 8080;                 ///< 1 ... 65535
    int max_clients = 4;             ///< more connections are answered 503 and closed
    std::string title = "pipekit";   ///< the page's title
  };

  /// Listens at once; throws std::invalid_argument for an address that is not IPv4 dotted-quad and
  /// std::runtime_error when the socket cannot be bound (the port in use, a privileged port ...).
  explicit MjpegServer(Options options);
  ~MjpegServer();
  MjpegServer(const MjpegServer&) = delete;
  MjpegServer& operator=(const MjpegServer&) = delete;

  /// The newest frame, handed to every streaming client when it is ready for one. Never blocks.
  void publish(std::shared_ptr<const std::vector<std::uint8_t>> jpeg);
  /// Clients currently on /stream.
  [[nodiscard]] int stream_clients() const { return streaming_.load(std::memory_order_relaxed); }
  /// Frames handed to clients so far (each whole frame sent to one client counts once).
  [[nodiscard]] std::uint64_t frames_sent() const { return frames_sent_.load(std::memory_order_relaxed); }
  /// Stops the thread and closes every connection; idempotent.
  void stop();

  static constexpr const char* kBoundary = "pipekitframe";

 private:
  struct Client;
  void run();

  Options options_;
  int listen_fd_ = -1;
  int wake_[2] = {-1, -1};
  std::thread thread_;
  std::atomic<bool> quit_{false};
  std::atomic<int> streaming_{0};
  std::atomic<std::uint64_t> frames_sent_{0};
  std::mutex m_;
  std::shared_ptr<const std::vector<std::uint8_t>> latest_;  // guarded by m_
  std::uint64_t latest_seq_ = 0;                            // guarded by m_
};

}  // namespace pipekit::viewer
