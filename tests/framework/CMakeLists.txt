add_subdirectory(test_plugins)

add_executable(test_framework
  test_conformance.cpp
  test_executor.cpp
  test_packet.cpp
  test_pipe_run.cpp
  test_plugins.cpp
  test_validation.cpp)
target_link_libraries(test_framework PRIVATE pipekit pipekit_engine_headers GTest::gtest_main GTest::gmock)
target_include_directories(test_framework PRIVATE test_plugins)
target_compile_definitions(test_framework PRIVATE
  PIPEKIT_PIPE_RUN="$<TARGET_FILE:pipe-run>"
  PIPEKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PIPEKIT_TEST_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_plugins")
add_dependencies(test_framework pipe-run pipekit_core pipekit_testing pipekit_bad_abi pipekit_undefined_symbol
  pipekit_duplicate_type pipekit_throws_on_register not_a_plugin)
# pipe-run's plugin cache goes to the build tree, not the home folder, during tests.
gtest_discover_tests(test_framework DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120 ENVIRONMENT "PIPEKIT_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache")
