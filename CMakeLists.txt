cmake_minimum_required(VERSION 3.25)
project(kerf VERSION 0.1.0 DESCRIPTION "kerf: an offset kernel for curves and surfaces"
        LANGUAGES C CXX)

# The ABI major version: the SONAME number.  Bump only on an incompatible change.
set(KERF_ABI_VERSION 0)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(KERF_TOP_LEVEL ON)
else()
  set(KERF_TOP_LEVEL OFF)
endif()

option(KERF_WERROR "Treat warnings as errors (CI turns it on: scripts/test; off for users and packagers)" OFF)
option(KERF_BUILD_TESTS "Build the tests" ${KERF_TOP_LEVEL})
option(KERF_BUILD_BENCH "Build the benchmarks" ${KERF_TOP_LEVEL})
option(KERF_BUILD_PYTHON "Build the Python extension module" OFF)
option(KERF_BUILD_SHARED "Build the shared library" ON)
option(KERF_BUILD_MESH "Build the OpenMesh exporter when OpenMesh is found" ON)
option(KERF_BUILD_PLOT "Build kerf-plot (its libgpiod backend when libgpiod is found)" ON)
set(KERF_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(KERF_BUILD_FUZZ "Build the libFuzzer targets (clang; scripts/fuzz)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(KerfTarget)

add_subdirectory(kernel)
set(KERF_HAVE_OPENMESH OFF)
if(KERF_BUILD_MESH)
  add_subdirectory(bindings/mesh)
endif()

if(KERF_BUILD_PLOT)
  add_subdirectory(tools/plot)
endif()

if(KERF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KERF_BUILD_BENCH)
  add_subdirectory(tools/bench)
endif()
if(KERF_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(KERF_BUILD_PYTHON)
  add_subdirectory(bindings/python)
endif()
