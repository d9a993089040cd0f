# The dataset plugin: training data for the detector (annotate, augment, voc_writer), and
# pipekit_dataset_core, the image operations and the VOC format as a static library that the
# plugin, the tests and the benchmarks share.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(pipekit_dataset_core STATIC
  src/augmentation.cpp
  src/labels.cpp
  src/voc_format.cpp
  src/split.cpp
  src/name_pattern.cpp
  src/progress.cpp
  src/atomic_file.cpp)
set_target_properties(pipekit_dataset_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pipekit_dataset_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(pipekit_dataset_core PUBLIC cxx_std_20)
target_link_libraries(pipekit_dataset_core PUBLIC pipekit::pipekit opencv_core opencv_imgproc)

# imgcodecs (the JPEG encoder) only in the plugin: it pulls in many shared libraries, and the plugin
# cache opens this library only for pipelines that use its nodes.
pipekit_add_plugin(dataset
  SOURCES
    plugin.cpp
    annotate.cpp
    augment.cpp
    voc_writer.cpp
  LIBRARIES
    pipekit_dataset_core
    opencv_imgcodecs)
