# The engine: packets, node contract, registry, graph files, scheduler, profiler, plugins,
# NodeRunner and the CLI. A shared library so that plugins link against the same registry.
add_library(handflow_core SHARED
  bench_plot.cpp
  catalogue.cpp
  cli.cpp
  cli_commands.cpp
  graph_config.cpp
  log.cpp
  mat.cpp
  node.cpp
  node_runner.cpp
  params.cpp
  plugin.cpp
  profiler.cpp
  registry.cpp
  scheduler.cpp
  scheduler_sources.cpp
  scheduler_wiring.cpp
  split.cpp
)
target_include_directories(handflow_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:include/handflow>)
set_target_properties(handflow_core PROPERTIES EXPORT_NAME core)
add_library(handflow::core ALIAS handflow_core)
target_link_libraries(handflow_core
  PUBLIC TBB::tbb opencv_core nlohmann_json::nlohmann_json Threads::Threads spdlog::spdlog
         CLI11::CLI11
  PRIVATE yaml-cpp ${CMAKE_DL_LIBS})
target_compile_definitions(handflow_core PRIVATE HANDFLOW_VERSION="${PROJECT_VERSION}")
# `handflow --version`'s git commit and XNNPACK version, regenerated at every build (the file only
# changes, and recompiles, when they do).
set(HANDFLOW_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(handflow_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${HANDFLOW_BUILD_INFO}
          -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${HANDFLOW_BUILD_INFO}
  COMMENT "" VERBATIM)
target_sources(handflow_core PRIVATE ${HANDFLOW_BUILD_INFO})
add_dependencies(handflow_core handflow_build_info)
# Calls inside the library (now_ns from the scheduler's hot path) go direct, not through the PLT.
target_compile_options(handflow_core PRIVATE -fno-semantic-interposition)

# The allocator tuning (tune_allocator(), core/mat.hpp) for the programs that run graphs: linked
# into them, not into the library, which has no global side effects at load.
add_library(handflow_allocator_tuning OBJECT allocator_tuning.cpp)
target_link_libraries(handflow_allocator_tuning PRIVATE handflow_core)

add_executable(handflow main.cpp)
target_link_libraries(handflow PRIVATE handflow_builtin handflow_allocator_tuning)
set_target_properties(handflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
