#pragma once
// The fixture every pipeline test uses: pipe-run on a shipped pipeline, in a folder of the test's own.
#include <gmock/gmock.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pipekit::pipelines::test {

namespace fs = std::filesystem;

struct Process {
  int status = -1;
  std::string output;
};

/// A folder of its own for each test, removed at the end; also the plugin cache's folder.
class Pipelines : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/pipekit-pipelines-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  /// pipe-run with `args` (and stderr into the output), with the test's plugin cache; with a `prefix`,
  /// the command in front of it (e.g. "ip netns exec NS"), which runs pipe-run through env.
  Process pipe_run(const std::string& args, const std::string& prefix = {}) const {
    Process p;
    const std::string cache = "PIPEKIT_CACHE_DIR=" + (dir_ / "cache").string();
    const std::string cmd =
        (prefix.empty() ? cache : prefix + " env " + cache) + " " PIPEKIT_PIPE_RUN " " + args + " 2>&1";
    FILE* f = ::popen(cmd.c_str(), "r");
    if (f == nullptr) return p;
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) p.output.append(buf, n);
    const int st = ::pclose(f);
    p.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return p;
  }
  static std::string pipeline(const std::string& name) { return std::string(PIPEKIT_PIPELINE_DIR) + "/" + name; }
  static std::size_t count_files(const fs::path& dir) {
    std::size_t n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) n += e.is_regular_file() ? 1 : 0;
    return n;
  }

  fs::path dir_;
};

}  // namespace pipekit::pipelines::test
