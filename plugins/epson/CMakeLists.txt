# The Epson 6-axis arm: the kinematics library, the controller protocol client, the shared motion safety
# check, and the plugin with the arm's pipeline nodes (epson_ik, epson_rc_driver, sim_robot).
add_subdirectory(kinematics)
add_subdirectory(remote)
add_subdirectory(safety)

pipekit_add_plugin(epson
  SOURCES
    plugin.cpp
    nodes/arm_setup.cpp
    nodes/epson_ik.cpp
    nodes/epson_rc_driver.cpp
    nodes/sim_robot.cpp
  LIBRARIES
    pipekit_epson_kinematics
    pipekit_epson_remote
    pipekit_robot_safety
    ${CMAKE_DL_LIBS})
# Where the shipped robot models are when `robot` is not set: the install's data folder, then (in a
# build tree) the source tree's configs folder. arm_setup.cpp also looks beside the plugin itself.
target_compile_definitions(pipekit_epson PRIVATE
  PIPEKIT_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/pipekit/configs"
  PIPEKIT_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
