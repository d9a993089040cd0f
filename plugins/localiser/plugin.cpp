#include "pipekit/plugin.hpp"

#include "pixel_to_base.hpp"

PIPEKIT_PLUGIN("localiser", "From the camera frame to the robot base: the camera's calibration applied") {
  using namespace pipekit::localiser;
  registrar.add_node<PixelToBase>("pixel_to_base");
}
