# Tests of the MediaPipe runtime (plugins/mediapipe_hands): the TFLite reader and the XNNPACK
# runtime on real models and images, model file checks and the hand geometry (mediapipe_tests);
# the plugin's nodes loaded through the engine (mediapipe_plugin_tests, plugin_nodes_test.cpp);
# plus `mp_timing`, a timing program (not a test: timings on shared CI machines are noise).
# Models: scripts/fetch_mediapipe_models.sh.
if(NOT TARGET mp_runtime)
  message(STATUS "mediapipe tests skipped: mp_runtime is not built (no XNNPACK)")
  return()
endif()

get_filename_component(HANDFLOW_MP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
file(GLOB mp_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER mp_test_sources EXCLUDE REGEX "plugin_nodes_test\\.cpp$")
add_executable(mediapipe_tests ${mp_test_sources})
target_link_libraries(mediapipe_tests PRIVATE
  mp_runtime mp_hands opencv_imgcodecs GTest::gtest GTest::gtest_main)
target_compile_definitions(mediapipe_tests PRIVATE HANDFLOW_SOURCE_DIR="${HANDFLOW_MP_ROOT}")
gtest_discover_tests(mediapipe_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(mp_timing mp_timing.cpp)
target_link_libraries(mp_timing PRIVATE mp_runtime)
target_compile_definitions(mp_timing PRIVATE HANDFLOW_SOURCE_DIR="${HANDFLOW_MP_ROOT}")

add_executable(mediapipe_plugin_tests plugin_nodes_test.cpp)
target_link_libraries(mediapipe_plugin_tests PRIVATE
  handflow_builtin mp_hands opencv_imgcodecs GTest::gtest GTest::gtest_main)
target_compile_definitions(mediapipe_plugin_tests PRIVATE
  HANDFLOW_SOURCE_DIR="${HANDFLOW_MP_ROOT}" HANDFLOW_PLUGIN_DIR="${HANDFLOW_PLUGIN_DIR}")
add_dependencies(mediapipe_plugin_tests mediapipe_hands)
gtest_discover_tests(mediapipe_plugin_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# `handflow nodes --plugin` lists the plugin's nodes.
foreach(node mp_palm_detector mp_hand_landmarks mp_index_fingertip)
  add_test(NAME mediapipe_cli_nodes_${node}
           COMMAND handflow nodes ${node} --plugin ${HANDFLOW_PLUGIN_DIR}/mediapipe_hands.so
           WORKING_DIRECTORY ${HANDFLOW_MP_ROOT})
  set_tests_properties(mediapipe_cli_nodes_${node} PROPERTIES
    PASS_REGULAR_EXPRESSION "${node} \\(mediapipe")
endforeach()
