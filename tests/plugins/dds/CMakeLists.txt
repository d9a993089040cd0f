# Tests of the dds plugin: the CDR layout of every message against an independent encoder written from
# the ROS 2 message definitions, conversions and their errors, QoS, the nodes through the SDK harness,
# and a subscriber written against the Cyclone C API alone (raw_reader.c) reading what dds_publisher
# writes.
find_package(GTest REQUIRED)
include(GoogleTest)
enable_language(C)

add_executable(dds_raw_reader raw_reader.c)
target_link_libraries(dds_raw_reader PRIVATE pipekit_dds_msgs)

add_executable(test_plugin_dds
  cdr_test.cpp
  conversion_test.cpp
  domain_test.cpp
  nodes_test.cpp
  layout_test.cpp
  mirror_test.cpp)
target_link_libraries(test_plugin_dds PRIVATE GTest::gtest_main pipekit::pipekit pipekit_dds_bridge)
target_compile_definitions(test_plugin_dds PRIVATE PIPEKIT_DDS_RAW_READER="$<TARGET_FILE:dds_raw_reader>")
add_dependencies(test_plugin_dds pipekit_dds dds_raw_reader)
gtest_discover_tests(test_plugin_dds PROPERTIES TIMEOUT 120)
