#include "pipekit/plugin.hpp"

#include "nodes/arduino_gripper.hpp"
#include "nodes/sim_gripper.hpp"

PIPEKIT_PLUGIN("gripper", "The servo gripper: the Arduino board on a serial port, and its simulation") {
  using namespace pipekit::gripper;
  registrar.add_node<ArduinoGripper>("arduino_gripper");
  registrar.add_node<SimGripper>("sim_gripper");
}
