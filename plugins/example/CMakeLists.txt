# Builds in handflow's tree (plugins/ adds it) and alone against an installed handflow:
#   cmake -S plugins/example -B build-example -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-example
if(NOT TARGET handflow::core)
  cmake_minimum_required(VERSION 3.25)
  project(handflow_example_plugin LANGUAGES CXX)
  find_package(handflow 0.1 REQUIRED)
endif()

handflow_add_plugin(example_plugin example_plugin.cpp)
target_link_libraries(example_plugin PRIVATE opencv_core)

if(HANDFLOW_BUILD_TESTS)
  add_executable(example_plugin_tests example_plugin_test.cpp)
  target_link_libraries(example_plugin_tests PRIVATE handflow_builtin GTest::gtest GTest::gtest_main)
  target_compile_definitions(example_plugin_tests PRIVATE HANDFLOW_PLUGIN_DIR="${HANDFLOW_PLUGIN_DIR}")
  add_dependencies(example_plugin_tests example_plugin)
  gtest_discover_tests(example_plugin_tests DISCOVERY_TIMEOUT 60)
endif()
