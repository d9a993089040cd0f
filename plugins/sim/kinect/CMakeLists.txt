# pipekit_sim_kinect: the simulated Kinect v2 (renderer, noise model, camera file, the sim_kinect node).
# A static library, position independent so that the sim plugin's shared object can link it, and the
# tests and benchmarks can use the renderer directly.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

add_library(pipekit_sim_kinect STATIC
  src/camera_config.cpp
  src/random.cpp
  src/renderer.cpp
  src/sim_kinect.cpp)
set_target_properties(pipekit_sim_kinect PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(pipekit_sim_kinect PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(pipekit_sim_kinect PUBLIC cxx_std_20)
target_link_libraries(pipekit_sim_kinect PUBLIC pipekit::pipekit Eigen3::Eigen PRIVATE yaml-cpp Threads::Threads)
