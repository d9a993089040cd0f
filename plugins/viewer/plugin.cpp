#include "pipekit/plugin.hpp"

#include "viewer.hpp"

PIPEKIT_PLUGIN("viewer", "Live view of a cell: annotated frames as JPEG files and an MJPEG stream") {
  registrar.add_node<pipekit::viewer::Viewer>("viewer");
}
