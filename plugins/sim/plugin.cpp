#include "pipekit/plugin.hpp"

#ifdef PIPEKIT_SIM_HAVE_KINECT
#include "pipekit/sim/kinect/sim_kinect.hpp"
#endif
#if defined(PIPEKIT_SIM_HAVE_WORLD) && __has_include("pipekit/sim/scene_world.hpp")
#include "pipekit/sim/scene_world.hpp"
#define PIPEKIT_SIM_REGISTER_WORLD 1
#endif

PIPEKIT_PLUGIN("sim", "The simulated work cell: the world (sim_world) and a simulated Kinect v2 (sim_kinect)") {
#ifdef PIPEKIT_SIM_REGISTER_WORLD
  registrar.add_resource<pipekit::sim::World, pipekit::sim::SceneWorld>("sim_world");
#endif
#ifdef PIPEKIT_SIM_HAVE_KINECT
  registrar.add_node<pipekit::sim::SimKinect>("sim_kinect");
#endif
  (void)registrar;
}
