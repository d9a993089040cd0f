# The calibration plugin: chessboard detection, camera intrinsics (Zhang's method) and eye-to-hand
# calibration of the fixed camera, with the time-of-flight depth offset. The maths is in a static library
# shared by the nodes and their tests (pipekit_calibration_core; headers in include/pipekit/calibration).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

add_library(pipekit_calibration_core STATIC board.cpp intrinsics.cpp hand_eye.cpp)
target_include_directories(pipekit_calibration_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pipekit_calibration_core
  PUBLIC pipekit::pipekit Eigen3::Eigen opencv_core opencv_calib3d
  PRIVATE opencv_imgproc yaml-cpp)
target_compile_features(pipekit_calibration_core PUBLIC cxx_std_20)
set_target_properties(pipekit_calibration_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

pipekit_add_plugin(calibration
  SOURCES
    plugin.cpp
    calibration_images.cpp
    chessboard_detector.cpp
    intrinsics_calibrator.cpp
    hand_eye_calibrator.cpp
  LIBRARIES
    pipekit_calibration_core
    opencv_imgproc
    opencv_imgcodecs
    yaml-cpp)
