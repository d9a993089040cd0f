cmake_minimum_required(VERSION 3.25)
project(pipekit VERSION 0.1.0 DESCRIPTION "YAML dataflow graphs of plugin nodes for robot cells" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(PIPEKIT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PIPEKIT_BUILD_BENCH "Build the benchmarks" ON)
option(PIPEKIT_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

include(GNUInstallDirs)
# One layout for the build tree and the install prefix: bin/pipe-run, lib/libpipekit.so,
# lib/pipekit/plugins/*.so. pipe-run and the harness find the plugins relative to libpipekit.so.
set(PIPEKIT_PLUGIN_SUBDIR "${CMAKE_INSTALL_LIBDIR}/pipekit/plugins")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(PIPEKIT_PLUGIN_OUTPUT_DIR "${PROJECT_BINARY_DIR}/${PIPEKIT_PLUGIN_SUBDIR}")

add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)

find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)

set(PIPEKIT_IN_TREE ON)
include(sdk/cmake/pipekit-plugin.cmake)

add_subdirectory(sdk)
add_subdirectory(framework)
add_subdirectory(plugins)

if(PIPEKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PIPEKIT_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(PIPEKIT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(EXISTS ${PROJECT_SOURCE_DIR}/tools/epson_sim/CMakeLists.txt)
  add_subdirectory(tools/epson_sim)
endif()

install(DIRECTORY pipelines/ DESTINATION "${CMAKE_INSTALL_DATADIR}/pipekit/pipelines")
install(DIRECTORY configs/ DESTINATION "${CMAKE_INSTALL_DATADIR}/pipekit/configs")
install(DIRECTORY models/ DESTINATION "${CMAKE_INSTALL_DATADIR}/pipekit/models")
