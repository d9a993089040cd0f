# bench_dds: the dds bridge against raw Cyclone DDS between two processes on this machine (throughput
# and round-trip latency at 1 KB, 1 MB and 6 MB), beside Cyclone's own ddsperf in the same run:
# bench/dds/run.sh drives it and prints the table of docs/benchmarks.md section 11.
if(TARGET pipekit_dds_bridge)
  add_executable(bench_dds bench_dds.cpp)
  target_link_libraries(bench_dds PRIVATE pipekit_dds_bridge pipekit::pipekit)
  add_dependencies(bench_dds pipekit_dds pipe-run)
endif()
