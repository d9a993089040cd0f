# bench_depth: registration of a 512x424 Kinect v2 depth frame into the 1920x1080 colour camera.
# Results are in docs/depth.md.
find_package(benchmark REQUIRED)

add_executable(bench_depth bench_depth.cpp)
target_link_libraries(bench_depth PRIVATE pipekit_depth_registration benchmark::benchmark)
