#include "pipekit/plugin.hpp"

#include "motion_script.hpp"

PIPEKIT_PLUGIN("cell", "Cell-level sequencing: scripted arm and gripper steps") {
  using namespace pipekit::cell;
  registrar.add_node<MotionScript>("motion_script");
}
