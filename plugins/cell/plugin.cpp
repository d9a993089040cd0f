#include "pipekit/plugin.hpp"

#include "motion_script.hpp"
#include "pick_sequencer.hpp"

PIPEKIT_PLUGIN("cell", "Cell-level sequencing: scripted arm and gripper steps, perception-driven picking") {
  using namespace pipekit::cell;
  registrar.add_node<MotionScript>("motion_script");
  registrar.add_node<PickSequencer>("pick_sequencer");
}
