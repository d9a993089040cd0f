# The RGB-D camera plugin `rgbd`: recording to and replaying from TUM-style folders (rgbd_recorder,
# rgbd_replay), and the real cameras behind the same outputs where their libraries are found:
# openni2_camera (Debian libopenni2-dev) and kinect2_camera (libfreenect2, built from source; see
# docs/rgbd.md). Images are read and written with OpenCV's imgcodecs, camera.yaml with yaml-cpp.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig QUIET)

set(rgbd_sources plugin.cpp recording.cpp camera_common.cpp rgbd_recorder.cpp rgbd_replay.cpp)
set(rgbd_libraries opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp)
set(rgbd_definitions "")

if(PkgConfig_FOUND)
  pkg_check_modules(OPENNI2 QUIET IMPORTED_TARGET libopenni2)
endif()
if(OPENNI2_FOUND)
  message(STATUS "rgbd: OpenNI2 ${OPENNI2_VERSION} found, building openni2_camera")
  list(APPEND rgbd_sources openni2_camera.cpp)
  list(APPEND rgbd_libraries PkgConfig::OPENNI2)
  list(APPEND rgbd_definitions PIPEKIT_RGBD_HAVE_OPENNI2=1)
else()
  message(STATUS "rgbd: OpenNI2 not found (Debian: libopenni2-dev), openni2_camera is not built")
endif()

find_package(freenect2 CONFIG QUIET)
if(freenect2_FOUND)
  message(STATUS "rgbd: libfreenect2 ${freenect2_VERSION} found, building kinect2_camera")
  list(APPEND rgbd_sources kinect2_camera.cpp)
  # freenect2Config.cmake gives the include folder and libraries as variables, not a target
  # (freenect2_INCLUDE_DIR in 0.2, freenect2_INCLUDE_DIRS in later versions).
  list(APPEND rgbd_libraries ${freenect2_LIBRARIES})
  list(APPEND rgbd_definitions PIPEKIT_RGBD_HAVE_FREENECT2=1)
else()
  message(STATUS "rgbd: libfreenect2 not found, kinect2_camera is not built (docs/rgbd.md: building libfreenect2)")
endif()

pipekit_add_plugin(rgbd SOURCES ${rgbd_sources} LIBRARIES ${rgbd_libraries})
target_compile_definitions(pipekit_rgbd PRIVATE ${rgbd_definitions})
if(freenect2_FOUND)
  target_include_directories(pipekit_rgbd SYSTEM PRIVATE ${freenect2_INCLUDE_DIRS} ${freenect2_INCLUDE_DIR})
endif()
