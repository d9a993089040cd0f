# Tests of the localiser plugin: synthetic samples with known answers, and every calibration-file error.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(test_plugin_localiser pixel_to_base_test.cpp)
target_link_libraries(test_plugin_localiser PRIVATE GTest::gmock GTest::gtest_main pipekit::pipekit)
target_compile_definitions(test_plugin_localiser PRIVATE PIPEKIT_CALIB_DIR="${PROJECT_SOURCE_DIR}/configs/calib")
add_dependencies(test_plugin_localiser pipekit_localiser)
gtest_discover_tests(test_plugin_localiser)
