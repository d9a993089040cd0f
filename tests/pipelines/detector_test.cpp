// The shipped detector (models/tabletop20_ssd) end to end, as pipelines run it: simulated scenes the
// model never saw (make_dataset.yaml with another camera seed than the dataset's), then
// evaluate_detector.yaml (voc_source -> ssd_detector -> detection_eval) on them.
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline_fixture.hpp"

namespace pipekit::pipelines::test {
namespace {

using ::testing::HasSubstr;

struct ClassRow {
  int gt = 0;
  int tp = 0;
  int fp = 0;
  double ap_all = 0.0;
};

/// per_class.csv: class name -> counts (classes with ground truth only), and the mAP row.
std::map<std::string, ClassRow> read_per_class(const fs::path& csv, double* map_all) {
  std::map<std::string, ClassRow> rows;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    if (f.size() < 11) continue;
    if (f[1] == "mAP") {
      *map_all = std::stod(f[10]);
      continue;
    }
    if (f[2].empty() || std::stoi(f[2]) == 0) continue;
    rows[f[1]] = ClassRow{std::stoi(f[2]), std::stoi(f[5]), std::stoi(f[6]),
                          f.size() > 10 && !f[10].empty() ? std::stod(f[10]) : 0.0};
  }
  return rows;
}

class Detector : public Pipelines {
 protected:
  /// Two new random scenes (camera seed 901: the dataset used 1), nine images each, labelled as the
  /// dataset is: objects less than half visible are difficult (ignored).
  fs::path make_scenes() {
    const fs::path voc = dir_ / "voc";
    const Process p =
        pipe_run(pipeline("make_dataset.yaml") +
                 " --deterministic --set camera.frames=2 --set camera.seed=901 --set writer.expected_images=18"
                 " --set writer.folder=" + voc.string());
    EXPECT_EQ(p.status, 0) << p.output;
    return voc / "VOCdevkit" / "VOC2007";
  }

  // In a known simulated scene, the shipped model at its own score threshold finds every (not difficult)
  // object with the right class and at least the given IoU. Ground truth as the simulator labels it
  // (annotate: objects at least a quarter visible; those under half visible are difficult and
  // ignored); the un-augmented frames only (000000, 000001). A detection of the wrong class leaves its object unfound,
  // so tp == gt per class checks the class too.
  void expect_every_object_found(const fs::path& root, double iou) {
    std::ofstream(root / "ImageSets" / "Main" / "originals.txt") << "000000\n000001\n";
    const fs::path eval = dir_ / "eval";
    // score_threshold as detector.yaml has it (the pipeline's 0.01 is for the ranking).
    std::ifstream cfg(std::string(PIPEKIT_PIPELINE_DIR) + "/../models/tabletop20_ssd/detector.yaml");
    std::string line, threshold = "0.3";
    while (std::getline(cfg, line))
      if (line.rfind("score_threshold:", 0) == 0) threshold = std::to_string(std::stod(line.substr(16)));
    const Process p =
        pipe_run(pipeline("evaluate_detector.yaml") + " --deterministic --set data.folder=" + root.string() +
                 " --set data.split=originals --set eval.folder=" + eval.string() +
                 " --set eval.iou_threshold=" + std::to_string(iou) + " --set detector.score_threshold=" + threshold);
    ASSERT_EQ(p.status, 0) << p.output;
    double map_all = 0.0;
    const auto rows = read_per_class(eval / "per_class.csv", &map_all);
    int objects = 0;
    for (const auto& [name, r] : rows) {
      EXPECT_EQ(r.tp, r.gt) << name << ": " << r.gt - r.tp << " of " << r.gt
                            << " objects not found with IoU >= " << iou;
      objects += r.gt;
    }
    EXPECT_GE(objects, 6);  // two scenes of several objects each
  }
};

// A reduced evaluate_detector run: all 18 images of the two scenes through the shipped model; the
// run itself fails below min_map.
TEST_F(Detector, EvaluateDetectorScoresTheShippedModelOnNewScenes) {
  const fs::path root = make_scenes();
  const fs::path eval = dir_ / "eval";
  const Process p =
      pipe_run(pipeline("evaluate_detector.yaml") + " --deterministic --set data.folder=" + root.string() +
               " --set data.split=trainval --set eval.folder=" + eval.string() + " --set eval.min_map=0.9");
  ASSERT_EQ(p.status, 0) << p.output;
  EXPECT_THAT(p.output, HasSubstr("over 18 images"));
  double map_all = 0.0;
  const auto rows = read_per_class(eval / "per_class.csv", &map_all);
  EXPECT_FALSE(rows.empty());
  EXPECT_GE(map_all, 0.9);
  std::ifstream md(eval / "report.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("| **mAP (11-point, VOC2007)** |"));
}

// Every object the dataset labels (difficult: under half visible, ignored), at VOC's IoU >= 0.5 and at
// the tighter IoU >= 0.7. One of these scenes has a coke can about 55 % visible, its left side behind a
// bottle: the borderline of the labels, which the previous model scored 0.16 (docs/training.md).
TEST_F(Detector, ShippedModelFindsEveryObjectOfAKnownSceneAtVocIoU) { expect_every_object_found(make_scenes(), 0.5); }

TEST_F(Detector, ShippedModelFindsEveryObjectOfAKnownSceneAtIoU07) { expect_every_object_found(make_scenes(), 0.7); }

}  // namespace
}  // namespace pipekit::pipelines::test
