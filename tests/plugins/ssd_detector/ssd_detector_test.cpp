// The ssd_detector node through the SDK harness, on the tiny models of tests/data/ssd (Caffe with a
// DetectionOutput layer, a TensorFlow Object Detection API text graph, ONNX raw heads). Their weights
// are known; tools/ssd/make_test_models.py computed each model's detections on the test image below
// with numpy and wrote them to expected.txt.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "harness_util.hpp"
#include "pipekit/testing/harness.hpp"
#include "pipekit/types/image.hpp"
#include "pipekit/types/vision.hpp"

namespace pipekit::ssd {
namespace {

namespace fs = std::filesystem;
using pipekit::test_support::ran_ok;
using pipekit::testing::NodeHarness;
using ::testing::AllOf;
using ::testing::HasSubstr;

std::string data(const std::string& rel) { return std::string(PIPEKIT_SOURCE_DIR) + "/tests/data/ssd/" + rel; }

// The generator's test image: 96 x 64, grey, a red block at x 32 ... 63, y 0 ... 31 and a green block at
// x 0 ... 31, y 32 ... 63, drawn at (ox, oy) on a canvas of w x h (grey elsewhere).
Image test_image(PixelFormat f = PixelFormat::kBgr8, int w = 96, int h = 64, int ox = 0, int oy = 0) {
  Image im = Image::allocate(w, h, f, "color");
  const int n = static_cast<int>(bytes_per_pixel(f));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      int b = 128, g = 128, r = 128;
      const int lx = x - ox;
      const int ly = y - oy;
      if (lx >= 32 && lx < 64 && ly >= 0 && ly < 32) b = 0, g = 0, r = 255;
      if (lx >= 0 && lx < 32 && ly >= 32 && ly < 64) b = 0, g = 255, r = 0;
      std::uint8_t* p = im.mutable_row(y) + static_cast<std::ptrdiff_t>(x) * n;
      switch (f) {
        case PixelFormat::kRgb8: p[0] = r, p[1] = g, p[2] = b; break;
        case PixelFormat::kBgra8: p[0] = b, p[1] = g, p[2] = r, p[3] = 7; break;
        case PixelFormat::kGray8: p[0] = static_cast<std::uint8_t>((b + g + r) / 3); break;
        default: p[0] = b, p[1] = g, p[2] = r; break;
      }
    }
  }
  return im;
}

struct Expected {
  int class_id;
  std::string label;
  float score;
  float x1, y1, x2, y2;
};

std::vector<Expected> expected(const std::string& model) {
  std::ifstream in(data(model + "/expected.txt"));
  EXPECT_TRUE(in.good()) << model;
  std::vector<Expected> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    Expected e{};
    ss >> e.class_id >> e.label >> e.score >> e.x1 >> e.y1 >> e.x2 >> e.y2;
    out.push_back(e);
  }
  return out;
}

Detections run_one(const std::string& yaml, const Image& im, Timestamp ts = Timestamp(5000)) {
  NodeHarness h("ssd_detector", yaml);
  h.push("image", im, ts);
  const Status s = h.run();
  EXPECT_TRUE(ran_ok(s));
  EXPECT_EQ(h.outputs("detections").size(), 1U);
  if (h.outputs("detections").empty()) return {};
  EXPECT_EQ(h.outputs("detections")[0].timestamp().ns, ts.ns);
  return h.values<Detections>("detections")[0];
}

// The run's error (configure or process), "" if it ran.
std::string error_of(const std::string& yaml, const Image& im = test_image()) {
  try {
    NodeHarness h("ssd_detector", yaml);
    h.push("image", im, Timestamp(1));
    const Status s = h.run();
    return s.is_error() ? s.message() : std::string();
  } catch (const Error& e) {
    return e.what();
  }
}

// The expected boxes, moved by (dx, dy) and clipped to a w x h image as the node clips them.
void expect_matches(const Detections& d, const std::vector<Expected>& want, float dx = 0, float dy = 0, float w = 96,
                    float h = 64) {
  const auto cx = [&](float x) { return std::clamp(x + dx, 0.0F, w); };
  const auto cy = [&](float y) { return std::clamp(y + dy, 0.0F, h); };
  ASSERT_EQ(d.items.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    SCOPED_TRACE("detection " + std::to_string(i));
    EXPECT_EQ(d.items[i].class_id, want[i].class_id);
    EXPECT_EQ(d.items[i].label, want[i].label);
    EXPECT_NEAR(d.items[i].score, want[i].score, 2e-5);
    EXPECT_NEAR(d.items[i].box.x1, cx(want[i].x1), 2e-3);
    EXPECT_NEAR(d.items[i].box.y1, cy(want[i].y1), 2e-3);
    EXPECT_NEAR(d.items[i].box.x2, cx(want[i].x2), 2e-3);
    EXPECT_NEAR(d.items[i].box.y2, cy(want[i].y2), 2e-3);
  }
}

std::string config_of(const std::string& model) { return "{model_config: " + data(model + "/detector.yaml"); }

// --- each format loads and finds what its weights say -------------------------------------------

class Formats : public ::testing::TestWithParam<const char*> {};

TEST_P(Formats, FindTheDetectionsTheGeneratorComputed) {
  const auto want = expected(GetParam());
  ASSERT_FALSE(want.empty());
  const Detections d = run_one(config_of(GetParam()) + "}", test_image());
  EXPECT_EQ(d.frame_id, "color");
  EXPECT_EQ(d.image_width, 96);
  EXPECT_EQ(d.image_height, 64);
  expect_matches(d, want);
}

TEST_P(Formats, MapBoxesBackThroughTheRoi) {
  // The same picture at (200, 100) of a 640 x 360 frame, with the roi around it.
  const Detections d =
      run_one(config_of(GetParam()) + ", roi: [200, 100, 96, 64]}", test_image(PixelFormat::kBgr8, 640, 360, 200, 100));
  EXPECT_EQ(d.image_width, 640);
  expect_matches(d, expected(GetParam()), 200, 100, 640, 360);
}

INSTANTIATE_TEST_SUITE_P(Ssd, Formats, ::testing::Values("onnx_raw", "caffe_do", "tf_do"));

TEST(SsdDetector, TheCaffeAndOnnxModelsAgreeWhereTheirWeightsDo) {
  // Same first head and weights: the Caffe DetectionOutput and the node's own decoding + NMS of the
  // ONNX raw heads (whose second head finds nothing here) give the same detections.
  EXPECT_EQ(expected("onnx_raw").size(), expected("caffe_do").size());
  const Detections a = run_one(config_of("onnx_raw") + "}", test_image());
  const Detections b = run_one(config_of("caffe_do") + "}", test_image());
  ASSERT_EQ(a.items.size(), b.items.size());
  for (std::size_t i = 0; i < a.items.size(); ++i) {
    EXPECT_EQ(a.items[i].class_id, b.items[i].class_id);
    EXPECT_NEAR(a.items[i].box.x1, b.items[i].box.x1, 1e-3);
    EXPECT_NEAR(a.items[i].box.y2, b.items[i].box.y2, 1e-3);
  }
}

TEST(SsdDetector, RgbAndBgraImagesGiveTheSameDetectionsAsBgr) {
  const auto want = expected("onnx_raw");
  expect_matches(run_one(config_of("onnx_raw") + "}", test_image(PixelFormat::kRgb8)), want);
  expect_matches(run_one(config_of("onnx_raw") + "}", test_image(PixelFormat::kBgra8)), want);
  // gray8 is fed as three equal channels: grey blocks, no colour, nothing found.
  EXPECT_TRUE(run_one(config_of("onnx_raw") + "}", test_image(PixelFormat::kGray8)).items.empty());
}

TEST(SsdDetector, SwapRbFeedsTheOtherChannelOrder) {
  // Without the swap the network sees BGR: the red block looks blue, the green one stays green.
  const Detections d = run_one(config_of("onnx_raw") + ", swap_rb: false}", test_image());
  ASSERT_EQ(d.items.size(), 1U);
  EXPECT_EQ(d.items[0].label, "green_block");
}

TEST(SsdDetector, PipelineParametersOverrideTheModelConfig) {
  // The file says score_threshold 0.5; the best score is 0.944.
  EXPECT_TRUE(run_one(config_of("onnx_raw") + ", score_threshold: 0.95}", test_image()).items.empty());
  const auto only_green = run_one(config_of("caffe_do") + ", classes: [green_block]}", test_image());
  ASSERT_EQ(only_green.items.size(), 1U);
  EXPECT_EQ(only_green.items[0].class_id, 2);
  const auto by_id = run_one(config_of("onnx_raw") + ", classes: ['1']}", test_image());
  ASSERT_EQ(by_id.items.size(), 1U);
  EXPECT_EQ(by_id.items[0].label, "red_block");
  EXPECT_EQ(run_one(config_of("tf_do") + ", top_k: 2}", test_image()).items.size(), 2U);
}

TEST(SsdDetector, WithoutModelConfigEveryParameterComesFromThePipeline) {
  const std::string d = data("onnx_raw/");
  const Detections out = run_one(
      "{model: " + d + "model.onnx, labels: " + d + "labels.txt, input_size: [48, 32], scale: 0.00392156862745098, "
      "swap_rb: true, priors: {steps: [16, 32], feature_maps: [[3, 2], [2, 1]], min_sizes: [[16], [32]], "
      "max_sizes: [[32], [48]], aspect_ratios: [[2], [2]]}}",
      test_image());
  expect_matches(out, expected("onnx_raw"));
}

TEST(SsdDetector, WithoutLabelsTheClassesAreNamedByNumber) {
  const std::string d = data("caffe_do/");
  const Detections out = run_one("{model: " + d + "model.caffemodel, config: " + d +
                                     "deploy.prototxt, input_size: [48, 32], scale: 0.00392156862745098, swap_rb: true}",
                                 test_image());
  ASSERT_FALSE(out.items.empty());
  EXPECT_EQ(out.items[0].label, "class_1");
}

TEST(SsdDetector, DnnBackendAndTargetByName) {
  EXPECT_EQ(run_one(config_of("onnx_raw") + ", backend: opencv, target: cpu}", test_image()).items.size(), 2U);
}

TEST(SsdDetector, TheShippedModelLoadsAndRunsOnAFullFrame) {
  // models/tabletop20_ssd comes from tools/ssd/train.py; its accuracy is the trainer's to test
  // (pipelines/evaluate_detector.yaml). Here: its detector.yaml, priors and labels agree with the model
  // and the node runs it on a 1920 x 1080 frame.
  const std::string yaml = std::string(PIPEKIT_SOURCE_DIR) + "/models/tabletop20_ssd/detector.yaml";
  if (!fs::exists(yaml)) GTEST_SKIP() << "no shipped model (" << yaml << ")";
  const Detections d = run_one("{model_config: " + yaml + "}", test_image(PixelFormat::kBgr8, 1920, 1080, 900, 500));
  EXPECT_EQ(d.image_width, 1920);
  for (const Detection& det : d.items) {
    EXPECT_GE(det.class_id, 1);
    EXPECT_LE(det.class_id, 20);
    EXPECT_FALSE(det.label.empty());
    EXPECT_GE(det.box.x1, 0.0F);
    EXPECT_LE(det.box.x2, 1920.0F);
  }
}

// --- errors, pinned ---------------------------------------------------------------------------------

TEST(SsdDetectorErrors, MissingModelFile) {
  EXPECT_THAT(error_of("{model: /nonexistent/tiny.onnx, input_size: [48, 32]}"),
              HasSubstr("parameter 'model': file '/nonexistent/tiny.onnx' does not exist"));
  EXPECT_THAT(error_of("{input_size: [48, 32]}"),
              HasSubstr("parameter 'model': required: the model file (.onnx, .caffemodel or .pb), here or in model_config"));
  EXPECT_THAT(error_of("{model: " + data("caffe_do/model.caffemodel") + ", input_size: [48, 32]}"),
              HasSubstr("parameter 'config': a Caffe model needs its network description: config: <file>.prototxt"));
  EXPECT_THAT(error_of("{model_config: /nonexistent/detector.yaml}"),
              HasSubstr("parameter 'model_config': '/nonexistent/detector.yaml' does not exist or is not a file"));
}

TEST(SsdDetectorErrors, UnreadableModelFile) {
  const fs::path dir = fs::temp_directory_path() / ("ssd_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string junk = (dir / "junk.onnx").string();
  std::ofstream(junk) << "this is not a model";
  EXPECT_THAT(error_of("{model: " + junk + ", input_size: [48, 32]}"),
              HasSubstr("parameter 'model': cannot load '" + junk + "' as an ONNX model: "));
  const std::string junk_pb = (dir / "junk.pb").string();
  std::ofstream(junk_pb) << "\x01\x02\x03 nonsense";
  EXPECT_THAT(error_of("{model: " + junk_pb + ", input_size: [48, 32]}"),
              HasSubstr("parameter 'model': cannot load '" + junk_pb + "' as a TensorFlow model: "));
  const std::string odd = (dir / "model.weights").string();
  std::ofstream(odd) << "x";
  EXPECT_THAT(error_of("{model: " + odd + ", input_size: [48, 32]}"),
              HasSubstr("cannot tell the format of '" + odd +
                        "' from its extension (.onnx, .caffemodel, .pb); set format: onnx | caffe | tensorflow"));
  // A Caffe model whose prototxt is not one: the config file is named.
  EXPECT_THAT(error_of("{model: " + data("caffe_do/model.caffemodel") + ", config: " + data("tf_do/graph.pbtxt") +
                       ", input_size: [48, 32]}"),
              HasSubstr("parameter 'config': cannot load '" + data("tf_do/graph.pbtxt") +
                        "' as the network description of a Caffe model: "));
  fs::remove_all(dir);
}

TEST(SsdDetectorErrors, OutputsThatFitNeitherLayout) {
  EXPECT_THAT(error_of("{model: " + data("bad_layout/model.onnx") + ", input_size: [48, 32]}"),
              HasSubstr("parameter 'model': '" + data("bad_layout/model.onnx") +
                        "' has outputs features [1, 2, 2, 3], which fit neither layout: a DetectionOutput tensor "
                        "[1, 1, N, 7], or raw heads loc [1, P, 4] and conf [1, P, C+1]"));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", output_layout: detection_output}"),
              HasSubstr("parameter 'output_layout': '" + data("onnx_raw/model.onnx") +
                        "' has outputs conf [1, 32, 3], loc [1, 32, 4], not a DetectionOutput tensor [1, 1, N, 7]"));
  EXPECT_THAT(error_of(config_of("caffe_do") + ", output_layout: raw_heads}"),
              HasSubstr("has outputs detection_out [1, 1, 100, 7], not raw heads loc [1, P, 4] and conf [1, P, C+1]"));
}

TEST(SsdDetectorErrors, PriorsThatDoNotMatchTheModel) {
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", priors: {steps: [16], feature_maps: [[3, 2]], min_sizes: [[16]]}}"),
              HasSubstr("parameter 'priors': give 6 priors for a 48 x 32 input, but the model's loc has 32"));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", priors: {steps: [16], feature_maps: [[3, 2]], min_sizes: [[16]], "
                                                 "sizes: [1]}}"),
              HasSubstr("parameter 'priors': unknown key 'sizes'"));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", priors: {steps: [16], feature_maps: [[3, 2]], min_sizes: [[16]], "
                                                 "flip: 1}}"),
              HasSubstr("parameter 'priors': flip must be true or false"));
  // Without flip an aspect ratio gives one prior: 2 per cell, 12 in all, still not the model's 32.
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", priors: {steps: [16], feature_maps: [[3, 2]], min_sizes: [[16]], "
                                                 "aspect_ratios: [[0.5]], flip: false}}"),
              HasSubstr("parameter 'priors': give 12 priors for a 48 x 32 input, but the model's loc has 32"));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", priors: {steps: [16, 32], feature_maps: [[3, 2]], min_sizes: [[16]]}}"),
              HasSubstr("parameter 'priors': feature_maps has 1 entries, steps has 2 (one per head)"));
  EXPECT_THAT(error_of("{model: " + data("onnx_raw/model.onnx") + ", input_size: [48, 32]}"),
              HasSubstr("parameter 'priors': a raw-heads model needs its prior boxes"));
}

TEST(SsdDetectorErrors, LabelsWhoseCountDisagreesWithTheModel) {
  const fs::path dir = fs::temp_directory_path() / ("ssd_labels_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string three = (dir / "three.txt").string();
  std::ofstream(three) << "a\nb\nc\n";
  for (const char* m : {"onnx_raw", "caffe_do", "tf_do"}) {
    SCOPED_TRACE(m);
    EXPECT_THAT(error_of(config_of(m) + ", labels: " + three + "}"),
                HasSubstr("parameter 'labels': '" + three + "' names 3 classes, the model has 2 (3 scores per box, "
                          "background first)"));
  }
  const std::string gap = (dir / "gap.txt").string();
  std::ofstream(gap) << "a\n\nb\n";
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", labels: " + gap + "}"),
              HasSubstr("parameter 'labels': '" + gap + "' line 2 is empty (line i names class id i; there can be no gaps)"));
  fs::remove_all(dir);
}

TEST(SsdDetectorErrors, WrongImageType) {
  EXPECT_EQ(error_of(config_of("onnx_raw") + "}", Image::allocate(96, 64, PixelFormat::kGray16)),
            "<harness>: error: node 'node' (ssd_detector): process() failed: input image is gray16; ssd_detector takes bgr8, rgb8, bgra8 or gray8");
  EXPECT_THAT(error_of(config_of("onnx_raw") + "}", Image::allocate(96, 64, PixelFormat::kFloat32)),
              HasSubstr("input image is float32; ssd_detector takes bgr8, rgb8, bgra8 or gray8"));
}

TEST(SsdDetectorErrors, RoiOutsideTheImage) {
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", roi: [50, 0, 96, 64]}"),
              HasSubstr("roi [50, 0, 96, 64] does not fit in the 96 x 64 input image"));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", roi: [0, 0, 0, 64]}"),
              HasSubstr("parameter 'roi': must be [x, y, w, h] with x, y >= 0 and w, h >= 1"));
}

TEST(SsdDetectorErrors, BadParameters) {
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", input_size: [48]}"),
              HasSubstr("parameter 'input_size': must be [W, H] with 1 <= W, H <= 8192"));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", input_size: [64, 32]}"),
              HasSubstr("parameter 'priors': give 32 priors for a 64 x 32 input, but the model's loc has 44"));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", mean: [1, 2]}"),
              HasSubstr("parameter 'mean': must be one value or three (one per channel), not 2"));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", scale: 0}"), HasSubstr("parameter 'scale': must be a finite number > 0"));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", variances: [0.1]}"),
              HasSubstr("parameter 'variances': must be [v0, v1], both > 0"));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", cross_class_nms_threshold: 1.5}"),
              AllOf(HasSubstr("cross_class_nms_threshold"), HasSubstr("above its maximum 1")));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", classes: [blue_block]}"),
              HasSubstr("parameter 'classes': 'blue_block' is not a class of the model (classes: red_block, green_block)"));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", classes: ['3']}"),
              HasSubstr("parameter 'classes': '3' is not a class of the model"));
  // Choices are checked before anything runs, with the accepted names.
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", backend: tensorrt}"), HasSubstr("backend"));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", target: gpu}"), HasSubstr("target"));
  EXPECT_THAT(error_of(config_of("onnx_raw") + ", backend: cuda, target: cuda}"),
              HasSubstr("parameter 'backend': backend 'cuda' with target 'cuda' is not available in this OpenCV build "
                        "(available: opencv/cpu"));
}

TEST(SsdDetectorErrors, BadModelConfigFilesAreLocated) {
  const fs::path dir = fs::temp_directory_path() / ("ssd_cfg_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string f = (dir / "detector.yaml").string();
  std::ofstream(f) << "model: " << data("onnx_raw/model.onnx") << "\ninput_size: [48, 32]\nbackend: tensorrt\n";
  EXPECT_THAT(error_of("{model_config: " + f + "}"),
              HasSubstr(f + ":3:10: error: node 'node' (ssd_detector): parameter 'backend': unknown backend 'tensorrt'"));
  std::ofstream(f) << "model: " << data("onnx_raw/model.onnx") << "\nthreshold: 0.5\n";
  EXPECT_THAT(error_of("{model_config: " + f + "}"),
              HasSubstr(f + ":2:1: error: node 'node' (ssd_detector): model_config '" + f +
                        "': 'threshold' is not an ssd_detector parameter"));
  std::ofstream(f) << "model: missing.onnx\ninput_size: [48, 32]\n";  // relative to the file
  EXPECT_THAT(error_of("{model_config: " + f + "}"),
              HasSubstr("parameter 'model': file '" + (dir / "missing.onnx").string() + "' does not exist"));
  std::ofstream(f) << "input_size: [48, 32\n";
  EXPECT_THAT(error_of("{model_config: " + f + "}"), HasSubstr("model_config '" + f + "': "));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pipekit::ssd
