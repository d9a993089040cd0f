# bench_engine: Google Benchmark micro- and engine benchmarks (packets, graph loading, executor hops).
# The process-level comparison (pipe-run against gst-launch-1.0) is bench/run_benchmarks.sh; results
# are in docs/benchmarks.md.
find_package(benchmark REQUIRED)

add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE pipekit::pipekit pipekit_engine_headers benchmark::benchmark)
# The core plugin must be built for the graph benchmarks (they load it from lib/pipekit/plugins).
add_dependencies(bench_engine pipekit_core)

# bench_kinematics (bench/kinematics/): needs the Epson kinematics library and Orocos KDL.
find_package(orocos_kdl QUIET)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kinematics/CMakeLists.txt AND TARGET pipekit_epson_kinematics AND orocos_kdl_FOUND)
  add_subdirectory(kinematics)
endif()

# Plugin benchmarks, one folder each (bench/sim: the simulated camera's render rate; bench/dataset:
# augmentation), built when the folder exists.
foreach(sub sim dataset depth ssd_detector dds experiments)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
