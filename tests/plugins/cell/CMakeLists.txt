# Tests of the cell plugin, through the SDK harness.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(test_plugin_cell motion_script_test.cpp pick_sequencer_test.cpp)
target_include_directories(test_plugin_cell PRIVATE ${PROJECT_SOURCE_DIR}/plugins/cell)
target_link_libraries(test_plugin_cell PRIVATE GTest::gmock GTest::gtest_main pipekit::pipekit)
add_dependencies(test_plugin_cell pipekit_cell)
gtest_discover_tests(test_plugin_cell)
