#include "pipekit_dataset/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace pipekit::dataset {
namespace {

std::string rate_text(double rate) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", rate);
  return text;
}

}  // namespace

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) seconds = 0;
  const auto s = static_cast<long long>(std::llround(seconds));
  char text[48];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%lld:%02lld", s / 60, s % 60);
  return text;
}

std::string progress_bar(std::uint64_t done, std::uint64_t expected, double elapsed_s, int width) {
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  if (expected == 0 || done > expected) return std::to_string(done) + " images  " + rate_text(rate) + " img/s";
  const double f = static_cast<double>(done) / static_cast<double>(expected);
  const int full = std::clamp(static_cast<int>(f * width), 0, width);
  std::string bar = "[" + std::string(static_cast<std::size_t>(full), '#') +
                    std::string(static_cast<std::size_t>(width - full), '.') + "]  ";
  bar += std::to_string(done) + "/" + std::to_string(expected) + "  " + rate_text(rate) + " img/s";
  if (rate > 0 && done < expected) bar += "  ETA " + duration_text(static_cast<double>(expected - done) / rate);
  return bar;
}

std::string progress_line(std::uint64_t done, std::uint64_t expected, double elapsed_s) {
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  std::string line = std::to_string(done) + " images written";
  if (expected != 0 && done <= expected) {
    line += " of " + std::to_string(expected);
    if (rate > 0 && done < expected) line += ", ETA " + duration_text(static_cast<double>(expected - done) / rate);
  }
  line += " (" + rate_text(rate) + "/s)";
  return line;
}

Progress::Progress(std::FILE* out, Mode mode, std::uint64_t expected, std::uint64_t every, std::string prefix)
    : out_(out), mode_(mode), expected_(expected), every_(std::max<std::uint64_t>(every, 1)), prefix_(std::move(prefix)) {}

Progress::Mode Progress::automatic(std::FILE* out, std::uint64_t expected) {
  return expected != 0 && ::isatty(::fileno(out)) == 1 ? Mode::kBar : Mode::kLines;
}

double Progress::elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

void Progress::update(std::uint64_t done) {
  switch (mode_) {
    case Mode::kOff: return;
    case Mode::kLines:
      if (done % every_ == 0) {
        std::fprintf(out_, "%s%s\n", prefix_.c_str(), progress_line(done, expected_, elapsed_s()).c_str());
        std::fflush(out_);
      }
      return;
    case Mode::kBar: {
      const Clock::time_point now = Clock::now();
      if (drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
      last_draw_ = now;
      drawn_ = true;
      // \r back to the start of the line, \033[K clears what a longer previous bar left.
      std::fprintf(out_, "\r%s%s\033[K", prefix_.c_str(), progress_bar(done, expected_, elapsed_s()).c_str());
      std::fflush(out_);
      return;
    }
  }
}

void Progress::finish(std::uint64_t done) {
  if (mode_ != Mode::kBar) return;
  std::fprintf(out_, "\r%s%s\033[K\n", prefix_.c_str(), progress_bar(done, expected_, elapsed_s()).c_str());
  std::fflush(out_);
}

}  // namespace pipekit::dataset
