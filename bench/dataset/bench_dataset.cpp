// The dataset plugin's per-image costs at the Kinect v2's colour resolution. One original becomes nine
// images: two rotations, three noise fills, three blurs, nine JPEG encodings (at quality 95).
//
//   build/bin/bench_dataset --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pipekit_dataset/augmentation.hpp"

namespace {

using namespace pipekit::dataset;

constexpr int kW = 1920;
constexpr int kH = 1080;

/// A frame with texture (JPEG cost depends on content): smooth shading, a few objects, sensor noise.
cv::Mat frame() {
  cv::Mat m(kH, kW, CV_8UC3, cv::Scalar(230, 205, 165));
  for (int i = 0; i < 8; ++i)
    cv::rectangle(m, cv::Rect(200 + i * 200, 400 + (i % 3) * 60, 70, 180), cv::Scalar(40 * i, 200 - 20 * i, 90), cv::FILLED);
  cv::Mat out;
  add_gaussian_noise(m, 3.0, 1, out);
  return out;
}

cv::Mat masks() {
  cv::Mat m(kH, kW, CV_16UC1, cv::Scalar(0));
  for (int i = 0; i < 8; ++i) m(cv::Rect(200 + i * 200, 400 + (i % 3) * 60, 70, 180)).setTo(i + 1);
  return m;
}

void BM_Rotate(benchmark::State& state) {
  const cv::Mat src = frame();
  cv::Mat dst(src.size(), src.type());
  const cv::Matx23d M = rotation_about_centre(kW, kH, 10.0);
  for (auto _ : state) {
    rotate_image(src, M, dst);
    benchmark::DoNotOptimize(dst.data);
  }
}
BENCHMARK(BM_Rotate)->Unit(benchmark::kMillisecond);

void BM_Noise(benchmark::State& state) {
  const cv::Mat src = frame();
  cv::Mat dst(src.size(), src.type());
  std::uint64_t seed = 0;
  for (auto _ : state) {
    add_gaussian_noise(src, 8.0, ++seed, dst);
    benchmark::DoNotOptimize(dst.data);
  }
}
BENCHMARK(BM_Noise)->Unit(benchmark::kMillisecond);

void BM_Blur(benchmark::State& state) {
  const cv::Mat src = frame();
  cv::Mat dst(src.size(), src.type());
  for (auto _ : state) {
    gaussian_blur(src, 5, 1.5, dst);
    benchmark::DoNotOptimize(dst.data);
  }
}
BENCHMARK(BM_Blur)->Unit(benchmark::kMillisecond);

void BM_BoxesFromRotatedMasks(benchmark::State& state) {
  const cv::Mat m = masks();
  const cv::Matx23d M = rotation_about_centre(kW, kH, 10.0);
  MaskBoxes boxes;
  int bad = 0;
  for (auto _ : state) {
    const bool ok = boxes_from_mask(rotate_labels(m, M), 8, boxes, bad);
    benchmark::DoNotOptimize(ok);
  }
}
BENCHMARK(BM_BoxesFromRotatedMasks)->Unit(benchmark::kMillisecond);

void BM_JpegEncode(benchmark::State& state) {
  const cv::Mat src = frame();
  std::vector<unsigned char> jpeg;
  for (auto _ : state) {
    cv::imencode(".jpg", src, jpeg, {cv::IMWRITE_JPEG_QUALITY, static_cast<int>(state.range(0))});
    benchmark::DoNotOptimize(jpeg.data());
  }
  state.counters["bytes"] = static_cast<double>(jpeg.size());
}
BENCHMARK(BM_JpegEncode)->Arg(95)->Arg(90)->Unit(benchmark::kMillisecond);

/// Everything augment does for one original with masks: nine images.
void BM_AugmentOneOriginal(benchmark::State& state) {
  const cv::Mat src = frame();
  const cv::Mat m = masks();
  const std::vector<Variant> variants = make_variants({10.0, -10.0}, true, true);
  for (auto _ : state) {
    for (const double angle : {0.0, 10.0, -10.0}) {
      cv::Mat base = src;
      if (angle != 0.0) {
        const cv::Matx23d M = rotation_about_centre(kW, kH, angle);
        base = cv::Mat(src.size(), src.type());
        rotate_image(src, M, base);
        MaskBoxes boxes;
        int bad = 0;
        benchmark::DoNotOptimize(boxes_from_mask(rotate_labels(m, M), 8, boxes, bad));
      }
      cv::Mat noisy(src.size(), src.type());
      cv::Mat blurred(src.size(), src.type());
      add_gaussian_noise(base, 8.0, 7, noisy);
      gaussian_blur(base, 5, 1.5, blurred);
      benchmark::DoNotOptimize(noisy.data);
      benchmark::DoNotOptimize(blurred.data);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(variants.size()));
}
BENCHMARK(BM_AugmentOneOriginal)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
