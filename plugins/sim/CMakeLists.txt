# The simulation plugin `sim`: the simulated work cell (resource `sim_world`, plugins/sim/world) and the
# simulated Kinect v2 (node `sim_kinect`, plugins/sim/kinect).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/world/CMakeLists.txt)
  add_subdirectory(world)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kinect/CMakeLists.txt)
  add_subdirectory(kinect)
endif()

set(pipekit_sim_libraries "")
set(pipekit_sim_definitions "")
if(TARGET pipekit_sim_kinect)
  list(APPEND pipekit_sim_libraries pipekit_sim_kinect)
  list(APPEND pipekit_sim_definitions PIPEKIT_SIM_HAVE_KINECT=1)
endif()
if(TARGET pipekit_sim_world)
  list(APPEND pipekit_sim_libraries pipekit_sim_world)
  list(APPEND pipekit_sim_definitions PIPEKIT_SIM_HAVE_WORLD=1)
endif()

pipekit_add_plugin(sim
  SOURCES
    plugin.cpp
  LIBRARIES
    ${pipekit_sim_libraries})
target_compile_definitions(pipekit_sim PRIVATE ${pipekit_sim_definitions})
