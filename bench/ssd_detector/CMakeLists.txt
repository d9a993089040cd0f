# bench_ssd_detector: the ssd_detector node on a 1920x1080 frame against OpenCV's sample pipeline
# (blobFromImage + forward + the same decoding) on the same model, in the same run; and
# color_blob_detector on the same frame size. Results are in docs/benchmarks.md (section 10).
find_package(benchmark REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs dnn)
find_package(yaml-cpp REQUIRED)

# The nodes are compiled in (not dlopened) so that each iteration is one process() call.
set(ssd_src ${PROJECT_SOURCE_DIR}/plugins/ssd_detector)
add_executable(bench_ssd_detector
  bench_ssd_detector.cpp
  ${ssd_src}/ssd_detector.cpp
  ${ssd_src}/color_blob_detector.cpp)
target_link_libraries(bench_ssd_detector PRIVATE
  pipekit::pipekit pipekit_ssd_core benchmark::benchmark opencv_dnn opencv_imgcodecs opencv_imgproc yaml-cpp)
target_compile_definitions(bench_ssd_detector PRIVATE PIPEKIT_SOURCE_DIR="${pipekit_SOURCE_DIR}")
