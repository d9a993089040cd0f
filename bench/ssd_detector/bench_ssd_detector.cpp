// bench_ssd_detector: per-frame cost of the detectors on a 1920 x 1080 bgr8 frame.
//
//   SsdNode/<model>         ssd_detector's process(): crop + INTER_AREA resize + normalise into a reused
//                           blob, forward, decode + NMS (or DetectionOutput parsing), map to pixels
//   OpenCvSample/<model>    OpenCV's sample pipeline on the same model and frame: cv::dnn::blobFromImage
//                           (its default INTER_LINEAR resize), setInput, forward, the same decoding
//   ColorBlob               color_blob_detector's process()
//   Resize                  cv::resize alone, INTER_AREA / INTER_LINEAR, integer / non-integer factor
//   DecodeNms               decoding + per-class NMS alone on the previous model D's 9,024 priors
//
// Models: the ONNX test model (tests/data/ssd/onnx_raw), the shipped models/tabletop20_ssd (skipped
// with a message when absent), and any detector.yaml given in $SSD_BENCH_MODELS (colon-separated).
//
//   build/bin/bench_ssd_detector --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
//
// Time is wall-clock; CPU is the whole process's CPU time (OpenCV's worker threads included), which on
// a busy machine tells more than the wall-clock figure.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "color_blob_detector.hpp"
#include "pipekit/node.hpp"
#include "ssd_core.hpp"
#include "ssd_detector.hpp"

namespace {

using namespace pipekit;
namespace fs = std::filesystem;

std::string source(const std::string& rel) { return std::string(PIPEKIT_SOURCE_DIR) + "/" + rel; }

class BenchConfig final : public Config {
 public:
  explicit BenchConfig(Value params) : params_(std::move(params)) {}
  [[nodiscard]] const std::string& node_id() const override { return id_; }
  [[nodiscard]] const Value& param_values() const override { return params_; }
  [[nodiscard]] SourceLocation location() const override { return {}; }

 protected:
  [[nodiscard]] std::shared_ptr<Resource> resource_for(std::string_view) const override { return nullptr; }

 private:
  std::string id_ = "detector";
  Value params_;
};

/// One input, one output; what is emitted is kept until the next call.
class BenchContext final : public Context {
 public:
  BenchContext(const void* in_key, const void* out_key, Packet packet) : in_key_(in_key), out_key_(out_key) {
    packet_ = std::move(packet);
    inputs_ = &packet_;
    input_keys_ = &in_key_;
    n_inputs_ = 1;
    output_keys_ = &out_key_;
    n_outputs_ = 1;
    timestamp_ = packet_.timestamp();
  }
  [[nodiscard]] Timestamp now() const override { return Timestamp(0); }
  void wake_at(Timestamp) override {}
  [[nodiscard]] bool deterministic() const override { return true; }
  [[nodiscard]] bool stop_requested() const override { return false; }
  [[nodiscard]] const std::string& node_id() const override { return id_; }
  void log(LogLevel, std::string_view) override {}
  Packet last;

 protected:
  void emit_packet(std::size_t, Packet&& p) override { last = std::move(p); }
  std::uint64_t next_sequence(std::size_t) override { return seq_++; }

 private:
  const void* in_key_;
  const void* out_key_;
  Packet packet_;
  std::string id_ = "detector";
  std::uint64_t seq_ = 0;
};

// A 1920 x 1080 frame of the simulated cell when the dataset is there, else a synthetic table.
cv::Mat frame_bgr() {
  const std::string jpg = source("datasets/sim_voc/VOCdevkit/VOC2007/JPEGImages/000000.jpg");
  cv::Mat m = cv::imread(jpg, cv::IMREAD_COLOR);
  if (m.empty() || m.cols != 1920 || m.rows != 1080) {
    m = cv::Mat(1080, 1920, CV_8UC3, cv::Scalar(222, 199, 161));
    cv::rectangle(m, cv::Rect(800, 400, 60, 120), cv::Scalar(40, 40, 200), cv::FILLED);
    cv::rectangle(m, cv::Rect(1000, 420, 70, 180), cv::Scalar(30, 160, 40), cv::FILLED);
  }
  return m;
}

Image to_image(const cv::Mat& m) {
  Image im = Image::allocate(m.cols, m.rows, PixelFormat::kBgr8, "color");
  for (int y = 0; y < m.rows; ++y) std::memcpy(im.mutable_row(y), m.ptr(y), static_cast<std::size_t>(m.cols) * 3);
  return im;
}

void node_case(benchmark::State& state, const std::string& yaml) {
  if (!fs::exists(yaml)) {
    state.SkipWithError(("model not found: " + yaml).c_str());
    return;
  }
  ssd::SsdDetector node;
  BenchConfig cfg(Value(Value::Map{{"model_config", Value(yaml)}}));
  try {
    node.configure(cfg);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  BenchContext ctx(&ssd::SsdDetector::kImage, &ssd::SsdDetector::kDetections,
                   Packet::make<Image>(Timestamp(1), 0, to_image(frame_bgr())));
  std::size_t found = 0;
  for (auto _ : state) {
    const Status s = node.process(ctx);
    if (!s.is_ok()) {
      state.SkipWithError(s.message().c_str());
      break;
    }
    found = ctx.last.get<Detections>().items.size();
  }
  state.counters["detections"] = static_cast<double>(found);
}

// OpenCV's sample pipeline (samples/dnn/object_detection.cpp) on the same model: the parameters
// come from the same detector.yaml; the frame is handed over cropped to the model's roi (a view, no
// copy), and the boxes are decoded and mapped back with the node's own functions.
void sample_case(benchmark::State& state, const std::string& yaml) {
  if (!fs::exists(yaml)) {
    state.SkipWithError(("model not found: " + yaml).c_str());
    return;
  }
  // Check the model with the node first: one it rejects is skipped with the node's message.
  ssd::SsdDetector probe;
  BenchConfig cfg(Value(Value::Map{{"model_config", Value(yaml)}}));
  try {
    probe.configure(cfg);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  // The parameters and priors the node read from detector.yaml and checked against the model: a
  // second reading of the file here could disagree with the node's (one of `priors:` missed `flip`).
  const ssd::SsdDetector::Params& p = probe.params();
  const std::vector<ssd::Prior>& priors = probe.priors();
  const cv::Size size(static_cast<int>(p.input_size[0]), static_cast<int>(p.input_size[1]));
  const cv::Scalar mean(p.mean[0], p.mean[1], p.mean[2]);
  const auto score = static_cast<float>(p.score_threshold);
  const auto var0 = static_cast<float>(p.variances[0]);
  const auto var1 = static_cast<float>(p.variances[1]);
  cv::dnn::Net net = cv::dnn::readNet(p.model.string(), p.config.value.empty() ? std::string() : p.config.string());
  const std::vector<std::string> names = net.getUnconnectedOutLayersNames();
  const cv::Mat full = frame_bgr();
  cv::Rect roi(0, 0, full.cols, full.rows);
  if (p.roi.size() == 4) {
    roi = cv::Rect(static_cast<int>(p.roi[0]), static_cast<int>(p.roi[1]), static_cast<int>(p.roi[2]),
                   static_cast<int>(p.roi[3]));
  }
  const cv::Mat frame = full(roi);  // a view: the sample is handed the crop, as the node crops
  std::vector<cv::Mat> outs;
  std::vector<ssd::Candidate> cands;
  std::size_t found = 0;
  // One forward before timing, as the node makes one in configure().
  net.setInput(cv::dnn::blobFromImage(frame, p.scale, size, mean, p.swap_rb, false));
  net.forward(outs, names);
  for (auto _ : state) {
    const cv::Mat blob = cv::dnn::blobFromImage(frame, p.scale, size, mean, p.swap_rb, false);
    net.setInput(blob);
    net.forward(outs, names);
    cands.clear();
    std::vector<ssd::Candidate> kept;
    if (outs.size() == 2) {
      const int li = names[0] == "loc" ? 0 : 1;
      ssd::decode_raw_heads(outs[li].ptr<float>(), outs[1 - li].ptr<float>(), outs[li].size[1], outs[1 - li].size[2],
                            priors, var0, var1, score, {}, cands);
      kept = ssd::nms_per_class(cands, static_cast<float>(p.nms_threshold), 0);
    } else {
      const float* d = outs[0].ptr<float>();
      for (int i = 0; i < outs[0].size[2]; ++i, d += 7)
        if (d[0] >= 0 && d[2] >= score) kept.push_back({static_cast<int>(d[1]), d[2], d[3], d[4], d[5], d[6]});
    }
    ssd::suppress_across_classes(kept, static_cast<float>(p.cross_class_nms_threshold));
    if (p.top_k > 0 && kept.size() > static_cast<std::size_t>(p.top_k)) kept.resize(static_cast<std::size_t>(p.top_k));
    std::vector<ssd::BoxImg> boxes;
    for (const auto& c : kept) boxes.push_back(ssd::to_image(c, {roi.x, roi.y, roi.width, roi.height}));
    benchmark::DoNotOptimize(boxes.data());
    found = boxes.size();
  }
  state.counters["detections"] = static_cast<double>(found);
}

void BM_ColorBlob(benchmark::State& state) {
  ssd::ColorBlobDetector node;
  BenchConfig cfg(Value(Value::Map{{"stats", Value(source("models/color_blob/class_stats.yaml"))}}));
  node.configure(cfg);
  BenchContext ctx(&ssd::ColorBlobDetector::kImage, &ssd::ColorBlobDetector::kDetections,
                   Packet::make<Image>(Timestamp(1), 0, to_image(frame_bgr())));
  std::size_t found = 0;
  for (auto _ : state) {
    (void)node.process(ctx);
    found = ctx.last.get<Detections>().items.size();
  }
  state.counters["detections"] = static_cast<double>(found);
}
BENCHMARK(BM_ColorBlob)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// The resize alone: the contract's INTER_AREA at an integer factor (the shipped model: a 768 x 512 roi
// to 384 x 256) and at a non-integer one (the whole frame to 48 x 32), and INTER_LINEAR for both.
void BM_Resize(benchmark::State& state) {
  const cv::Mat frame = frame_bgr();
  const bool shipped = state.range(0) == 0;
  const cv::Mat src = shipped ? frame(cv::Rect(592, 240, 768, 512)) : frame;
  const cv::Size size = shipped ? cv::Size(384, 256) : cv::Size(48, 32);
  const int interpolation = state.range(1) == 0 ? cv::INTER_AREA : cv::INTER_LINEAR;
  cv::Mat out;
  for (auto _ : state) {
    cv::resize(src, out, size, 0, 0, interpolation);
    benchmark::DoNotOptimize(out.data);
  }
  state.SetLabel(std::string(shipped ? "768x512->384x256" : "1920x1080->48x32") +
                 (interpolation == cv::INTER_AREA ? " INTER_AREA" : " INTER_LINEAR"));
}
BENCHMARK(BM_Resize)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// Decoding + NMS alone at a low threshold: D's layout (tools/ssd/priors_d.json), 9,024 priors x 20
// classes of random scores (a softmax of uniform logits), every 40th prior scoring one class high;
// `candidates_per_class` 0 (all) or 100; `cross_class_nms_threshold` 1 (off) or 0.6 (the shipped
// model's), which the node runs over every per-class survivor before `top_k`, as here.
void BM_DecodeNms(benchmark::State& state) {
  ssd::PriorConfig pc;
  pc.steps = {8, 16, 32};
  pc.feature_maps = {{48, 32}, {24, 16}, {12, 8}};
  pc.min_sizes = {{24}, {48}, {80}};
  pc.max_sizes = {{48}, {80}, {128}};
  pc.aspect_ratios = {{2}, {2, 3}, {2, 3}};
  const auto priors = ssd::make_priors(pc, 384, 256);
  const int P = static_cast<int>(priors.size());
  const int C1 = 21;
  cv::RNG rng(1);
  std::vector<float> loc(static_cast<std::size_t>(P) * 4);
  std::vector<float> conf(static_cast<std::size_t>(P) * C1);
  for (auto& v : loc) v = static_cast<float>(rng.uniform(-1.0, 1.0));
  for (int p = 0; p < P; ++p) {
    float* row = conf.data() + static_cast<std::ptrdiff_t>(p) * C1;
    double sum = 0;
    for (int c = 0; c < C1; ++c) sum += row[c] = static_cast<float>(std::exp(rng.uniform(0.0, 1.0)));
    if (p % 40 == 0) sum += row[1 + (p / 40) % 20] = static_cast<float>(sum * 20);
    for (int c = 0; c < C1; ++c) row[c] = static_cast<float>(row[c] / sum);
  }
  const auto threshold = static_cast<float>(state.range(0)) / 1000.0F;
  const auto limit = static_cast<int>(state.range(1));
  const auto cross = static_cast<float>(state.range(2)) / 1000.0F;
  std::vector<ssd::Candidate> cands;
  std::size_t kept = 0;
  std::size_t candidates = 0;
  for (auto _ : state) {
    cands.clear();
    ssd::decode_raw_heads(loc.data(), conf.data(), P, C1, priors, 0.1F, 0.2F, threshold, {}, cands);
    candidates = cands.size();
    if (cross >= 1.0F) {
      kept = ssd::nms_per_class(cands, 0.45F, 200, limit).size();
    } else {
      std::vector<ssd::Candidate> k = ssd::nms_per_class(cands, 0.45F, 0, limit);
      ssd::suppress_across_classes(k, cross);
      kept = std::min<std::size_t>(k.size(), 200);
    }
  }
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK(BM_DecodeNms)->ArgsProduct({{300, 30}, {0, 100}, {1000, 600}})->Unit(benchmark::kMillisecond)->UseRealTime();

int register_models() {
  std::vector<std::pair<std::string, std::string>> models = {
      {"onnx_test", source("tests/data/ssd/onnx_raw/detector.yaml")},
      {"caffe_test", source("tests/data/ssd/caffe_do/detector.yaml")},
      {"tabletop20_ssd", source("models/tabletop20_ssd/detector.yaml")},
  };
  if (const char* extra = std::getenv("SSD_BENCH_MODELS")) {
    std::stringstream ss(extra);
    for (std::string item; std::getline(ss, item, ':');)
      if (!item.empty()) models.emplace_back(fs::path(item).parent_path().filename().string(), item);
  }
  for (const auto& [name, yaml] : models) {
    benchmark::RegisterBenchmark(("SsdNode/" + name).c_str(), node_case, yaml)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
    benchmark::RegisterBenchmark(("OpenCvSample/" + name).c_str(), sample_case, yaml)
        ->Unit(benchmark::kMillisecond)
        ->MeasureProcessCPUTime()
        ->UseRealTime();
  }
  return 0;
}
const int registered = register_models();

}  // namespace

BENCHMARK_MAIN();
