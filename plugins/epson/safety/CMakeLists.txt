# pipekit_robot_safety: the motion safety check every robot node runs on every joint target (joint
# limits, speed fractions, a workspace box, clearance above the table, and the same along the sampled
# joint-space path). Robot-agnostic: the arm's forward kinematics comes in through ArmGeometry. A static
# library, position independent so that a plugin's shared object can link it; no pipekit SDK dependency.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(pipekit_robot_safety STATIC src/motion_safety.cpp)
add_library(pipekit::robot_safety ALIAS pipekit_robot_safety)
set_target_properties(pipekit_robot_safety PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pipekit_robot_safety PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(pipekit_robot_safety PUBLIC cxx_std_20)
target_link_libraries(pipekit_robot_safety PUBLIC Eigen3::Eigen)
