# The localiser plugin: camera-frame measurements into the robot base frame with the cell's calibration.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
pipekit_add_plugin(localiser
  SOURCES
    plugin.cpp
    calibration.cpp
    pixel_to_base.cpp
  LIBRARIES
    Eigen3::Eigen
    yaml-cpp)
