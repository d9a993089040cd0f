# Tests of the ssd_detector plugin: the SSD maths (priors, decoding, NMS, box mapping) directly, the
# ssd_detector node through the SDK harness on the tiny models of tests/data/ssd (one per format,
# made by tools/ssd/make_test_models.py with known weights), and color_blob_detector on a rendered
# frame of the simulated cell; color-blob-stats on a synthetic VOC dataset.
find_package(GTest REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
include(GoogleTest)

add_executable(test_plugin_ssd_detector
  ssd_core_test.cpp
  ssd_detector_test.cpp
  color_blob_test.cpp
  color_blob_stats_test.cpp)
target_link_libraries(test_plugin_ssd_detector PRIVATE
  GTest::gmock
  GTest::gtest_main
  pipekit::pipekit
  pipekit_ssd_core
  opencv_imgcodecs)
target_include_directories(test_plugin_ssd_detector PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_plugin_ssd_detector PRIVATE
  PIPEKIT_SOURCE_DIR="${pipekit_SOURCE_DIR}"
  COLOR_BLOB_STATS="$<TARGET_FILE:color-blob-stats>")
add_dependencies(test_plugin_ssd_detector pipekit_ssd_detector color-blob-stats)
if(TARGET pipekit_sim)
  add_dependencies(test_plugin_ssd_detector pipekit_sim)
endif()
gtest_discover_tests(test_plugin_ssd_detector)
