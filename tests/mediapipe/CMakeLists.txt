# Tests of the MediaPipe runtime (plugins/mediapipe_hands): the TFLite reader and the XNNPACK
# runtime on real models and images, plus `mp_timing`, a timing program (not a test: timings on
# shared CI machines are noise). Models: scripts/fetch_mediapipe_models.sh.
if(NOT TARGET mp_runtime)
  message(STATUS "mediapipe tests skipped: mp_runtime is not built (no XNNPACK)")
  return()
endif()

get_filename_component(HANDFLOW_MP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
file(GLOB mp_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(mediapipe_tests ${mp_test_sources})
target_link_libraries(mediapipe_tests PRIVATE
  mp_runtime opencv_imgcodecs GTest::gtest GTest::gtest_main)
target_compile_definitions(mediapipe_tests PRIVATE HANDFLOW_SOURCE_DIR="${HANDFLOW_MP_ROOT}")
gtest_discover_tests(mediapipe_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(mp_timing mp_timing.cpp)
target_link_libraries(mp_timing PRIVATE mp_runtime)
target_compile_definitions(mp_timing PRIVATE HANDFLOW_SOURCE_DIR="${HANDFLOW_MP_ROOT}")
