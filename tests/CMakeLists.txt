# One test binary per folder: tests/core -> core_tests, tests/nodes/<stage> -> nodes_<stage>_tests,
# tests/e2e -> e2e_tests, tests/hostile -> hostile_tests, tests/live -> live_tests. Every .cpp in a folder (tests and their helpers) goes into that folder's binary.
include(GoogleTest)

function(handflow_test_binary name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE handflow_builtin handflow_allocator_tuning GTest::gtest
                                        GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    HANDFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HANDFLOW_BINARY_DIR="${CMAKE_BINARY_DIR}"
    HANDFLOW_PLUGIN_DIR="${HANDFLOW_PLUGIN_DIR}")
  # From the project root, so the default data folder ../shared/data resolves as for a user.
  # Extra arguments are more test properties (e.g. RUN_SERIAL TRUE).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES TIMEOUT 900 ${ARGN})
endfunction()

handflow_test_binary(core_tests ${CMAKE_CURRENT_SOURCE_DIR}/core)
handflow_test_binary(e2e_tests ${CMAKE_CURRENT_SOURCE_DIR}/e2e)
if(TARGET e2e_tests)
  add_dependencies(e2e_tests handflow fail_plugin example_plugin)
  # graph_files_test runs the MediaPipe graphs through the binary when the plugin is built.
  if(TARGET mediapipe_hands)
    add_dependencies(e2e_tests mediapipe_hands)
  endif()
  # ... and the Kinect graph through the fakenect replay library when the freenect plugin is.
  if(TARGET freenect)
    add_dependencies(e2e_tests freenect)
  endif()
  target_compile_definitions(e2e_tests PRIVATE HANDFLOW_FAKENECT_DIR="${HANDFLOW_FAKENECT_DIR}")
endif()
# Live inputs: graphs on a local MJPEG-over-HTTP stream (tests/common/mjpeg_server.hpp). Alone
# (RUN_SERIAL): a stream runs in real time, and a machine busy with other tests would drop its
# frames and change what the graph sees.
handflow_test_binary(live_tests ${CMAKE_CURRENT_SOURCE_DIR}/live RUN_SERIAL TRUE)
if(TARGET live_tests)
  add_dependencies(live_tests handflow)
endif()
# Hostile inputs (issue 25) replayed through the CLI binary; it truncates the example plugin.
handflow_test_binary(hostile_tests ${CMAKE_CURRENT_SOURCE_DIR}/hostile)
if(TARGET hostile_tests)
  add_dependencies(hostile_tests handflow example_plugin)
endif()
file(GLOB stage_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/nodes/*)
foreach(dir ${stage_dirs})
  if(IS_DIRECTORY ${dir})
    get_filename_component(stage ${dir} NAME)
    handflow_test_binary(nodes_${stage}_tests ${dir})
  endif()
endforeach()

# Extra test folders with their own CMakeLists (plugins' tests, helper libraries).
file(GLOB extra_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${extra_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The install and the plugin SDK (tests/install/install_test.sh): install this build into a fresh
# prefix, run it from there, and build plugins/example alone against it.
add_test(NAME Install.PrefixRunsAndAnOutOfTreePluginBuildsAgainstIt
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.PrefixRunsAndAnOutOfTreePluginBuildsAgainstIt PROPERTIES TIMEOUT 600)
