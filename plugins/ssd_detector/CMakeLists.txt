# The ssd_detector plugin: ssd_detector (SSD models on OpenCV DNN) and color_blob_detector (a classical
# baseline behind the same ports). The SSD maths (priors, decoding, NMS) and the colour-blob image
# processing are small static libraries shared with the tests, the benchmark and color-blob-stats.
find_package(OpenCV REQUIRED COMPONENTS core imgproc dnn)
find_package(yaml-cpp REQUIRED)

add_library(pipekit_ssd_core STATIC ssd_core.cpp color_blob_core.cpp)
target_include_directories(pipekit_ssd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pipekit_ssd_core PUBLIC opencv_core opencv_imgproc yaml-cpp)
target_compile_features(pipekit_ssd_core PUBLIC cxx_std_20)
set_target_properties(pipekit_ssd_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

pipekit_add_plugin(ssd_detector
  SOURCES
    plugin.cpp
    ssd_detector.cpp
    color_blob_detector.cpp
  LIBRARIES
    pipekit_ssd_core
    opencv_dnn
    opencv_imgproc
    opencv_core
    yaml-cpp)

# color-blob-stats: writes models/color_blob/class_stats.yaml from a VOC dataset.
find_package(OpenCV REQUIRED COMPONENTS imgcodecs)
add_executable(color-blob-stats color_blob_stats.cpp)
target_link_libraries(color-blob-stats PRIVATE pipekit_ssd_core opencv_imgcodecs)
include(GNUInstallDirs)
install(TARGETS color-blob-stats RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
