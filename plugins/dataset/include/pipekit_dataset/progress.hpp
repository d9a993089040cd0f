#pragma once
// The progress report of a long write: on a terminal, one bar redrawn in place (count, rate, ETA);
// otherwise a plain line every N items, so that a log file gets a handful of lines, not thousands.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace pipekit::dataset {

/// "[#########.........]  1200/4041  30.5 img/s  ETA 1:33" (`expected` known) or
/// "1200 images  30.5 img/s" (not). `width` is the number of cells of the bar.
[[nodiscard]] std::string progress_bar(std::uint64_t done, std::uint64_t expected, double elapsed_s, int width = 30);

/// "1200 images written (30.5/s)", with " of 4041, ETA 1:33" when `expected` is known.
[[nodiscard]] std::string progress_line(std::uint64_t done, std::uint64_t expected, double elapsed_s);

/// "1:33", "1:02:03", "0:07".
[[nodiscard]] std::string duration_text(double seconds);

class Progress {
 public:
  enum class Mode : std::uint8_t { kOff, kBar, kLines };

  /// `prefix` starts every line ("writer: "). A bar is redrawn at most 10 times a second.
  Progress(std::FILE* out, Mode mode, std::uint64_t expected, std::uint64_t every, std::string prefix);
  /// kBar when `out` is a terminal and `expected` is known, else kLines.
  static Mode automatic(std::FILE* out, std::uint64_t expected);

  /// `done` items are complete.
  void update(std::uint64_t done);
  /// The last redraw and the end of the bar's line.
  void finish(std::uint64_t done);
  [[nodiscard]] double elapsed_s() const;

 private:
  using Clock = std::chrono::steady_clock;
  std::FILE* out_;
  Mode mode_;
  std::uint64_t expected_;
  std::uint64_t every_;
  std::string prefix_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_draw_{};
  bool drawn_ = false;
};

}  // namespace pipekit::dataset
