# The viewer plugin: the cell's live view. Drawing with OpenCV's imgproc only; JPEG encoding with
# libjpeg-turbo directly (imgcodecs would load ~140 shared libraries into every pipe-run).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(JPEG REQUIRED)
find_package(Threads REQUIRED)

pipekit_add_plugin(viewer
  SOURCES
    plugin.cpp
    viewer.cpp
    mjpeg_server.cpp
    jpeg.cpp
  LIBRARIES
    opencv_core
    opencv_imgproc
    JPEG::JPEG
    Threads::Threads)
target_include_directories(pipekit_viewer PRIVATE ${OpenCV_INCLUDE_DIRS})
