# Tests of the core plugin, through the SDK harness: each node is loaded by type name from the built
# plugin, exactly as a pipeline would load it.
find_package(GTest REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
include(GoogleTest)

add_executable(test_plugin_core
  counter_source_test.cpp
  image_source_test.cpp
  passthrough_test.cpp
  null_sink_test.cpp
  image_writer_test.cpp)
target_link_libraries(test_plugin_core PRIVATE
  GTest::gtest_main
  pipekit::pipekit
  opencv_core
  opencv_imgcodecs)
target_include_directories(test_plugin_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
# The tests dlopen the plugin; build it first.
add_dependencies(test_plugin_core pipekit_core)
gtest_discover_tests(test_plugin_core)
