// pipe-run as an operator sees it: exit codes, messages, signals, observability flags.
#include <gmock/gmock.h>
#include <signal.h>
#include <spawn.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "pipekit/version.hpp"
#include "test_util.hpp"

extern char** environ;

namespace pipekit::engine::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kChain =
    "pipekit: 1\nname: chain\nnodes:\n  src: {type: counter_source, params: {count: 1000}}\n"
    "  p1: {type: passthrough, inputs: {in: src.out}}\n"
    "  sink: {type: null_sink, inputs: {in: {from: p1.out, queue: 4, policy: drop_oldest}}}\n";
const std::string kTestPlugins = "PIPEKIT_PLUGIN_PATH=" PIPEKIT_TEST_PLUGIN_DIR "/good";

std::string slurp(const std::string& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(PipeRun, RunsAChainAndPrintsStats) {
  TempDir d;
  const Process p = pipe_run(d.write("chain.yaml", kChain) + " --stats");
  EXPECT_EQ(p.status, 0) << p.output;
  EXPECT_THAT(p.output, HasSubstr("node  type"));
  EXPECT_THAT(p.output, ::testing::ContainsRegex("p1 +passthrough +1000 +1000 +0 +0"));
  // The age of what a node emitted, since its source's frame; a sink emits nothing ("-").
  EXPECT_THAT(p.output, HasSubstr("age p50    age p99"));
  EXPECT_THAT(p.output, ::testing::ContainsRegex("p1 +passthrough +1000 +1000 +0 +0( +[0-9.]+[num]?s){4}\n"));
  EXPECT_THAT(p.output, ::testing::ContainsRegex("sink +null_sink +1000 +0 +0 +0( +[0-9.]+[num]?s){2} +- +-\n"));
}

TEST(PipeRun, ValidateChecksWithoutRunning) {
  TempDir d;
  const std::string f = d.write("chain.yaml", kChain);
  const Process p = pipe_run("--validate " + f);
  EXPECT_EQ(p.status, 0) << p.output;
  EXPECT_EQ(p.output, f + ": ok (3 nodes, 2 edges, 0 resources)\n");
}

TEST(PipeRun, ExitsTwoWithEveryErrorAndRunsNothing) {
  TempDir d;
  const std::string f = d.write("bad.yaml",
                                "pipekit: 1\nnodes:\n  s: {type: counter_sauce}\n  p: {type: passthrough, inputs: {in: q.out}}\n");
  const Process p = pipe_run(f);
  EXPECT_EQ(p.status, 2);
  EXPECT_THAT(p.output, HasSubstr(f + ":3:13: error: unknown node type 'counter_sauce' for node 's'; closest known node "
                                      "types: counter_source"));
  EXPECT_THAT(p.output, HasSubstr(f + ":4:39: error: input 'in' of node 'p' comes from unknown node 'q'"));
  EXPECT_THAT(p.output, HasSubstr("pipe-run: 2 errors in " + f + "; nothing was run"));
}

TEST(PipeRun, MissingFileIsAnError) {
  const Process p = pipe_run("/no/such/pipeline.yaml");
  EXPECT_EQ(p.status, 2);
  EXPECT_THAT(p.output, HasSubstr("/no/such/pipeline.yaml: error: cannot read pipeline: No such file or directory"));
}

TEST(PipeRun, NodeFailureExitsOneNamingTheNode) {
  TempDir d;
  const std::string f = d.write("f.yaml", "pipekit: 1\nnodes:\n  src: {type: counter_source, params: {count: 10}}\n"
                                          "  f: {type: test_fail_at, params: {fail_at: 3}, inputs: {in: src.out}}\n"
                                          "  k: {type: null_sink, inputs: {in: f.out}}\n");
  const Process p = pipe_run(f, kTestPlugins);
  EXPECT_EQ(p.status, 1) << p.output;
  EXPECT_THAT(p.output, HasSubstr(f + ":4:6: error: node 'f' (test_fail_at): process() failed: value 3 is cursed"));
}

TEST(PipeRun, SetOverridesAParameter) {
  TempDir d;
  const Process p = pipe_run(d.write("chain.yaml", kChain) + " --set src.count=5 --stats");
  EXPECT_EQ(p.status, 0) << p.output;
  EXPECT_THAT(p.output, ::testing::ContainsRegex("sink +null_sink +5 +0"));
  const Process bad = pipe_run(d.write("chain2.yaml", kChain) + " --set src.count=-1");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.output, HasSubstr("--set 'src.count=-1': error: parameter 'count' of node 'src' (counter_source) is -1, "
                                    "below its minimum 0"));
}

TEST(PipeRun, SetPathsAreRelativeToTheWorkingDirectory) {
  // A path typed on the command line means what it means in the operator's shell, not relative to
  // the pipeline file (nor to a folder named after the --set text).
  TempDir d;
  const std::string f = d.write("pipes/frames.yaml",
                                "pipekit: 1\nnodes:\n  src: {type: image_source, params: {count: 2, width: 8, height: 8}}\n"
                                "  w: {type: image_writer, params: {folder: in_file_dir}, inputs: {image: src.image}}\n");
  std::filesystem::create_directories(d.path / "cwd");
  const Process p = pipe_run(f + " --set w.folder=out/frames", "cd " + (d.path / "cwd").string() + " &&");
  ASSERT_EQ(p.status, 0) << p.output;
  EXPECT_TRUE(std::filesystem::is_directory(d.path / "cwd" / "out" / "frames"));
  EXPECT_FALSE(std::filesystem::exists(d.path / "pipes" / "in_file_dir"));
  EXPECT_FALSE(std::filesystem::exists(d.path / "pipes" / "out"));
}

TEST(PipeRun, GraphPrintsDot) {
  TempDir d;
  const Process p = pipe_run("--graph " + d.write("chain.yaml", kChain));
  EXPECT_EQ(p.status, 0);
  EXPECT_THAT(p.output, HasSubstr("digraph \"chain\" {"));
  EXPECT_THAT(p.output, HasSubstr("\"src\" -> \"p1\" [label=\"out → in\npipekit/Int64\"];"));
}

TEST(PipeRun, DescribePrintsPortsAndParameters) {
  const Process p = pipe_run("--describe counter_source");
  EXPECT_EQ(p.status, 0);
  EXPECT_THAT(p.output, HasSubstr("Node type: counter_source"));
  EXPECT_THAT(p.output, HasSubstr("out                pipekit/Int64"));
  EXPECT_THAT(p.output, ::testing::ContainsRegex("rate_hz +float, default 0.0 \\[Hz\\], min 0"));
  const Process bad = pipe_run("--describe pasthrough");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.output, HasSubstr("pipe-run: error: unknown type 'pasthrough'; closest known types: passthrough"));
}

TEST(PipeRun, ListPluginsShowsTypesAndRefusedLibraries) {
  const Process p = pipe_run("--list-plugins");
  EXPECT_EQ(p.status, 0) << p.output;
  EXPECT_THAT(p.output, HasSubstr("libpipekit_core.so"));
  EXPECT_THAT(p.output, ::testing::ContainsRegex("node +passthrough"));
  const Process bad = pipe_run("--list-plugins", "PIPEKIT_PLUGIN_PATH=" PIPEKIT_TEST_PLUGIN_DIR "/bad_abi");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.output, HasSubstr("refused: cannot load plugin"));
  EXPECT_THAT(bad.output, HasSubstr("built against pipekit ABI version " + std::to_string(PIPEKIT_ABI_VERSION + 41)));
}

TEST(PipeRun, MissingPluginPathFolderIsAnError) {
  const Process p = pipe_run("--list-plugins", "PIPEKIT_PLUGIN_PATH=/no/such/plugins");
  EXPECT_EQ(p.status, 2);
  EXPECT_THAT(p.output, HasSubstr("PIPEKIT_PLUGIN_PATH: error: plugin folder '/no/such/plugins' does not exist"));
}

TEST(PipeRun, TraceWritesChromeTraceEvents) {
  TempDir d;
  const std::string trace = (d.path / "trace.json").string();
  const Process p = pipe_run(d.write("chain.yaml", kChain) + " --trace " + trace);
  EXPECT_EQ(p.status, 0) << p.output;
  const std::string t = slurp(trace);
  EXPECT_THAT(t, HasSubstr("{\"displayTimeUnit\":\"ns\",\"traceEvents\":["));
  EXPECT_THAT(t, HasSubstr("{\"name\":\"p1\",\"cat\":\"passthrough\",\"ph\":\"X\""));
  EXPECT_THAT(t, HasSubstr("\"ph\":\"M\""));
}

TEST(PipeRun, DeterministicRunsAreRepeatable) {
  TempDir d;
  const std::string f = d.write("c.yaml", "pipekit: 1\nnodes:\n  src: {type: counter_source, params: {rate_hz: 30}}\n"
                                          "  k: {type: null_sink, inputs: {in: src.out}}\n");
  const Process a = pipe_run(f + " --deterministic --duration 10 --stats");
  const Process b = pipe_run(f + " --deterministic --duration 10 --stats");
  EXPECT_EQ(a.status, 0) << a.output;
  EXPECT_THAT(a.output, ::testing::ContainsRegex("src +counter_source +0 +301"));
  EXPECT_THAT(b.output, ::testing::ContainsRegex("src +counter_source +0 +301"));
}

// Starts pipe-run in the background, sends it a signal, and returns its exit status.
// It waits until `ready_file` has content, so that the signal arrives while the graph runs.
int run_and_signal(const std::vector<std::string>& args, int sig, const std::string& ready_file) {
  std::vector<char*> argv;
  std::string exe = PIPEKIT_PIPE_RUN;
  argv.push_back(exe.data());
  std::vector<std::string> a = args;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return -1;
  for (int i = 0; i < 1000; ++i) {
    std::error_code ec;
    if (std::filesystem::exists(ready_file, ec) && std::filesystem::file_size(ready_file, ec) > 8) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, sig);
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

class PipeRunSignals : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(PipeRunSignals, StopsEveryNodeCleanlyAndExitsWith128PlusSignal) {
  TempDir d;
  const std::string log = (d.path / "log.txt").string();
  const std::string f = d.write("forever.yaml", "pipekit: 1\nplugin_paths: [" PIPEKIT_TEST_PLUGIN_DIR "/good]\nnodes:\n"
                                                "  src: {type: counter_source, params: {rate_hz: 200}}\n"
                                                "  log: {type: test_file_log, params: {file: " + log + "}, inputs: {in: src.out}}\n");
  const auto [sig, code] = GetParam();
  EXPECT_EQ(run_and_signal({f}, sig, log), code);
  const std::string text = slurp(log);
  EXPECT_THAT(text, HasSubstr("\n1\n"));
  EXPECT_TRUE(text.size() >= 8 && text.substr(text.size() - 8) == "stopped\n") << text;
}

INSTANTIATE_TEST_SUITE_P(IntAndTerm, PipeRunSignals,
                         ::testing::Values(std::make_pair(SIGINT, 130), std::make_pair(SIGTERM, 143)));

}  // namespace
}  // namespace pipekit::engine::test
