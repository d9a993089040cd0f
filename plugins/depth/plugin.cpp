#include "pipekit/plugin.hpp"

#include "center_depth_sampler.hpp"
#include "depth_to_color.hpp"
#include "pcl_depth_sampler.hpp"

PIPEKIT_PLUGIN("depth", "Depth processing: registration to the colour camera, depth samplers") {
  using namespace pipekit::depth;
  registrar.add_node<DepthToColor>("depth_to_color");
  registrar.add_node<CenterDepthSampler>("center_depth_sampler");
  registrar.add_node<PclDepthSampler>("pcl_depth_sampler");
}
