#include "pipekit/plugin.hpp"

#include "annotate.hpp"
#include "augment.hpp"
#include "voc_writer.hpp"

PIPEKIT_PLUGIN("dataset", "Detector training data: annotation, augmentation, Pascal VOC datasets") {
  using namespace pipekit::dataset;
  registrar.add_node<Annotate>("annotate");
  registrar.add_node<Augment>("augment");
  registrar.add_node<VocWriter>("voc_writer");
}
