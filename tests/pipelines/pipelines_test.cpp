// The shipped pipelines as an operator runs them: pipe-run on the files in pipelines/, with --set
// for the output folders and shorter runs.
#include <gmock/gmock.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pipekit::pipelines::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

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
  Process pipe_run(const std::string& args) const {
    Process p;
    const std::string cmd = "PIPEKIT_CACHE_DIR=" + (dir_ / "cache").string() + " " PIPEKIT_PIPE_RUN " " + args + " 2>&1";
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

TEST_F(Pipelines, EveryShippedPipelineValidates) {
  std::size_t checked = 0;
  for (const auto& e : fs::directory_iterator(PIPEKIT_PIPELINE_DIR)) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    const Process p = pipe_run("--validate " + e.path().string());
    EXPECT_EQ(p.status, 0) << p.output;
    EXPECT_THAT(p.output, HasSubstr(": ok ("));
    ++checked;
  }
  EXPECT_GE(checked, 3u);
}

TEST_F(Pipelines, PickDemoCarriesTheCanToTheBin) {
  const fs::path frames = dir_ / "frames";
  const Process p = pipe_run(pipeline("pick_demo.yaml") + " --deterministic --set frames.folder=" + frames.string());
  ASSERT_EQ(p.status, 0) << p.output;
  // require_hold: the close step fails unless the world attached the can to the jaws.
  EXPECT_THAT(p.output, HasSubstr("step 4 (grasp: gripper) done"));
  EXPECT_THAT(p.output, HasSubstr("step 7 (release: gripper) done"));
  EXPECT_THAT(p.output, HasSubstr("step 8 (retreat: move_to) done"));
  EXPECT_EQ(count_files(frames), 4u);  // frames 0, 15, 30, 45 of 60
}

TEST_F(Pipelines, PickDemoFailsNamingTheStepWhenTheCanIsNotThere) {
  // The can at position 3 instead of 2: the jaws close on nothing.
  const Process p = pipe_run(pipeline("pick_demo.yaml") + " --deterministic --set frames.folder=" +
                             (dir_ / "frames").string() + " --set world.position=3");
  EXPECT_EQ(p.status, 1) << p.output;
  EXPECT_THAT(p.output, HasSubstr("step 4 (grasp: gripper): the gripper closed on nothing"));
}

TEST_F(Pipelines, MakeDatasetWritesNineVocImagesPerFrame) {
  const fs::path voc = dir_ / "voc";
  const Process p = pipe_run(pipeline("make_dataset.yaml") + " --deterministic --set camera.frames=2 --set writer.expected_images=18" +
                             " --set writer.folder=" + voc.string());
  ASSERT_EQ(p.status, 0) << p.output;
  const fs::path root = voc / "VOCdevkit" / "VOC2007";
  EXPECT_EQ(count_files(root / "JPEGImages"), 18u);
  EXPECT_EQ(count_files(root / "Annotations"), 18u);
  std::ifstream train(root / "ImageSets" / "Main" / "trainval.txt");
  std::size_t lines = 0;
  for (std::string line; std::getline(train, line);) lines += line.empty() ? 0 : 1;
  EXPECT_EQ(lines, 18u);
}

}  // namespace
}  // namespace pipekit::pipelines::test
