#include "pipekit/plugin.hpp"

#include "nodes/epson_ik.hpp"
#include "nodes/epson_rc_driver.hpp"
#include "nodes/sim_robot.hpp"

PIPEKIT_PLUGIN("epson", "The Epson 6-axis arm: inverse kinematics, the RC+ controller driver, a simulated arm") {
  using namespace pipekit::epson;
  registrar.add_node<EpsonIk>("epson_ik");
  registrar.add_node<EpsonRcDriver>("epson_rc_driver");
  registrar.add_node<SimRobot>("sim_robot");
}
