#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pipekit/node.hpp"
#include "pipekit/types/vision.hpp"
#include "pipekit_dataset/progress.hpp"

namespace pipekit::dataset {

/// voc_writer: writes training samples as a Pascal VOC 2007/2012-layout detection dataset:
///
///   <root>/JPEGImages/<name>.jpg
///   <root>/Annotations/<name>.xml           one <object> per box, VOC's 1-based inclusive pixels
///   <root>/ImageSets/Main/train.txt, val.txt, trainval.txt
///   <root>/ImageSets/Main/<class>_train.txt, <class>_val.txt, <class>_trainval.txt  ("name  1": the
///                                           image holds the class, "name  0": only as difficult
///                                           objects, "name -1": not at all), as the VOC devkit does
///   <root>/labels.txt                       class names in id order, line k = class id k
///   <root>/label_map.pbtxt                  the same as a TensorFlow Object Detection label map
///   <root>/summary.txt                      what the summary printed at the end says
///
/// <root> is `folder` (layout: voc) or `folder`/VOCdevkit/VOC<year> (layout: devkit, where
/// torchvision's VOCDetection and most training tools look).
///
/// The split is by original scene: images are grouped by their name with `group_suffix` removed
/// (augment's suffixes "_r+10", "_noise", "_blur" ... by default), and whole groups go to training or
/// validation, so that no original has copies on both sides (that would inflate the validation
/// score with near-duplicates of training images). The groups are ranked by a hash of (seed, group)
/// and the first round(train_fraction * groups) are training: exact to rounding, seeded, and
/// independent of the order images arrive in. ImageSets are written at the end of the stream (or,
/// if the run stops early, when the node stops, with what was written so far).
///
/// A box marked difficult is written as <difficult>1</difficult> (annotate marks partly hidden
/// objects so); a box marked truncated, or that reaches the image border, as <truncated>1</truncated>. <pose> is
/// "Unspecified", <segmented> 0.
///
/// Every file is written under a temporary name and renamed when complete. The node refuses a
/// `folder` that is not empty unless `overwrite` is true; then, when the run starts, it deletes the
/// dataset's own entries there (JPEGImages, Annotations, ImageSets, labels.txt, label_map.pbtxt,
/// summary.txt, under <root>) and nothing else.
///
/// Progress goes to stderr: on a terminal with `expected_images` set, a bar redrawn in place (count,
/// rate, ETA); otherwise a line every `progress_every` images. At the end, a summary: images and
/// originals, boxes per class, train/val sizes, where it wrote.
///
/// Inputs:
///   annotated  pipekit/AnnotatedImage  bgr8 samples with unique names
/// Params:
///   folder           path     required  where the dataset goes; created if missing; relative to
///                                       the YAML file
///   layout           string   "voc"     voc: <root> = folder; devkit: folder/VOCdevkit/VOC<year>
///   year             string   "2007"    the <folder> of every annotation in the devkit layout
///   train_fraction   float    0.7       fraction of originals in training, 0..1
///   seed             int      0         seed of the split
///   group_suffix     string   augment's suffixes  regex removed from a name to get its original
///   classes          str list []        the class names in id order; [] = as the boxes say
///   overwrite        bool     false     replace the dataset in a folder that is not empty
///   jpeg_quality     int      95        0..100
///   expected_images  int      0         images the run will write (for the bar and ETA); 0 unknown
///   progress         string   "auto"    auto | bar | lines | off
///   progress_every   int      500       images between two lines when not drawing a bar
///   database         string   "pipekit simulated cell"  <source><database>
/// Example:
///   writer:
///     type: voc_writer
///     params: {folder: ../datasets/sim_voc, train_fraction: 0.7, seed: 1, expected_images: 4041}
///     inputs: {annotated: augment.augmented}
class VocWriter final : public Node {
 public:
  struct Params {
    Path folder;
    std::string layout = "voc";
    std::string year = "2007";
    double train_fraction = 0.7;
    std::int64_t seed = 0;
    std::string group_suffix = "(_r[+-][0-9]+(\\.[0-9]+)?)?(_noise|_blur)?$";
    std::vector<std::string> classes;
    bool overwrite = false;
    int jpeg_quality = 95;
    std::int64_t expected_images = 0;
    std::string progress = "auto";
    std::int64_t progress_every = 500;
    std::string database = "pipekit simulated cell";
    void visit(ParamVisitor& v) {
      v.field("folder", folder, "folder to write the dataset to; created if missing").required();
      v.field("layout", layout, "voc: the dataset in folder; devkit: in folder/VOCdevkit/VOC<year>")
          .choices({"voc", "devkit"});
      v.field("year", year, "VOC year of the devkit layout and the annotations' <folder>");
      v.field("train_fraction", train_fraction, "fraction of the originals (with all their copies) in training")
          .range(0, 1);
      v.field("seed", seed, "seed of the train/val split");
      v.field("group_suffix", group_suffix,
              "regular expression removed from an image name to get its original, for the split");
      v.field("classes", classes, "class names in id order (id 1 first); empty: as the boxes say");
      v.field("overwrite", overwrite, "replace the dataset in a folder that is not empty");
      v.field("jpeg_quality", jpeg_quality, "JPEG quality").range(0, 100);
      v.field("expected_images", expected_images, "images the run will write, for the progress bar; 0: unknown")
          .min(0);
      v.field("progress", progress, "progress on stderr: auto (a bar on a terminal, else lines), bar, lines, off")
          .choices({"auto", "bar", "lines", "off"});
      v.field("progress_every", progress_every, "images between two progress lines").min(1);
      v.field("database", database, "the annotations' <source><database>");
    }
  };
  static constexpr auto kAnnotated = Input<AnnotatedImage>{"annotated", "bgr8 samples with unique names"};

  static NodeSpec spec() {
    return NodeSpec::make<Params>("Writes samples as a Pascal VOC detection dataset, split by original")
        .input(kAnnotated);
  }
  void configure(Config& cfg) override;
  Status start(Context& ctx) override;
  Status process(Context& ctx) override;
  Status end_of_stream(Context& ctx) override;
  void stop() override;

 private:
  struct Record {
    std::string name;
    std::string group;
    std::vector<std::pair<int, bool>> boxes;  ///< class id, difficult
  };
  [[nodiscard]] std::string check_class(std::size_t index, const Detection& d, const std::string& who);
  [[nodiscard]] std::string finish(bool complete);

  Params params_;
  std::string node_id_;
  std::filesystem::path root_;
  std::string xml_folder_;
  std::regex group_suffix_;
  std::map<int, std::string> class_by_id_;
  std::map<std::string, int> id_by_class_;
  std::set<std::string> names_;
  std::vector<Record> records_;
  std::uint64_t boxes_written_ = 0;
  std::uint64_t boxes_skipped_ = 0;
  Progress::Mode progress_mode_ = Progress::Mode::kOff;
  std::unique_ptr<Progress> progress_;  ///< made in start()
  bool started_ = false;
  bool finished_ = false;
};

}  // namespace pipekit::dataset
