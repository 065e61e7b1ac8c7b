# One benchmark binary per benchmarks/*_bench.cpp.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE handflow_builtin handflow_allocator_tuning
                                        benchmark::benchmark)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/benchmarks)
endforeach()
# Graph files from the source tree.
target_compile_definitions(live_stream_bench PRIVATE HANDFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The MediaPipe hands plugin (plugins/mediapipe_hands) needs XNNPACK; without it its benchmark
# is left out of the default build.
if(TARGET mp_runtime)
  target_link_libraries(mediapipe_bench PRIVATE mp_hands opencv_imgcodecs)
  target_compile_definitions(mediapipe_bench PRIVATE
    HANDFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_sources(mediapipe_bench PRIVATE
    ${PROJECT_SOURCE_DIR}/plugins/mediapipe_hands/palm_detector.cpp
    ${PROJECT_SOURCE_DIR}/plugins/mediapipe_hands/hand_landmarks.cpp)
else()
  set_target_properties(mediapipe_bench PROPERTIES EXCLUDE_FROM_ALL TRUE)
endif()
