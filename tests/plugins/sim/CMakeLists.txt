# Tests of the sim plugin: the world (world/) and the simulated Kinect v2 (camera/).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/world/CMakeLists.txt)
  add_subdirectory(world)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/camera/CMakeLists.txt)
  add_subdirectory(camera)
endif()
