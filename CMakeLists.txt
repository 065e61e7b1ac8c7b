cmake_minimum_required(VERSION 3.25)
project(handflow VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(HANDFLOW_BUILD_TESTS "Build the tests" ON)
option(HANDFLOW_BUILD_BENCHMARKS "Build the benchmarks" ON)
# A missing XNNPACK skips the MediaPipe plugin and its tests, except with this (or CI=true).
option(HANDFLOW_REQUIRE_MEDIAPIPE "Fail the configure step when the MediaPipe plugin cannot be built" OFF)
set(HANDFLOW_SANITIZE "" CACHE STRING "Sanitizers: '', 'thread' or 'address,undefined'")
# libFuzzer harnesses (tests/fuzz/) with ASan+UBSan, in their own build folder: clang only, and
# nothing else is built there (scripts/fuzz.sh: CC=clang-14 CXX=clang++-14, build-fuzz/).
option(HANDFLOW_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang) instead of the project" OFF)
if(HANDFLOW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HANDFLOW_FUZZ needs clang (CXX=clang++-14); this is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(HANDFLOW_BUILD_TESTS OFF)
  set(HANDFLOW_BUILD_BENCHMARKS OFF)
  set(HANDFLOW_SANITIZE "")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra)
# GCC 12 reports a false -Wrestrict inside libstdc++'s char_traits on plain std::string
# concatenation at -O2 and above (GCC bug 105329, fixed in GCC 13); our code never sees it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(HANDFLOW_SANITIZE)
  add_compile_options(-fsanitize=${HANDFLOW_SANITIZE} -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${HANDFLOW_SANITIZE})
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui calib3d features2d photo video ximgproc)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# Where built plugins land, so the CLI and tests find them without installing.
set(HANDFLOW_PLUGIN_DIR ${CMAKE_BINARY_DIR}/plugins)

if(HANDFLOW_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(core)
add_subdirectory(nodes)
if(HANDFLOW_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(plugins)
if(HANDFLOW_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HANDFLOW_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
