# The dataset plugin: training data for the detector (annotate, augment, voc_writer), reading a
# dataset back and scoring a detector on it (voc_source, detection_eval), and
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

# Reading VOC datasets and scoring detectors (voc_source, detection_eval): the annotation parser
# (tinyxml2) and the VOC evaluation, shared with the tests.
find_library(PIPEKIT_TINYXML2_LIBRARY tinyxml2 REQUIRED)
find_path(PIPEKIT_TINYXML2_INCLUDE_DIR tinyxml2.h REQUIRED)
add_library(pipekit_dataset_eval STATIC
  src/voc_reader.cpp
  src/voc_eval.cpp)
set_target_properties(pipekit_dataset_eval PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pipekit_dataset_eval PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(pipekit_dataset_eval PRIVATE ${PIPEKIT_TINYXML2_INCLUDE_DIR})
target_compile_features(pipekit_dataset_eval PUBLIC cxx_std_20)
target_link_libraries(pipekit_dataset_eval PUBLIC pipekit::pipekit PRIVATE ${PIPEKIT_TINYXML2_LIBRARY})

# imgcodecs (the JPEG encoder) only in the plugin: it pulls in many shared libraries, and the plugin
# cache opens this library only for pipelines that use its nodes.
pipekit_add_plugin(dataset
  SOURCES
    plugin.cpp
    annotate.cpp
    augment.cpp
    voc_writer.cpp
    voc_source.cpp
    detection_eval.cpp
  LIBRARIES
    pipekit_dataset_core
    pipekit_dataset_eval
    opencv_imgcodecs)
