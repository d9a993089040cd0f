// sim_kinect_snapshot: renders one frame of a scene as the simulated Kinect v2 sees it and writes the
// pictures of docs/sim-camera.md: the colour frame (downscaled) and the depth map, colourised.
//
//   sim_kinect_snapshot SCENE.yaml CAMERA.yaml OUT_PREFIX [--width 960] [--seed 1]
//
// writes OUT_PREFIX_color.jpg and OUT_PREFIX_depth.png, and prints every object's ground truth.

#include <cstdio>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "pipekit/sim/kinect/renderer.hpp"
#include "pipekit/sim/scene_world.hpp"

int main(int argc, char** argv) {
  using namespace pipekit;
  using namespace pipekit::sim;
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s SCENE.yaml CAMERA.yaml OUT_PREFIX [--width 960] [--seed 1]\n", argv[0]);
    return 2;
  }
  int width = 960;
  std::uint64_t seed = 1;
  for (int i = 4; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--width")
      width = std::atoi(argv[i + 1]);
    else if (a == "--seed")
      seed = std::strtoull(argv[i + 1], nullptr, 10);
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  SceneWorld world;
  SceneWorldParams params;
  params.scene.value = argv[1];
  const std::vector<WorldLoadError> errors = world.load(params);
  if (!errors.empty()) {
    for (const WorldLoadError& e : errors) std::fprintf(stderr, "%s\n", e.message.c_str());
    return 1;
  }
  KinectConfig camera;
  try {
    camera = load_kinect_config(argv[2]);
  } catch (const CameraConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  KinectRenderer renderer(camera, 2);
  RenderedFrame f;
  renderer.render_color(*world.snapshot(), seed, 0, {}, f);
  renderer.render_depth(*world.snapshot(), seed, 0, {}, f);

  const cv::Mat color(f.color.height, f.color.width, CV_8UC3, f.color.mutable_data(), f.color.stride);
  cv::Mat small;
  cv::resize(color, small, cv::Size(width, width * f.color.height / f.color.width), 0, 0, cv::INTER_AREA);
  const std::string prefix = argv[3];
  if (!cv::imwrite(prefix + "_color.jpg", small, {cv::IMWRITE_JPEG_QUALITY, 88})) return 1;

  // Depth 0.5 ... 2.5 m on a colour map; no return (0) in black.
  const cv::Mat depth(f.depth.height, f.depth.width, CV_16UC1, f.depth.mutable_data(), f.depth.stride);
  cv::Mat scaled;
  depth.convertTo(scaled, CV_8UC1, -255.0 / 2000.0, 255.0 * 2500.0 / 2000.0);
  cv::Mat colored;
  cv::applyColorMap(scaled, colored, cv::COLORMAP_TURBO);
  colored.setTo(cv::Scalar(0, 0, 0), depth == 0);
  if (!cv::imwrite(prefix + "_depth.png", colored)) return 1;
  std::printf("%s_color.jpg %s_depth.png\n", prefix.c_str(), prefix.c_str());
  std::printf("object  class  label                 visible  box (x1 y1 x2 y2)\n");
  for (const GroundTruthObject& o : f.ground_truth.objects)
    std::printf("%6d  %5d  %-20s  %7.3f  %.0f %.0f %.0f %.0f\n", o.id, o.class_id, o.label.c_str(), o.visible_fraction,
                o.box.x1, o.box.y1, o.box.x2, o.box.y2);
  return 0;
}
