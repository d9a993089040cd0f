# The shipped pipelines, end to end, through pipe-run as an operator runs them (small versions of the
# long runs: fewer frames).
find_package(GTest REQUIRED)
include(GoogleTest)

# One test file per pipeline family (pipelines_test.cpp: the shipped demos; others beside it).
file(GLOB pipeline_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(test_pipelines ${pipeline_tests})
target_link_libraries(test_pipelines PRIVATE GTest::gmock GTest::gtest_main)
target_compile_definitions(test_pipelines PRIVATE
  PIPEKIT_PIPE_RUN="$<TARGET_FILE:pipe-run>"
  PIPEKIT_PIPELINE_DIR="${PROJECT_SOURCE_DIR}/pipelines")
# Every plugin the pipelines name must be built first.
foreach(plugin core cell epson gripper sim rgbd dataset depth localiser calibration ssd_detector experiments viewer dds)
  if(TARGET pipekit_${plugin})
    add_dependencies(test_pipelines pipekit_${plugin})
  endif()
endforeach()
add_dependencies(test_pipelines pipe-run)
gtest_discover_tests(test_pipelines PROPERTIES TIMEOUT 300)
