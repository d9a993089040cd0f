#include "pipekit/plugin.hpp"

#include "rgbd_recorder.hpp"
#include "rgbd_replay.hpp"
#ifdef PIPEKIT_RGBD_HAVE_OPENNI2
#include "openni2_camera.hpp"
#endif
#ifdef PIPEKIT_RGBD_HAVE_FREENECT2
#include "kinect2_camera.hpp"
#endif

PIPEKIT_PLUGIN(
    "rgbd",
    "RGB-D cameras: recordings (rgbd_recorder, rgbd_replay) and real devices (openni2_camera, kinect2_camera)") {
  using namespace pipekit::rgbd;
  registrar.add_node<RgbdRecorder>("rgbd_recorder");
  registrar.add_node<RgbdReplay>("rgbd_replay");
#ifdef PIPEKIT_RGBD_HAVE_OPENNI2
  registrar.add_node<Openni2Camera>("openni2_camera");
#endif
#ifdef PIPEKIT_RGBD_HAVE_FREENECT2
  registrar.add_node<Kinect2Camera>("kinect2_camera");
#endif
}
