# Tests of the depth plugin: depth_to_color through the SDK harness (loaded by type name from the
# built plugin), on synthetic scenes ray-cast here with OpenCV's camera model as the reference.
find_package(GTest REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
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
