# Tests of the experiments plugin through the SDK harness: the oracle detector, the localisation
# protocol (against a fake world that records what the node does to it) and the evaluation (known
# answers, the files it writes, the thresholds that fail a run).
find_package(GTest REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
include(GoogleTest)

add_executable(test_plugin_experiments
  gt_detections_test.cpp
  localisation_protocol_test.cpp
  localisation_eval_test.cpp)
target_link_libraries(test_plugin_experiments PRIVATE
  GTest::gmock
  GTest::gtest_main
  pipekit::pipekit
  opencv_core
  opencv_imgcodecs)
add_dependencies(test_plugin_experiments pipekit_experiments)
gtest_discover_tests(test_plugin_experiments)
