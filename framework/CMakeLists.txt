# libpipekit.so: the SDK runtime (sdk/src) and the engine (framework/src) in one shared library, so
# that the engine and every plugin share one type table. Only symbols marked PIPEKIT_EXPORT are
# visible; the engine headers are not installed.
add_library(pipekit SHARED
  ../sdk/src/data.cpp
  ../sdk/src/node.cpp
  ../sdk/src/params.cpp
  ../sdk/src/types.cpp
  ../sdk/src/value.cpp
  src/diagnostics.cpp
  src/executor.cpp
  src/harness.cpp
  src/inspect.cpp
  src/plugin_registry.cpp
  src/validator.cpp
  src/yaml_loader.cpp)
add_library(pipekit::pipekit ALIAS pipekit)
target_include_directories(pipekit
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sdk/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src)
target_compile_features(pipekit PUBLIC cxx_std_20)
# find_data_file() falls back to the source tree, so that a build finds configs/ without installing.
set_source_files_properties(../sdk/src/data.cpp PROPERTIES
  COMPILE_DEFINITIONS "PIPEKIT_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
target_link_libraries(pipekit PUBLIC Threads::Threads PRIVATE yaml-cpp fmt::fmt spdlog::spdlog ${CMAKE_DL_LIBS})
set_target_properties(pipekit PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION 0
  EXPORT_NAME pipekit)
install(TARGETS pipekit EXPORT pipekitTargets
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(EXPORT pipekitTargets NAMESPACE pipekit:: DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/pipekit")

# Engine internals, for pipe-run and the engine's own tests.
add_library(pipekit_engine_headers INTERFACE)
target_include_directories(pipekit_engine_headers INTERFACE src)

add_executable(pipe-run pipe_run/main.cpp)
target_link_libraries(pipe-run PRIVATE pipekit pipekit_engine_headers CLI11::CLI11 fmt::fmt spdlog::spdlog)
set_target_properties(pipe-run PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS pipe-run RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
