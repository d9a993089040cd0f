# Tests of the depth plugin: depth_to_color through the SDK harness (loaded by type name from the
# built plugin), on synthetic scenes ray-cast here with OpenCV's camera model as the reference.
find_package(GTest REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
find_package(Eigen3 REQUIRED NO_MODULE)
include(GoogleTest)

add_executable(test_plugin_depth depth_to_color_test.cpp)
target_link_libraries(test_plugin_depth PRIVATE
  GTest::gtest_main
  pipekit::pipekit
  pipekit_depth_registration
  opencv_core
  opencv_calib3d)
add_dependencies(test_plugin_depth pipekit_depth)
gtest_discover_tests(test_plugin_depth)

# center_depth_sampler, the paper's sampler, on synthetic registered depth with known answers.
add_executable(test_center_depth_sampler center_depth_sampler_test.cpp)
target_link_libraries(test_center_depth_sampler PRIVATE GTest::gmock GTest::gtest_main pipekit::pipekit)
add_dependencies(test_center_depth_sampler pipekit_depth)
gtest_discover_tests(test_center_depth_sampler)

# The simulated cell (sim_world + sim_kinect, through the harness) for the samplers' accuracy.
add_library(pipekit_depth_sim_cell STATIC sim_cell.cpp)
target_link_libraries(pipekit_depth_sim_cell PUBLIC pipekit::pipekit Eigen3::Eigen)
target_compile_definitions(pipekit_depth_sim_cell PRIVATE PIPEKIT_SOURCE_DIR="${pipekit_SOURCE_DIR}")
add_dependencies(pipekit_depth_sim_cell pipekit_depth pipekit_sim)

# pcl_depth_sampler on ray-cast scenes with known answers, and a reduced accuracy check on the
# simulated cell.
add_executable(test_pcl_depth_sampler pcl_depth_sampler_test.cpp)
target_link_libraries(test_pcl_depth_sampler PRIVATE
  GTest::gmock GTest::gtest_main pipekit::pipekit pipekit_depth_sim_cell)
target_compile_definitions(test_pcl_depth_sampler PRIVATE PIPEKIT_SOURCE_DIR="${pipekit_SOURCE_DIR}")
add_dependencies(test_pcl_depth_sampler pipekit_depth pipekit_sim)
gtest_discover_tests(test_pcl_depth_sampler)

# The full accuracy sweep (20 objects x 4 positions, both samplers): a tool, not a test.
add_executable(sampler_accuracy sampler_accuracy.cpp)
target_link_libraries(sampler_accuracy PRIVATE pipekit_depth_sim_cell)
