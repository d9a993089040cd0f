# Tests of the rgbd plugin, through the SDK harness (each node loaded by type name from the built
# plugin) and through pipe-run for whole pipelines.
find_package(GTest REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
include(GoogleTest)

add_executable(test_plugin_rgbd
  recording_test.cpp
  recorder_test.cpp
  replay_test.cpp
  pipeline_test.cpp
  camera_common_test.cpp)
target_link_libraries(test_plugin_rgbd PRIVATE
  GTest::gtest_main
  GTest::gmock
  pipekit::pipekit
  opencv_core
  opencv_imgcodecs)
# The unit tests of the file format and the device helpers compile their sources directly; the node
# tests load the plugin.
target_sources(test_plugin_rgbd PRIVATE
  ${PROJECT_SOURCE_DIR}/plugins/rgbd/recording.cpp
  ${PROJECT_SOURCE_DIR}/plugins/rgbd/camera_common.cpp)
target_include_directories(test_plugin_rgbd PRIVATE ${PROJECT_SOURCE_DIR}/plugins/rgbd ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(test_plugin_rgbd PRIVATE yaml-cpp)
if(TARGET pipekit_rgbd)
  get_target_property(rgbd_definitions pipekit_rgbd COMPILE_DEFINITIONS)
  if(rgbd_definitions)
    target_compile_definitions(test_plugin_rgbd PRIVATE ${rgbd_definitions})
  endif()
endif()
target_compile_definitions(test_plugin_rgbd PRIVATE PIPEKIT_PIPE_RUN="$<TARGET_FILE:pipe-run>")
add_dependencies(test_plugin_rgbd pipekit_rgbd pipekit_core pipe-run)
gtest_discover_tests(test_plugin_rgbd DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "PIPEKIT_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache")

# The OpenNI2 node apart: OpenNI2's drivers leak at shutdown, so its binary runs without leak checks
# (see openni2_test.cpp); every other test keeps them.
add_executable(test_openni2_camera openni2_test.cpp)
target_link_libraries(test_openni2_camera PRIVATE GTest::gtest_main GTest::gmock pipekit::pipekit yaml-cpp opencv_core
  opencv_imgcodecs)
target_sources(test_openni2_camera PRIVATE ${PROJECT_SOURCE_DIR}/plugins/rgbd/camera_common.cpp
  ${PROJECT_SOURCE_DIR}/plugins/rgbd/recording.cpp)
target_include_directories(test_openni2_camera PRIVATE ${PROJECT_SOURCE_DIR}/plugins/rgbd ${PROJECT_SOURCE_DIR}/tests/support)
if(rgbd_definitions)
  target_compile_definitions(test_openni2_camera PRIVATE ${rgbd_definitions})
endif()
add_dependencies(test_openni2_camera pipekit_rgbd)
gtest_discover_tests(test_openni2_camera DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "PIPEKIT_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache")
