# The servo gripper: the serial protocol library, the code both gripper nodes share, and the plugin
# `gripper` (arduino_gripper, sim_gripper). See docs/gripper.md.
add_subdirectory(serial)

# What arduino_gripper and sim_gripper share (limits, the angle-opening model, command checks), as a
# static library so that the tests can check it directly too.
add_library(pipekit_gripper_jaw STATIC
  nodes/jaw_model.cpp
  nodes/jaw_setup.cpp)
set_target_properties(pipekit_gripper_jaw PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pipekit_gripper_jaw PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(pipekit_gripper_jaw PUBLIC pipekit::pipekit pipekit_gripper_serial)
target_compile_features(pipekit_gripper_jaw PUBLIC cxx_std_20)

pipekit_add_plugin(gripper
  SOURCES
    plugin.cpp
    nodes/arduino_gripper.cpp
    nodes/sim_gripper.cpp
  LIBRARIES
    pipekit_gripper_jaw
    pipekit_gripper_serial)
