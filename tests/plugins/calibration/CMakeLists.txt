# Tests of the calibration plugin: the maths on synthetic geometry with known answers (and on OpenCV's
# sample photographs when opencv-doc is installed), and the nodes through the SDK harness.
find_package(GTest REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
include(GoogleTest)

add_executable(test_plugin_calibration
  board_test.cpp
  intrinsics_test.cpp
  hand_eye_test.cpp
  nodes_test.cpp)
target_link_libraries(test_plugin_calibration PRIVATE
  GTest::gmock
  GTest::gtest_main
  pipekit::pipekit
  pipekit_calibration_core
  opencv_imgproc
  opencv_imgcodecs)
# The localiser's calibration-file loader: the written files must load with it.
if(TARGET pipekit_calibration_file)
  target_link_libraries(test_plugin_calibration PRIVATE pipekit_calibration_file)
else()
  find_package(yaml-cpp REQUIRED)
  target_sources(test_plugin_calibration PRIVATE ${PROJECT_SOURCE_DIR}/plugins/localiser/calibration.cpp)
  target_include_directories(test_plugin_calibration PRIVATE ${PROJECT_SOURCE_DIR}/plugins/localiser)
  target_link_libraries(test_plugin_calibration PRIVATE yaml-cpp)
endif()
target_include_directories(test_plugin_calibration PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_plugin_calibration PRIVATE PIPEKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The node tests dlopen the plugin; build it first.
add_dependencies(test_plugin_calibration pipekit_calibration)
gtest_discover_tests(test_plugin_calibration)
