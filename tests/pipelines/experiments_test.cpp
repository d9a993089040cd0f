// The paper's experiments as pipelines, in reduced form: pipelines/experiments/localisation.yaml with
// 3 objects (a can, a bottle and the waisted cup) at the paper's 4 positions, one frame per trial,
// asserting what it writes and its errors.
#include <algorithm>

#include "pipeline_fixture.hpp"

namespace pipekit::pipelines::test {
namespace {

using ::testing::HasSubstr;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t lines(const fs::path& p) {
  const std::string s = read(p);
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

// The reduced run CI makes. The pcl sampler is held to its target, which the pipeline file sets
// (MAE x, y <= 1.5 mm, height <= 2 mm; this set measures ~0.6, 0.2, 1.0 mm). The paper's method has no
// target: its bounds are regression guards above what it measures here (x ~25, y ~4 mm; the front-surface
// bias, docs/accuracy.md).
std::string reduced(const fs::path& out) {
  return " --set protocol.objects=[1,5,13] --set protocol.frames_per_trial=1"
         " --set eval_center.expected_trials=12 --set eval_pcl.expected_trials=12"
         " --set eval_center.folder=" +
         out.string() + " --set eval_pcl.folder=" + out.string();
}

TEST_F(Pipelines, LocalisationExperimentWritesItsReportsAndMeetsItsBounds) {
  const fs::path out = dir_ / "localisation";
  const Process p = pipe_run(pipeline("experiments/localisation.yaml") + " --deterministic" + reduced(out) +
                             " --set eval_center.max_mae_x_mm=35 --set eval_center.max_mae_y_mm=8");
  ASSERT_EQ(p.status, 0) << p.output;
  EXPECT_THAT(p.output, HasSubstr("all 12 trials measured"));
  for (const std::string name : {"center_depth_sampler", "pcl_depth_sampler"}) {
    SCOPED_TRACE(name);
    EXPECT_EQ(lines(out / (name + ".csv")), 13U);  // header + 12 trials x 1 frame x 1 object
    EXPECT_EQ(lines(out / (name + "_trials.csv")), 13U);
    EXPECT_GT(fs::file_size(out / (name + "_fig10.png")), 10000U);
    const std::string md = read(out / (name + ".md"));
    EXPECT_THAT(md, HasSubstr("# Localisation: " + name));
    EXPECT_THAT(md, HasSubstr("12 trials (3 objects, 4 positions)"));
    EXPECT_THAT(md, HasSubstr("| x, position 1 | 800.0 | 794.5 | 3.5 |"));
    EXPECT_THAT(md, HasSubstr("| 13 | waisted_cup | 162.2 | 159.7 |"));
  }
  EXPECT_THAT(read(out / "center_depth_sampler.md"), HasSubstr("No height was measured"));
}

TEST_F(Pipelines, LocalisationExperimentFailsWhenAnErrorExceedsItsBound) {
  const Process p = pipe_run(pipeline("experiments/localisation.yaml") + " --deterministic" + reduced(dir_ / "out") +
                             " --set protocol.objects=[1] --set eval_center.expected_trials=4"
                             " --set eval_pcl.expected_trials=4 --set eval_center.max_mae_x_mm=1");
  EXPECT_EQ(p.status, 1) << p.output;
  EXPECT_THAT(p.output, HasSubstr("eval_center"));
  EXPECT_THAT(p.output, HasSubstr("exceeds max_mae_x_mm 1.00 mm"));
}

TEST_F(Pipelines, LocalisationProtocolIsExactWithAFreeRunningCamera) {
  // Not deterministic, and every packet handed to the thread pool (inline: false): the camera renders
  // on its own thread at 30 Hz while the protocol changes the world, so frames drawn before a change
  // reach the protocol; it skips them, and every trial still gets exactly its frames.
  std::string yaml = read(pipeline("experiments/localisation.yaml"));
  for (std::size_t at = 0; (at = yaml.find("../../configs/", at)) != std::string::npos;)
    yaml.replace(at, 14, std::string(PIPEKIT_PIPELINE_DIR) + "/../configs/");
  const std::string name_line = "name: localisation\n";
  ASSERT_NE(yaml.find(name_line), std::string::npos);
  yaml.insert(yaml.find(name_line) + name_line.size(), "executor: {inline: false, threads: 2}\n");
  const fs::path file = dir_ / "localisation_threaded.yaml";
  std::ofstream(file) << yaml;
  const fs::path out = dir_ / "threaded";
  const Process p = pipe_run(file.string() + reduced(out) +
                             " --set protocol.objects=[4] --set protocol.positions=[2,4]"
                             " --set protocol.frames_per_trial=3 --set eval_center.expected_trials=2"
                             " --set eval_pcl.expected_trials=2");
  ASSERT_EQ(p.status, 0) << p.output;
  EXPECT_THAT(p.output, HasSubstr("all 2 trials measured"));
  const std::string trials = read(out / "pcl_depth_sampler_trials.csv");
  EXPECT_THAT(trials, HasSubstr(",2,4,coke_can,0.000,0.750000,0.350000,0.115500,3,3,3,"));
  EXPECT_THAT(trials, HasSubstr(",4,4,coke_can,0.000,0.600000,0.600000,0.115500,3,3,3,"));
  EXPECT_EQ(lines(out / "center_depth_sampler.csv"), 7U);
}

}  // namespace
}  // namespace pipekit::pipelines::test
