# Fuzz harnesses (libFuzzer's LLVMFuzzerTestOneInput), one per reader of untrusted input:
#   graph_fuzz        graph YAML -> parse_graph -> validate -> DOT
#   graph_args_fuzz   --set / --swap lines applied to a small graph, then validate
#   tflite_fuzz       TFLite FlatBuffer reader (plugins/mediapipe_hands/tflite_model.cpp)
#   calibration_fuzz  calibration YAML/XML (calib::CalibrationReader, read_stereo_rig)
#   dataset_fuzz      render-dataset meta.json / truth.jsonl and the SR305 label file
#   frame_pattern_fuzz  image_writer's path pattern (FramePattern)
# With -DHANDFLOW_FUZZ=ON (clang-14, scripts/fuzz.sh) each is a libFuzzer binary with ASan and
# UBSan. In the normal build each is a plain program that replays its committed corpus
# (corpus/<harness>/), registered as the ctest `fuzz_corpus.<harness>`: CI replays every seed
# and every reproducer of a fixed finding on every run, in well under a second each.
set(HANDFLOW_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

function(handflow_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  if(HANDFLOW_FUZZ)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    add_test(NAME fuzz_corpus.${name} COMMAND ${name} ${HANDFLOW_FUZZ_CORPUS}/${name})
    set_tests_properties(fuzz_corpus.${name} PROPERTIES TIMEOUT 120)
  endif()
endfunction()

# The graph and dataset harnesses need every built-in node (the registry the validator checks
# against; the dataset reader's node). The others compile just the reader they fuzz.
set(N ${PROJECT_SOURCE_DIR}/nodes)
handflow_fuzzer(graph_fuzz SOURCES graph_fuzz.cpp LIBS handflow_builtin)
handflow_fuzzer(graph_args_fuzz SOURCES graph_args_fuzz.cpp LIBS handflow_builtin)
handflow_fuzzer(dataset_fuzz SOURCES dataset_fuzz.cpp LIBS handflow_builtin)
handflow_fuzzer(calibration_fuzz
  SOURCES calibration_fuzz.cpp ${N}/calib/calibration_reader.cpp ${N}/synth/stereo_rig.cpp
  LIBS handflow_core opencv_calib3d yaml-cpp)
handflow_fuzzer(frame_pattern_fuzz
  SOURCES frame_pattern_fuzz.cpp ${N}/io/image_writer.cpp ${N}/io/staged_file.cpp
  LIBS handflow_core opencv_imgcodecs opencv_imgproc)
# The reader alone, without XNNPACK: it is plain C++ over a byte span.
handflow_fuzzer(tflite_fuzz
  SOURCES tflite_fuzz.cpp ${PROJECT_SOURCE_DIR}/plugins/mediapipe_hands/tflite_model.cpp
  LIBS opencv_core)
