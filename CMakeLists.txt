cmake_minimum_required(VERSION 3.25)
project(aeoss VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AEOSS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AEOSS_BENCH "Build the Google Benchmark binaries under bench/" ON)
option(AEOSS_FUZZ "Build the libFuzzer targets of tests/fuzz/ (clang; ASan + UBSan)" OFF)

list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib ${CMAKE_SOURCE_DIR}/cmake)

find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(GeographicLib REQUIRED)
find_package(glm REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(TBB REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GDAL REQUIRED)         # elevation models and vector footprints (src/scene/)
find_package(assimp REQUIRED)       # mesh models from files (src/scene/models/mesh.cpp)
find_package(PkgConfig REQUIRED)
find_package(ZLIB REQUIRED)         # tests only: zlib's inflate checks output/zlib_stream.cpp
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)   # PNG encoding (src/output/png.cpp)
find_package(OpenCVCore REQUIRED)   # cmake/FindOpenCVCore.cmake: Debian's -core-dev ships no config
if(AEOSS_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Warnings (as errors) for project code only: one interface target every project
# target links. Third-party headers are included as SYSTEM by their imported targets.
add_library(aeoss_warnings INTERFACE)
target_compile_options(aeoss_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)

add_library(aeoss_options INTERFACE)
target_link_libraries(aeoss_options INTERFACE aeoss_warnings)
# Neither changes a computed value (no fast-math reassociation): they only drop errno
# and floating-point trap semantics, which lets the per-element loops vectorize.
# No contraction of a * b + c into a fused multiply-add either (GCC contracts by default
# in C++): a loop compiled for AVX-512 or AVX2+FMA computes the same values as its
# baseline copy, so output does not depend on the machine's instruction set.
target_compile_options(aeoss_options INTERFACE -fno-math-errno -fno-trapping-math
                                               -ffp-contract=off)
if(AEOSS_SANITIZE)
  target_compile_options(aeoss_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined)
  target_link_options(aeoss_options INTERFACE -fsanitize=address,undefined)
endif()

if(AEOSS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AEOSS_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  target_compile_options(aeoss_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                 -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(aeoss_options INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(src)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
elseif(AEOSS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(AEOSS_BENCH)
  add_subdirectory(bench)
endif()
