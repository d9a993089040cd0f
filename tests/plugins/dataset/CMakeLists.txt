# Tests of the dataset plugin: the nodes through the SDK harness (loaded by type name from the built
# plugin, as a pipeline loads them), the image operations and the VOC format directly, and a reader
# of the written dataset that follows the VOC devkit's documented layout (tinyxml2), plus
# torchvision's VOCDetection when python3 has torchvision.
find_package(GTest REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_library(TINYXML2_LIBRARY tinyxml2 REQUIRED)
find_path(TINYXML2_INCLUDE_DIR tinyxml2.h REQUIRED)
include(GoogleTest)

add_executable(test_plugin_dataset
  annotate_test.cpp
  chain_test.cpp
  augment_test.cpp
  split_test.cpp
  voc_format_test.cpp
  voc_reader_test.cpp
  voc_writer_test.cpp
  voc_eval_test.cpp
  voc_source_test.cpp)
target_include_directories(test_plugin_dataset PRIVATE ${TINYXML2_INCLUDE_DIR})
target_link_libraries(test_plugin_dataset PRIVATE
  GTest::gmock
  GTest::gtest_main
  pipekit::pipekit
  pipekit_dataset_core
  pipekit_dataset_eval
  opencv_core
  opencv_imgproc
  opencv_imgcodecs
  ${TINYXML2_LIBRARY})
add_dependencies(test_plugin_dataset pipekit_dataset)
gtest_discover_tests(test_plugin_dataset PROPERTIES TIMEOUT 60)
