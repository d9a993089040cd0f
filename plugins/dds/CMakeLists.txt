# The dds plugin: dds_publisher and dds_subscriber bridge a pipeline to Eclipse Cyclone DDS with the
# ROS 2 conventions (rt/ topics, package::msg::dds_::Name_ types, XCDR1), so that a pipeline can be
# split across processes and machines and a ROS 2 node on the same domain can take part.
# Debian: cyclonedds-dev (the library), cyclonedds-tools (idlc, ddsperf).
find_package(CycloneDDS 0.10 REQUIRED)
enable_language(C)
find_program(PIPEKIT_IDLC idlc REQUIRED)

# The message types, compiled by idlc from idl/ (C structs and topic descriptors). Keyless, final.
set(dds_idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/idl)
set(dds_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(dds_gen_sources ${dds_gen_dir}/ros2_msgs.c ${dds_gen_dir}/pipekit_msgs.c)
set(dds_gen_headers ${dds_gen_dir}/ros2_msgs.h ${dds_gen_dir}/pipekit_msgs.h)
add_custom_command(
  OUTPUT ${dds_gen_sources} ${dds_gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${dds_gen_dir}
  COMMAND ${PIPEKIT_IDLC} -x final -I ${dds_idl_dir} -o ${dds_gen_dir} ${dds_idl_dir}/ros2_msgs.idl
  COMMAND ${PIPEKIT_IDLC} -x final -I ${dds_idl_dir} -o ${dds_gen_dir} ${dds_idl_dir}/pipekit_msgs.idl
  DEPENDS ${dds_idl_dir}/ros2_msgs.idl ${dds_idl_dir}/pipekit_msgs.idl
  COMMENT "idlc: ROS 2 and pipekit_msgs message types"
  VERBATIM)
add_library(pipekit_dds_msgs STATIC ${dds_gen_sources})
target_include_directories(pipekit_dds_msgs PUBLIC ${dds_gen_dir})
target_link_libraries(pipekit_dds_msgs PUBLIC CycloneDDS::ddsc)
set_target_properties(pipekit_dds_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)

# The bridge itself (domains, QoS, conversions), shared by the plugin, its tests and the benchmark.
add_library(pipekit_dds_bridge STATIC
  domain.cpp
  qos.cpp
  messages.cpp
  topic.cpp)
target_include_directories(pipekit_dds_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pipekit_dds_bridge PUBLIC pipekit::pipekit pipekit_dds_msgs)
target_compile_features(pipekit_dds_bridge PUBLIC cxx_std_20)
set_target_properties(pipekit_dds_bridge PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                                                    VISIBILITY_INLINES_HIDDEN ON)

pipekit_add_plugin(dds
  SOURCES
    plugin.cpp
    endpoint_params.cpp
    dds_publisher.cpp
    dds_subscriber.cpp
    sim_world_mirror.cpp
  LIBRARIES
    pipekit_dds_bridge)
