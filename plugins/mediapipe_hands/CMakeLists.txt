# MediaPipe hand models on XNNPACK. For now only the runtime helper library `mp_runtime`
# (TFLite reader + XNNPACK graph builder); the plugin node target comes later.
# Needs Debian's libxnnpack-dev and libpthreadpool-dev; without them the plugin is skipped so
# the rest of the project still builds.

find_path(HANDFLOW_XNNPACK_INCLUDE_DIR xnnpack.h)
find_path(HANDFLOW_PTHREADPOOL_INCLUDE_DIR pthreadpool.h)
find_library(HANDFLOW_XNNPACK_LIBRARY NAMES XNNPACK xnnpack)
find_library(HANDFLOW_PTHREADPOOL_LIBRARY NAMES pthreadpool)

if(NOT HANDFLOW_XNNPACK_INCLUDE_DIR OR NOT HANDFLOW_PTHREADPOOL_INCLUDE_DIR OR
   NOT HANDFLOW_XNNPACK_LIBRARY OR NOT HANDFLOW_PTHREADPOOL_LIBRARY)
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
