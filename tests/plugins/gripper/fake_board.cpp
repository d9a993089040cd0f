#include "fake_board.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string_view>

namespace pipekit::gripper::testing {
namespace {

constexpr std::size_t kMaxLine = 64;  // the firmware's buffer, as in docs/gripper.md
using Clock = std::chrono::steady_clock;

std::uint8_t xor_sum(const std::string& s) {
  std::uint8_t sum = 0;
  for (const char c : s) sum ^= static_cast<std::uint8_t>(c);
  return sum;
}

bool read_int(const std::string& s, int& out) {
  if (s.empty() || s.size() > 4) return false;
  for (const char c : s) {
    if (c < '0' || c > '9') return false;
  }
  out = std::atoi(s.c_str());
  return true;
}

}  // namespace

FakeBoard::FakeBoard(FakeBoardOptions options) : options_(std::move(options)) {
  silent_.store(options_.silent);
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
    error_ = std::string("posix_openpt/grantpt/unlockpt: ") + std::strerror(errno);
    if (master_ >= 0) ::close(master_);
    master_ = -1;
    return;
  }
  char name[128];
  if (::ptsname_r(master_, name, sizeof name) != 0) {
    error_ = std::string("ptsname: ") + std::strerror(errno);
    ::close(master_);
    master_ = -1;
    return;
  }
  device_ = name;
  // Open and close the slave once: from then on the master reports POLLHUP whenever no one has the
  // slave open, which is how the board notices the host opening the port (its "reset").
  const int slave = ::open(name, O_RDWR | O_NOCTTY);
  if (slave >= 0) ::close(slave);
  ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  thread_ = std::thread([this] { run(); });
}

FakeBoard::~FakeBoard() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (master_ >= 0) ::close(master_);
}

std::vector<std::string> FakeBoard::received() const {
  std::lock_guard lock(mutex_);
  return received_;
}

void FakeBoard::send_raw(const std::string& bytes) {
  std::lock_guard lock(mutex_);
  outbox_.push_back(bytes);
}

void FakeBoard::hang_up() { hang_up_.store(true); }

void FakeBoard::write_master(const std::string& bytes) {
  std::size_t done = 0;
  const auto deadline = Clock::now() + std::chrono::seconds(1);
  while (done < bytes.size() && Clock::now() < deadline && master_ >= 0) {
    const ssize_t n = ::write(master_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno != EAGAIN && errno != EINTR) {
      return;
    } else {
      pollfd p{master_, POLLOUT, 0};
      ::poll(&p, 1, 5);
    }
  }
}

void FakeBoard::reply(const std::string& text, bool with_checksum) {
  ++replies_;
  // What happens after the Nth reply (sent or dropped), once it is out.
  struct After {
    FakeBoard& board;
    ~After() {
      const FakeBoardOptions& o = board.options_;
      if (o.silent_after_replies > 0 && board.replies_ >= o.silent_after_replies) board.silent_.store(true);
      if (o.reboot_after_replies > 0 && board.replies_ == o.reboot_after_replies) board.reboot_.store(true);
    }
  } after{*this};
  if (replies_ <= options_.drop_first_replies) return;
  if (options_.drop_every_nth_reply > 0 && replies_ % options_.drop_every_nth_reply == 0) return;
  if (options_.reply_delay.count() > 0) std::this_thread::sleep_for(options_.reply_delay);
  if (!options_.noise_before_reply.empty()) write_master(options_.noise_before_reply);
  if (!options_.garbage_reply.empty()) {
    write_master(options_.garbage_reply);
    return;
  }
  std::string line = text;
  if (with_checksum) {
    char hex[4];
    std::snprintf(hex, sizeof hex, "*%02X", xor_sum(line));
    line += hex;
  }
  write_master(line + "\r\n");  // the Arduino's println() ends lines with "\r\n"
}

void FakeBoard::handle_line(const std::string& raw) {
  {
    std::lock_guard lock(mutex_);
    received_.push_back(raw);
  }
  // Pulled out after the Nth reply: the next command finds the line gone (a hang-up right after a
  // reply could swallow that reply, which is not what a test of it wants).
  if (options_.hang_up_after_replies > 0 && replies_ >= options_.hang_up_after_replies) {
    hang_up_.store(true);
    return;
  }
  if (silent_.load()) return;
  std::string line = raw;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.empty()) return;
  for (const char c : line) {
    if (c < 0x20 || c > 0x7e) {
      reply("ERR #0 2 bad format", false);
      return;
    }
  }

  bool with_checksum = false;
  if (line.size() >= 3 && line[line.size() - 3] == '*') {
    const std::string body = line.substr(0, line.size() - 3);
    char hex[4];
    std::snprintf(hex, sizeof hex, "%02X", xor_sum(body));
    if (line.compare(line.size() - 2, 2, hex) != 0) {
      reply("ERR #0 4 bad checksum", false);
      return;
    }
    line = body;
    with_checksum = true;
  }
  // "<cmd>[ <arg>] #<seq>": the sequence number is the last word.
  const auto hash = line.rfind(" #");
  int seq = 0;
  if (hash == std::string::npos || !read_int(line.substr(hash + 2), seq) || seq < 1 || seq > 9999) {
    reply("ERR #0 2 bad format", with_checksum);
    return;
  }
  const std::string head = line.substr(0, hash);
  const std::string tag = " #" + std::to_string(seq + options_.sequence_offset);
  if (options_.force_error != 0) {
    reply("ERR" + tag + " " + std::to_string(options_.force_error) + " forced", with_checksum);
    return;
  }
  int target = -1;
  if (head == "O") {
    target = options_.max_deg;
  } else if (head == "C") {
    target = options_.min_deg;
  } else if (head == "S") {
    reply("OK" + tag + " " + std::to_string(angle_.load()), with_checksum);
    return;
  } else if (head.size() > 2 && head[0] == 'A' && head[1] == ' ') {
    if (!read_int(head.substr(2), target)) {
      reply("ERR" + tag + " 2 bad format", with_checksum);
      return;
    }
    if (target < options_.min_deg || target > options_.max_deg) {
      reply("ERR" + tag + " 5 angle out of range", with_checksum);
      return;
    }
  } else if (head.empty() || std::string_view("OCAS").find(head[0]) == std::string_view::npos) {
    reply("ERR" + tag + " 1 unknown command", with_checksum);
    return;
  } else {
    reply("ERR" + tag + " 2 bad format", with_checksum);
    return;
  }
  angle_.store(target);
  reply("OK" + tag + " " + std::to_string(target), with_checksum);
}

void FakeBoard::run() {
  bool connected = false;
  bool banner_sent = false;
  Clock::time_point opened_at;
  std::string line;
  bool discarding = false;
  Clock::time_point last_byte;
  std::chrono::milliseconds boot_time = options_.banner_delay;
  while (!stop_.load()) {
    if (hang_up_.load()) {
      ::close(master_);
      master_ = -1;
      return;
    }
    pollfd p{master_, POLLIN, 0};
    ::poll(&p, 1, 2);
    const bool host_open = !(p.revents & POLLHUP);
    if (host_open && (!connected || reboot_.exchange(false))) {  // the port was opened, or a reboot
      boot_time = connected ? options_.reboot_delay : options_.banner_delay;
      ++boots_;
      connected = true;
      banner_sent = false;
      opened_at = Clock::now();
      angle_.store(-1);
      line.clear();
      discarding = false;
    } else if (!host_open) {
      connected = false;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    if (!banner_sent && Clock::now() - opened_at >= boot_time) {
      banner_sent = true;
      if (!options_.boot_noise.empty()) write_master(options_.boot_noise);
      if (options_.send_banner) {
        const std::string banner = options_.banner.empty()
                                       ? "READY gripper v1 min=" + std::to_string(options_.min_deg) +
                                             " max=" + std::to_string(options_.max_deg)
                                       : options_.banner;
        write_master(banner + "\r\n");
      }
    }
    std::vector<std::string> outbox;
    {
      std::lock_guard lock(mutex_);
      outbox.swap(outbox_);
    }
    for (const auto& bytes : outbox) write_master(bytes);

    char buffer[256];
    const ssize_t n = ::read(master_, buffer, sizeof buffer);
    if (n <= 0) continue;
    // Bytes that arrive while the board is still booting are lost, as in the UNO's bootloader.
    if (!banner_sent) continue;
    // A partial line left alone for 100 ms is dropped, as the firmware does.
    if (Clock::now() - last_byte > std::chrono::milliseconds(100)) {
      line.clear();
      discarding = false;
    }
    last_byte = Clock::now();
    for (ssize_t i = 0; i < n; ++i) {
      const char c = buffer[i];
      if (c == '\n') {
        if (discarding) {
          discarding = false;
          reply("ERR #0 3 line too long", false);
        } else {
          handle_line(line);
        }
        line.clear();
      } else if (!discarding) {
        line += c;
        if (line.size() > kMaxLine + 1) {  // +1: room for a '\r' before the '\n'
          discarding = true;
          line.clear();
        }
      }
    }
  }
}

}  // namespace pipekit::gripper::testing
