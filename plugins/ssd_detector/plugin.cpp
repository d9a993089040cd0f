#include "pipekit/plugin.hpp"

#include "color_blob_detector.hpp"
#include "ssd_detector.hpp"

PIPEKIT_PLUGIN("ssd_detector", "Object detectors: SSD models on OpenCV DNN, and a colour-blob baseline") {
  registrar.add_node<pipekit::ssd::SsdDetector>("ssd_detector");
  registrar.add_node<pipekit::ssd::ColorBlobDetector>("color_blob_detector");
}
