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
# The Python module (python/): on by default when pybind11 and Python's headers are found.
# Debian's python3 (the one python3-numpy and python3-pytest are for), not one earlier on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND AND Python3_Development.Module_FOUND)
  set(handflow_python_default ON)
else()
  set(handflow_python_default OFF)
endif()
option(HANDFLOW_BUILD_PYTHON "Build the handflow Python module (needs pybind11-dev, python3-dev)"
       ${handflow_python_default})
# In CI the Python tests must run, not vanish with a missing package.
if("$ENV{CI}" STREQUAL "true" AND NOT HANDFLOW_BUILD_PYTHON)
  message(FATAL_ERROR "CI=true: the Python module is required (pybind11-dev, python3-dev; "
                      "scripts/install_deps.sh installs them)")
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
add_subdirectory(plugins)
if(HANDFLOW_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "HANDFLOW_BUILD_PYTHON is ON but pybind11 was not found (pybind11-dev)")
  endif()
  add_subdirectory(python)
endif()
if(HANDFLOW_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HANDFLOW_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
