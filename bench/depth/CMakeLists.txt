# bench_depth: registration of a 512x424 Kinect v2 depth frame into the 1920x1080 colour camera.
# bench_samplers: the samplers' whole per-frame geometry for 20 detections on the simulated cell.
# Results are in docs/depth.md and docs/benchmarks.md.
find_package(benchmark REQUIRED)

add_executable(bench_depth bench_depth.cpp)
target_link_libraries(bench_depth PRIVATE pipekit_depth_registration benchmark::benchmark)

add_executable(bench_samplers bench_samplers.cpp)
target_link_libraries(bench_samplers PRIVATE pipekit_depth_sampling pipekit_calibration_file pipekit::pipekit
                                             benchmark::benchmark)
target_compile_definitions(bench_samplers PRIVATE PIPEKIT_SOURCE_DIR="${pipekit_SOURCE_DIR}")
add_dependencies(bench_samplers pipekit_depth pipekit_sim)
