# The Cyclone DDS plugin `dds.so` (nodes dds_publish, dds_subscribe): Debian's cyclonedds-dev (C
# API, CMake package) and cyclonedds-tools (idlc, which compiles idl/messages.idl at build time).
# Without them the plugin is skipped so the rest of the project still builds, except in CI
# (CI=true) or with -DHANDFLOW_REQUIRE_DDS=ON, where that is a configure error.
find_package(CycloneDDS QUIET CONFIG)
find_program(HANDFLOW_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT HANDFLOW_IDLC)
  if("$ENV{CI}" STREQUAL "true" OR HANDFLOW_REQUIRE_DDS)
    message(FATAL_ERROR "dds: Cyclone DDS or idlc not found (apt-get install cyclonedds-dev "
                        "cyclonedds-tools); required when CI=true or HANDFLOW_REQUIRE_DDS=ON")
  endif()
  message(STATUS "dds: Cyclone DDS or idlc not found (apt-get install cyclonedds-dev "
                 "cyclonedds-tools); skipping the DDS plugin")
  return()
endif()
message(STATUS "dds: Cyclone DDS ${CycloneDDS_VERSION}; building the DDS plugin")

enable_language(C)  # idlc generates C
get_filename_component(HANDFLOW_DDS_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(dds_idl_out ${CMAKE_CURRENT_BINARY_DIR}/idl)
file(MAKE_DIRECTORY ${dds_idl_out})
# idlc -x final: ROS 2's types are final (plain CDR), which idlc's default is today but may not
# stay.
add_custom_command(
  OUTPUT ${dds_idl_out}/messages.c ${dds_idl_out}/messages.h
  COMMAND ${HANDFLOW_IDLC} -x final -o ${dds_idl_out} ${CMAKE_CURRENT_SOURCE_DIR}/idl/messages.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/idl/messages.idl
  COMMENT "idlc: plugins/dds/idl/messages.idl")
add_library(dds_messages STATIC ${dds_idl_out}/messages.c)
set_target_properties(dds_messages PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE C)
target_include_directories(dds_messages PUBLIC ${dds_idl_out})
target_link_libraries(dds_messages PUBLIC CycloneDDS::ddsc)

# stereo_types.cpp: the JSON form of HandFramePose and HandFeatures3D, which `message: pose` and
# `point` read (the engine's copy is in the handflow binary's static node library, not exported).
handflow_add_plugin(dds plugin.cpp dds_common.cpp dds_publish.cpp dds_subscribe.cpp
                    ${HANDFLOW_DDS_ROOT}/nodes/stereo/stereo_types.cpp)
target_include_directories(dds PRIVATE ${HANDFLOW_DDS_ROOT})
target_link_libraries(dds PRIVATE dds_messages opencv_core opencv_imgproc opencv_imgcodecs)

if(HANDFLOW_BUILD_TESTS)
  file(GLOB dds_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(dds_tests ${dds_test_sources} dds_common.cpp)
  target_include_directories(dds_tests PRIVATE ${HANDFLOW_DDS_ROOT})
  target_link_libraries(dds_tests PRIVATE handflow_builtin dds_messages opencv_imgcodecs GTest::gtest
                                          GTest::gtest_main)
  target_compile_definitions(dds_tests PRIVATE
    HANDFLOW_SOURCE_DIR="${HANDFLOW_DDS_ROOT}"
    HANDFLOW_BINARY_DIR="${CMAKE_BINARY_DIR}"
    HANDFLOW_PLUGIN_DIR="${HANDFLOW_PLUGIN_DIR}")
  add_dependencies(dds_tests dds handflow)
  gtest_discover_tests(dds_tests DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${HANDFLOW_DDS_ROOT}
                       PROPERTIES TIMEOUT 600)
endif()

# The per-hop latency and throughput bench (benchmarks/README.md, "DDS").
add_executable(dds_hop_bench bench/dds_hop_bench.cpp dds_common.cpp)
target_include_directories(dds_hop_bench PRIVATE ${HANDFLOW_DDS_ROOT})
target_link_libraries(dds_hop_bench PRIVATE handflow_core dds_messages opencv_core
                                            opencv_imgproc opencv_imgcodecs)
set_target_properties(dds_hop_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/benchmarks)
