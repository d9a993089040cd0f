#include "pipekit/plugin.hpp"

#include "grasp_eval.hpp"
#include "grasp_protocol.hpp"
#include "gt_detections.hpp"
#include "localisation_eval.hpp"
#include "localisation_protocol.hpp"

PIPEKIT_PLUGIN("experiments", "The paper's experiments: oracle detector, localisation protocol and evaluation") {
  using namespace pipekit::experiments;
  registrar.add_node<GtDetections>("gt_detections");
  registrar.add_node<LocalisationProtocol>("localisation_protocol");
  registrar.add_node<LocalisationEval>("localisation_eval");
  registrar.add_node<GraspProtocol>("grasp_protocol");
  registrar.add_node<GraspEval>("grasp_eval");
}
