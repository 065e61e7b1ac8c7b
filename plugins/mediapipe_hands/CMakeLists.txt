# MediaPipe hand models on XNNPACK: `mp_runtime` (TFLite reader + XNNPACK graph builder),
# `mp_hands` (model file checks by sha256, palm/landmark geometry) and the plugin
# `mediapipe_hands.so` (nodes mp_palm_detector, mp_hand_landmarks, mp_index_fingertip).
# Needs Debian's libxnnpack-dev and libpthreadpool-dev; without them the plugin is skipped so
# the rest of the project still builds, except in CI (CI=true) or with
# -DHANDFLOW_REQUIRE_MEDIAPIPE=ON, where that is a configure error.

find_path(HANDFLOW_XNNPACK_INCLUDE_DIR xnnpack.h)
find_path(HANDFLOW_PTHREADPOOL_INCLUDE_DIR pthreadpool.h)
find_library(HANDFLOW_XNNPACK_LIBRARY NAMES XNNPACK xnnpack)
find_library(HANDFLOW_PTHREADPOOL_LIBRARY NAMES pthreadpool)

if(NOT HANDFLOW_XNNPACK_INCLUDE_DIR OR NOT HANDFLOW_PTHREADPOOL_INCLUDE_DIR OR
   NOT HANDFLOW_XNNPACK_LIBRARY OR NOT HANDFLOW_PTHREADPOOL_LIBRARY)
  # In CI (CI=true, as .ci/run sets it) the plugin and its 40-odd tests must be there: a missing
  # XNNPACK is an error, not tests that are silently never registered.
  if("$ENV{CI}" STREQUAL "true" OR HANDFLOW_REQUIRE_MEDIAPIPE)
    message(FATAL_ERROR "mediapipe_hands: XNNPACK not found (apt-get install libxnnpack-dev "
                        "libpthreadpool-dev); required when CI=true or HANDFLOW_REQUIRE_MEDIAPIPE=ON")
  endif()
  message(STATUS "mediapipe_hands: XNNPACK not found (apt-get install libxnnpack-dev "
                 "libpthreadpool-dev); skipping the MediaPipe hands plugin")
  return()
endif()
message(STATUS "mediapipe_hands: XNNPACK ${HANDFLOW_XNNPACK_LIBRARY}")

add_library(mp_runtime STATIC tflite_model.cpp xnn_model.cpp)
set_target_properties(mp_runtime PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Sources include "plugins/mediapipe_hands/...", relative to the project root.
get_filename_component(HANDFLOW_MP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
target_include_directories(mp_runtime PUBLIC ${HANDFLOW_MP_ROOT})
target_include_directories(mp_runtime SYSTEM PRIVATE
  ${HANDFLOW_XNNPACK_INCLUDE_DIR} ${HANDFLOW_PTHREADPOOL_INCLUDE_DIR})
target_link_libraries(mp_runtime
  PUBLIC opencv_core opencv_imgproc
  PRIVATE ${HANDFLOW_XNNPACK_LIBRARY} ${HANDFLOW_PTHREADPOOL_LIBRARY} Threads::Threads)
# Debian's libXNNPACK.so links cpuinfo itself; a static XNNPACK needs it spelled out.
if(HANDFLOW_XNNPACK_LIBRARY MATCHES "\\.a$")
  find_library(HANDFLOW_CPUINFO_LIBRARY NAMES cpuinfo REQUIRED)
  target_link_libraries(mp_runtime PRIVATE ${HANDFLOW_CPUINFO_LIBRARY})
endif()

# The expected model digests, compiled in from models.sha256 (re-generated when it changes).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/models.sha256)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/models.sha256 mp_digest_lines)
set(mp_digest_entries "")
foreach(line IN LISTS mp_digest_lines)
  if(line MATCHES "^([0-9a-f]+) [ *]?([A-Za-z0-9_.-]+)$")
    string(LENGTH "${CMAKE_MATCH_1}" mp_digest_len)
    if(NOT mp_digest_len EQUAL 64)
      message(FATAL_ERROR "models.sha256: bad digest for ${CMAKE_MATCH_2}")
    endif()
    string(APPEND mp_digest_entries "    {\"${CMAKE_MATCH_2}\", \"${CMAKE_MATCH_1}\"},\n")
  elseif(NOT line STREQUAL "")
    message(FATAL_ERROR "models.sha256: cannot read line '${line}'")
  endif()
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/mp_model_digests.inc
     CONTENT "${mp_digest_entries}" @ONLY)

add_library(mp_hands STATIC sha256.cpp model_files.cpp hand_geometry.cpp)
set_target_properties(mp_hands PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(mp_hands PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(mp_hands PUBLIC mp_runtime opencv_core opencv_imgproc)

# The plugin. It compiles the shared port types' sources (hand and screen types) itself: a
# plugin links the engine only, and these live in the built-in nodes library.
handflow_add_plugin(mediapipe_hands
  plugin.cpp palm_detector.cpp hand_landmarks.cpp index_fingertip.cpp
  ${HANDFLOW_MP_ROOT}/nodes/types/hand_types.cpp ${HANDFLOW_MP_ROOT}/nodes/screen/screen_types.cpp)
target_link_libraries(mediapipe_hands PRIVATE mp_hands opencv_core opencv_imgproc)
