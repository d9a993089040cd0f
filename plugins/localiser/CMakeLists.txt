# The localiser plugin: camera-frame measurements into the robot base frame with the cell's calibration.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

# The calibration file loader (configs/calib/*.yaml), a small static library: plugin depth's
# pcl_depth_sampler reads the same file for the table plane.
add_library(pipekit_calibration_file STATIC calibration.cpp)
target_include_directories(pipekit_calibration_file PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pipekit_calibration_file PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
target_compile_features(pipekit_calibration_file PUBLIC cxx_std_20)
set_target_properties(pipekit_calibration_file PROPERTIES POSITION_INDEPENDENT_CODE ON)

pipekit_add_plugin(localiser
  SOURCES
    plugin.cpp
    pixel_to_base.cpp
  LIBRARIES
    pipekit_calibration_file
    Eigen3::Eigen)
