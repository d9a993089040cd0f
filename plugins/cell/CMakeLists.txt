# The cell plugin: nodes that sequence a whole cell (arm, gripper, camera) rather than one device.
pipekit_add_plugin(cell
  SOURCES
    plugin.cpp
    motion_script.cpp)
