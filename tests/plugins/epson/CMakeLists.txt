# Tests of the Epson kinematics library: forward kinematics against Orocos KDL built from the same D-H
# table, seeded FK -> IK -> FK round trips, singular, boundary and unreachable targets, and the robot
# model loader's messages.
find_package(GTest REQUIRED)
# Debian's liborocos-kdl-dev installs orocos_kdl-config.cmake with variables, not an imported target.
find_package(orocos_kdl REQUIRED)
include(GoogleTest)

add_executable(test_epson_kinematics
  forward_kinematics_test.cpp
  inverse_kinematics_test.cpp
  round_trip_test.cpp
  robot_model_test.cpp
  allocation_test.cpp
  allocation_counter.cpp)
target_include_directories(test_epson_kinematics PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(test_epson_kinematics PRIVATE
  GTest::gtest_main
  pipekit_epson_kinematics
  ${orocos_kdl_LIBRARIES})
target_compile_definitions(test_epson_kinematics PRIVATE
  PIPEKIT_ROBOT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs/robots")
# The longest test, the round trip over 1,000,000 poses, takes a few seconds in an optimised build.
gtest_discover_tests(test_epson_kinematics PROPERTIES TIMEOUT 120)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/remote/CMakeLists.txt)
  add_subdirectory(remote)
endif()
# The motion safety check and the arm's pipeline nodes.
foreach(dir safety nodes)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
