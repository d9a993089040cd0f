#pragma once
// A blocking 127.0.0.1 client for the viewer's tests, with a receive timeout so a broken server fails
// the test instead of hanging it.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pipekit::viewer::test {

/// A port nobody listens on right now (bound to 0, read back, released).
inline int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(fd);
  return ntohs(a.sin_port);
}

class Client {
 public:
  explicit Client(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    timeval tv{2, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~Client() { ::close(fd_); }
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;
  [[nodiscard]] bool connected() const { return connected_; }
  void send(const std::string& s) const { ::send(fd_, s.data(), s.size(), MSG_NOSIGNAL); }
  /// Reads until `marker` is in the buffer (true) or the peer closes / times out (false).
  bool read_until(const std::string& marker) {
    while (buffer_.find(marker) == std::string::npos)
      if (!fill()) return false;
    return true;
  }
  /// Reads until at least `n` bytes are buffered.
  bool read_at_least(std::size_t n) {
    while (buffer_.size() < n)
      if (!fill()) return false;
    return true;
  }
  /// Reads until the peer closes (true) or the timeout (false).
  bool read_to_end() {
    for (;;) {
      char b[4096];
      const ssize_t k = ::recv(fd_, b, sizeof b, 0);
      if (k == 0) return true;
      if (k < 0) return false;
      buffer_.append(b, static_cast<std::size_t>(k));
    }
  }
  std::string& buffer() { return buffer_; }

 private:
  bool fill() {
    char b[4096];
    const ssize_t k = ::recv(fd_, b, sizeof b, 0);
    if (k <= 0) return false;
    buffer_.append(b, static_cast<std::size_t>(k));
    return true;
  }
  int fd_ = -1;
  bool connected_ = false;
  std::string buffer_;
};

}  // namespace pipekit::viewer::test
