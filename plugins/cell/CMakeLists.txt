# The cell plugin: nodes that sequence a whole cell (arm, gripper, camera) rather than one device.
find_package(Eigen3 REQUIRED NO_MODULE)
pipekit_add_plugin(cell
  SOURCES
    plugin.cpp
    acknowledgement.cpp
    motion_script.cpp
    pick_sequencer.cpp
  LIBRARIES
    Eigen3::Eigen)
