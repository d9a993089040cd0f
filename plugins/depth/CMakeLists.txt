# The depth plugin `depth`: depth_to_color registers a depth image to the colour camera; the samplers
# give each detection a point in the camera frame. The maths is in small static libraries shared by
# the nodes, their tests and bench/depth: pipekit_depth_registration (registration, projection) and
# pipekit_depth_sampling (the samplers' methods; pcl_sampling.cpp is the only file that includes PCL).
add_library(pipekit_depth_registration STATIC registration.cpp)
target_include_directories(pipekit_depth_registration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pipekit_depth_registration PUBLIC pipekit::pipekit)
target_compile_features(pipekit_depth_registration PUBLIC cxx_std_20)
set_target_properties(pipekit_depth_registration PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The per-pixel projection loop is written to be vectorised; -O2 builds (RelWithDebInfo) do not.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(registration.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-trapping-math")
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
# PCL's optional VTK (for its 2d module) is not needed here, and Debian's VTK config fails without MPI.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common segmentation sample_consensus filters kdtree search)
add_library(pipekit_depth_sampling STATIC center_depth_sampler.cpp pcl_sampling.cpp)
target_include_directories(pipekit_depth_sampling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(pipekit_depth_sampling SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(pipekit_depth_sampling PUBLIC pipekit_depth_registration Eigen3::Eigen PRIVATE ${PCL_LIBRARIES})
set_target_properties(pipekit_depth_sampling PROPERTIES POSITION_INDEPENDENT_CODE ON)

pipekit_add_plugin(depth
  SOURCES
    plugin.cpp
    depth_to_color.cpp
    pcl_depth_sampler.cpp
  LIBRARIES
    pipekit_depth_registration
    pipekit_depth_sampling
    pipekit_calibration_file)
