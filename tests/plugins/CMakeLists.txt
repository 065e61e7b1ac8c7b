# Plugins that must be refused: a wrong ABI version, and a library without the entry point.
add_library(bad_abi_plugin MODULE bad_abi_plugin.cpp)
add_library(no_entry_plugin MODULE no_entry_plugin.cpp)
# A working plugin with a failure-injection node, for the CLI tests.
add_library(fail_plugin MODULE fail_plugin.cpp)
target_link_libraries(fail_plugin PRIVATE handflow_core)
foreach(t bad_abi_plugin no_entry_plugin fail_plugin)
  set_target_properties(${t} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_plugins)
endforeach()
target_link_libraries(bad_abi_plugin PRIVATE handflow_core)

add_executable(plugin_loader_tests plugin_loader_test.cpp)
target_link_libraries(plugin_loader_tests PRIVATE handflow_builtin GTest::gtest GTest::gtest_main)
target_compile_definitions(plugin_loader_tests PRIVATE
  TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/test_plugins" HANDFLOW_PLUGIN_DIR="${HANDFLOW_PLUGIN_DIR}"
  HANDFLOW_SOURCE_DIR_FOR_TEST="${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt")
add_dependencies(plugin_loader_tests bad_abi_plugin no_entry_plugin example_plugin)
gtest_discover_tests(plugin_loader_tests DISCOVERY_TIMEOUT 60)
