# The depth plugin `depth`: depth_to_color registers a depth image to the colour camera. The maths is a
# small static library (pipekit_depth_registration) shared by the node, its tests and bench/depth.
add_library(pipekit_depth_registration STATIC registration.cpp)
target_include_directories(pipekit_depth_registration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pipekit_depth_registration PUBLIC pipekit::pipekit)
target_compile_features(pipekit_depth_registration PUBLIC cxx_std_20)
set_target_properties(pipekit_depth_registration PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The per-pixel projection loop is written to be vectorised; -O2 builds (RelWithDebInfo) do not.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(registration.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-trapping-math")
endif()

pipekit_add_plugin(depth
  SOURCES
    plugin.cpp
    center_depth_sampler.cpp
    depth_to_color.cpp
  LIBRARIES
    pipekit_depth_registration)
