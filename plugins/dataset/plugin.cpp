#include "pipekit/plugin.hpp"

#include "annotate.hpp"
#include "augment.hpp"
#include "detection_eval.hpp"
#include "voc_source.hpp"
#include "voc_writer.hpp"

PIPEKIT_PLUGIN("dataset", "Detector training data: annotation, augmentation, Pascal VOC datasets; VOC evaluation") {
  using namespace pipekit::dataset;
  registrar.add_node<Annotate>("annotate");
  registrar.add_node<Augment>("augment");
  registrar.add_node<VocWriter>("voc_writer");
  registrar.add_node<VocSource>("voc_source");
  registrar.add_node<DetectionEval>("detection_eval");
}
