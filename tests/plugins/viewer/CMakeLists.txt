# Tests of the viewer plugin: the node through the SDK harness, and the MJPEG server against a real
# socket client (its sources are compiled in here: the plugin is a module, not a library to link).
find_package(GTest REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(JPEG REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)

add_executable(test_plugin_viewer
  viewer_test.cpp
  mjpeg_server_test.cpp
  ${PROJECT_SOURCE_DIR}/plugins/viewer/mjpeg_server.cpp
  ${PROJECT_SOURCE_DIR}/plugins/viewer/jpeg.cpp)
target_include_directories(test_plugin_viewer PRIVATE ${PROJECT_SOURCE_DIR}/plugins/viewer ${OpenCV_INCLUDE_DIRS})
target_link_libraries(test_plugin_viewer PRIVATE GTest::gmock GTest::gtest_main pipekit::pipekit
  opencv_core opencv_imgproc opencv_imgcodecs JPEG::JPEG Threads::Threads)
add_dependencies(test_plugin_viewer pipekit_viewer)
gtest_discover_tests(test_plugin_viewer)
