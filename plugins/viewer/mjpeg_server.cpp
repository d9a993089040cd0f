#include "mjpeg_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace pipekit::viewer {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kMaxRequest = 8192;
constexpr auto kRequestTimeout = std::chrono::seconds(5);
constexpr auto kStallTimeout = std::chrono::seconds(10);

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string response(const char* status, const char* type, const std::string& body) {
  return std::string("HTTP/1.0 ") + status + "\r\nContent-Type: " + type + "\r\nContent-Length: " + std::to_string(body.size()) +
         "\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n" + body;
}

}  // namespace

struct MjpegServer::Client {
  int fd = -1;
  enum class State : std::uint8_t { kRequest, kReply, kStream } state = State::kRequest;
  std::string request;
  std::vector<std::uint8_t> out;
  std::size_t sent = 0;
  std::uint64_t frame_seq = 0;  // the last frame queued for it
  bool frame_in_out = false;
  Clock::time_point since = Clock::now();  // request start, or the start of the frame in flight
};

MjpegServer::MjpegServer(Options options) : options_(std::move(options)) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(options_.port));
  if (::inet_pton(AF_INET, options_.bind.c_str(), &addr.sin_addr) != 1)
    throw std::invalid_argument("'" + options_.bind + "' is not an IPv4 address (use 127.0.0.1, or 0.0.0.0 for every interface)");
  if (options_.port < 1 || options_.port > 65535)
    throw std::invalid_argument("port " + std::to_string(options_.port) + " is outside 1 ... 65535");
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw std::runtime_error(std::string("socket() failed: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(listen_fd_, 8) != 0) {
    const int e = errno;
    ::close(listen_fd_);
    listen_fd_ = -1;
    throw std::runtime_error("cannot listen on " + options_.bind + ":" + std::to_string(options_.port) + ": " + std::strerror(e) +
                             (e == EADDRINUSE ? " (another program holds the port: choose another)" : ""));
  }
  if (::pipe2(wake_, O_NONBLOCK | O_CLOEXEC) != 0) {
    const int e = errno;
    ::close(listen_fd_);
    listen_fd_ = -1;
    throw std::runtime_error(std::string("pipe2() failed: ") + std::strerror(e));
  }
  thread_ = std::thread([this] { run(); });
}

MjpegServer::~MjpegServer() { stop(); }

void MjpegServer::stop() {
  if (!thread_.joinable()) return;
  quit_.store(true);
  const char b = 'q';
  [[maybe_unused]] const auto n = ::write(wake_[1], &b, 1);
  thread_.join();
  ::close(listen_fd_);
  ::close(wake_[0]);
  ::close(wake_[1]);
  listen_fd_ = wake_[0] = wake_[1] = -1;
}

void MjpegServer::publish(std::shared_ptr<const std::vector<std::uint8_t>> jpeg) {
  {
    std::lock_guard lk(m_);
    latest_ = std::move(jpeg);
    ++latest_seq_;
  }
  const char b = 'f';
  [[maybe_unused]] const auto n = ::write(wake_[1], &b, 1);  // a full pipe already means "wake up"
}

void MjpegServer::run() {
  std::vector<Client> clients;
  std::vector<pollfd> fds;
  const std::string page = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + html_escape(options_.title) +
                           "</title></head>\n<body style=\"margin:0;background:#222\"><img src=\"/stream\" alt=\"" +
                           html_escape(options_.title) + "\" style=\"max-width:100%\"></body></html>\n";
  const auto close_client = [&](std::size_t i) {
    if (clients[i].state == Client::State::kStream) streaming_.fetch_sub(1);
    ::close(clients[i].fd);
    clients.erase(clients.begin() + static_cast<std::ptrdiff_t>(i));
  };
  const auto queue_frame = [&](Client& c) {
    std::shared_ptr<const std::vector<std::uint8_t>> frame;
    std::uint64_t seq = 0;
    {
      std::lock_guard lk(m_);
      frame = latest_;
      seq = latest_seq_;
    }
    if (frame == nullptr || seq == c.frame_seq) return;
    const std::string head = std::string("--") + kBoundary + "\r\nContent-Type: image/jpeg\r\nContent-Length: " +
                             std::to_string(frame->size()) + "\r\n\r\n";
    c.out.insert(c.out.end(), head.begin(), head.end());
    c.out.insert(c.out.end(), frame->begin(), frame->end());
    c.out.push_back('\r');
    c.out.push_back('\n');
    c.frame_seq = seq;
    c.frame_in_out = true;
    c.since = Clock::now();
  };
  while (!quit_.load()) {
    fds.clear();
    fds.push_back({listen_fd_, POLLIN, 0});
    fds.push_back({wake_[0], POLLIN, 0});
    for (const Client& c : clients)
      fds.push_back({c.fd, static_cast<short>(c.state == Client::State::kRequest ? POLLIN : c.sent < c.out.size() ? POLLOUT : POLLIN), 0});
    if (::poll(fds.data(), fds.size(), 200) < 0 && errno != EINTR) break;
    if (quit_.load()) break;
    if ((fds[1].revents & POLLIN) != 0) {
      char buf[256];
      while (::read(wake_[0], buf, sizeof buf) > 0) {
      }
    }
    // Existing clients first (their pollfd entries are in the same order), then new ones.
    const auto now = Clock::now();
    for (std::size_t i = clients.size(); i-- > 0;) {
      Client& c = clients[i];
      const short rev = fds[2 + i].revents;
      if ((rev & (POLLERR | POLLNVAL)) != 0) {
        close_client(i);
        continue;
      }
      if (c.state == Client::State::kRequest) {
        if ((rev & (POLLIN | POLLHUP)) != 0) {
          char buf[1024];
          const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
          if (n <= 0 && !(n < 0 && (errno == EAGAIN || errno == EINTR))) {
            close_client(i);
            continue;
          }
          if (n > 0) c.request.append(buf, static_cast<std::size_t>(n));
        }
        const auto end = c.request.find("\r\n\r\n") != std::string::npos ? c.request.find("\r\n\r\n") : c.request.find("\n\n");
        if (end == std::string::npos) {
          if (c.request.size() > kMaxRequest || now - c.since > kRequestTimeout) close_client(i);
          continue;
        }
        const std::string line = c.request.substr(0, c.request.find_first_of("\r\n"));
        const auto sp1 = line.find(' ');
        const auto sp2 = line.find(' ', sp1 == std::string::npos ? 0 : sp1 + 1);
        const std::string method = line.substr(0, sp1);
        const std::string path = sp1 == std::string::npos ? "" : line.substr(sp1 + 1, sp2 == std::string::npos ? std::string::npos : sp2 - sp1 - 1);
        std::string reply;
        if (method != "GET") {
          reply = response("405 Method Not Allowed", "text/plain", "only GET\n");
        } else if (path == "/" || path == "/index.html") {
          reply = response("200 OK", "text/html; charset=utf-8", page);
        } else if (path == "/stream") {
          c.state = Client::State::kStream;
          streaming_.fetch_add(1);
          reply = std::string("HTTP/1.0 200 OK\r\nContent-Type: multipart/x-mixed-replace; boundary=") + kBoundary +
                  "\r\nCache-Control: no-cache\r\nPragma: no-cache\r\nConnection: close\r\n\r\n";
        } else {
          reply = response("404 Not Found", "text/plain", "not found: / (the page) and /stream (the MJPEG stream)\n");
        }
        if (c.state != Client::State::kStream) c.state = Client::State::kReply;
        c.out.assign(reply.begin(), reply.end());
        c.sent = 0;
        if (c.state == Client::State::kStream) queue_frame(c);
        continue;
      }
      // Replying or streaming.
      if (c.sent < c.out.size() && (rev & POLLOUT) != 0) {
        const ssize_t n = ::send(c.fd, c.out.data() + c.sent, c.out.size() - c.sent, MSG_NOSIGNAL);
        if (n < 0 && errno != EAGAIN && errno != EINTR) {
          close_client(i);
          continue;
        }
        if (n > 0) c.sent += static_cast<std::size_t>(n);
      } else if (c.sent >= c.out.size() && (rev & (POLLIN | POLLHUP)) != 0) {
        char buf[256];
        const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
        if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {  // the client went away
          close_client(i);
          continue;
        }
      }
      if (c.sent >= c.out.size()) {
        if (c.state == Client::State::kReply) {
          close_client(i);
          continue;
        }
        if (c.frame_in_out) frames_sent_.fetch_add(1);
        c.frame_in_out = false;
        c.out.clear();
        c.sent = 0;
        queue_frame(c);
      } else if (c.state == Client::State::kStream && now - c.since > kStallTimeout) {
        close_client(i);  // a client that takes nothing for this long is gone
        continue;
      }
    }
    if ((fds[0].revents & POLLIN) != 0) {
      for (;;) {
        const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) break;
        if (static_cast<int>(clients.size()) >= options_.max_clients) {
          const std::string busy = response("503 Service Unavailable", "text/plain", "too many viewers\n");
          [[maybe_unused]] const auto n = ::send(fd, busy.data(), busy.size(), MSG_NOSIGNAL);
          ::close(fd);
          continue;
        }
        Client c;
        c.fd = fd;
        clients.push_back(std::move(c));
      }
    }
  }
  for (const Client& c : clients) ::close(c.fd);
  streaming_.store(0);
}

}  // namespace pipekit::viewer
