# The Kinect v1 plugin `freenect.so` (node kinect_source) on libfreenect. Needs Debian's
# libfreenect-dev (the tests also libfreenect-bin's fakenect replay library, in libfreenect0.5);
# without it the plugin is skipped so the rest of the project still builds, except in CI
# (CI=true) or with -DHANDFLOW_REQUIRE_FREENECT=ON, where that is a configure error.
find_path(HANDFLOW_FREENECT_INCLUDE_DIR libfreenect.h PATH_SUFFIXES libfreenect)
find_library(HANDFLOW_FREENECT_LIBRARY NAMES freenect)

if(NOT HANDFLOW_FREENECT_INCLUDE_DIR OR NOT HANDFLOW_FREENECT_LIBRARY)
  if("$ENV{CI}" STREQUAL "true" OR HANDFLOW_REQUIRE_FREENECT)
    message(FATAL_ERROR "freenect: libfreenect not found (apt-get install libfreenect-dev "
                        "libfreenect-bin); required when CI=true or HANDFLOW_REQUIRE_FREENECT=ON")
  endif()
  message(STATUS "freenect: libfreenect not found (apt-get install libfreenect-dev "
                 "libfreenect-bin); skipping the Kinect plugin")
  return()
endif()
message(STATUS "freenect: libfreenect ${HANDFLOW_FREENECT_LIBRARY}; building the Kinect plugin")

get_filename_component(HANDFLOW_FREENECT_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
handflow_add_plugin(freenect plugin.cpp kinect_source.cpp fakenect_check.cpp)
target_include_directories(freenect PRIVATE ${HANDFLOW_FREENECT_ROOT})
target_include_directories(freenect SYSTEM PRIVATE ${HANDFLOW_FREENECT_INCLUDE_DIR})
target_link_libraries(freenect PRIVATE ${HANDFLOW_FREENECT_LIBRARY} opencv_core opencv_imgproc
                                       ${CMAKE_DL_LIBS})

if(HANDFLOW_BUILD_TESTS)
  # The fakenect replay library: the tests put its folder first on LD_LIBRARY_PATH.
  get_filename_component(HANDFLOW_FREENECT_LIB_DIR ${HANDFLOW_FREENECT_LIBRARY} DIRECTORY)
  find_file(HANDFLOW_FAKENECT_LIBRARY libfreenect.so.0.5 PATHS ${HANDFLOW_FREENECT_LIB_DIR}/fakenect
            NO_DEFAULT_PATH)
  if(NOT HANDFLOW_FAKENECT_LIBRARY)
    message(FATAL_ERROR "freenect: libfreenect found but not its fakenect replay library "
                        "(${HANDFLOW_FREENECT_LIB_DIR}/fakenect; apt-get install libfreenect0.5)")
  endif()
  get_filename_component(HANDFLOW_FAKENECT_DIR ${HANDFLOW_FAKENECT_LIBRARY} DIRECTORY)
  # Also for tests/e2e (graph_files_test plays the Kinect graph through it).
  set(HANDFLOW_FAKENECT_DIR ${HANDFLOW_FAKENECT_DIR} CACHE INTERNAL "fakenect replay library folder")
  file(GLOB freenect_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(freenect_tests ${freenect_test_sources})
  target_include_directories(freenect_tests PRIVATE ${HANDFLOW_FREENECT_ROOT})
  target_link_libraries(freenect_tests PRIVATE handflow_builtin opencv_imgcodecs GTest::gtest
                                               GTest::gtest_main)
  target_compile_definitions(freenect_tests PRIVATE
    HANDFLOW_SOURCE_DIR="${HANDFLOW_FREENECT_ROOT}"
    HANDFLOW_BINARY_DIR="${CMAKE_BINARY_DIR}"
    HANDFLOW_PLUGIN_DIR="${HANDFLOW_PLUGIN_DIR}"
    HANDFLOW_FAKENECT_DIR="${HANDFLOW_FAKENECT_DIR}")
  add_dependencies(freenect_tests freenect handflow)
  # Alone (RUN_SERIAL), as tests/live: fakenect plays in real time, and the Ctrl-C test times
  # the stop against 100 ms.
  gtest_discover_tests(freenect_tests DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${HANDFLOW_FREENECT_ROOT}
                       PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
endif()
