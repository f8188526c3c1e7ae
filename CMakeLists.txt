cmake_minimum_required(VERSION 3.25)
project(shadecheck VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Conformance harness for Phong lighting shaders")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SHADECHECK_BUILD_TESTS "Build the GoogleTest suite" ON)
# The fuzz targets need clang: the "fuzz" preset sets CMAKE_CXX_COMPILER=clang++ and this on, and
# instruments everything for libFuzzer with ASan + UBSan.
option(SHADECHECK_BUILD_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(SHADECHECK_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SHADECHECK_BUILD_FUZZ needs clang (cmake --preset fuzz)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian 12 package; nothing is vendored or fetched.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(pugixml REQUIRED)
find_package(SQLite3 REQUIRED)
# OpenImageIO through pkg-config: Debian 12's CMake package names /usr/include/opencv4, which
# only libopencv-dev provides, and refuses to generate without it.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
# The reference cache's checksums: xxHash's XXH3, through the x86 build's dispatch to the widest
# vectors the CPU has where the library has it (the same hashes either way)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
include(CheckSymbolExists)
set(CMAKE_REQUIRED_INCLUDES ${XXHASH_INCLUDE_DIRS})
set(CMAKE_REQUIRED_LIBRARIES ${XXHASH_LINK_LIBRARIES})
check_symbol_exists(XXH3_64bits_dispatch "xxh_x86dispatch.h" SHADECHECK_XXH_DISPATCH)
unset(CMAKE_REQUIRED_INCLUDES)
unset(CMAKE_REQUIRED_LIBRARIES)

# The GL libraries are opened at run time (dlopen), so that a machine without one of them still
# runs the other backend and says clearly what is missing. Only their headers and sonames are
# taken from the build machine.
function(shadecheck_soname out libname)
  find_library(_lib_${libname} NAMES ${libname} REQUIRED)
  get_filename_component(_real "${_lib_${libname}}" REALPATH)
  get_filename_component(_file "${_real}" NAME)
  string(REGEX MATCH "^lib${libname}\\.so\\.[0-9]+" _soname "${_file}")
  if(NOT _soname)
    set(_soname "lib${libname}.so")
  endif()
  set(${out} "${_soname}" PARENT_SCOPE)
endfunction()
shadecheck_soname(SHADECHECK_OSMESA_SONAME OSMesa)
shadecheck_soname(SHADECHECK_EGL_SONAME EGL)
message(STATUS "shadecheck: OSMesa soname ${SHADECHECK_OSMESA_SONAME}, EGL soname ${SHADECHECK_EGL_SONAME}")

# Warnings for the project's own code, on an interface target.
add_library(shadecheck_warnings INTERFACE)
target_compile_options(shadecheck_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Wunused -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2
  -Wimplicit-fallthrough)
# The reference's error analysis depends on IEEE semantics: no value-unsafe float optimisation,
# and no contraction of a*b+c into an FMA behind the model's back.
add_library(shadecheck_strict_float INTERFACE)
target_compile_options(shadecheck_strict_float INTERFACE -fno-fast-math -ffp-contract=off)

add_subdirectory(reference)
add_subdirectory(harness)

if(SHADECHECK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SHADECHECK_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Benchmark programs (not tests: their figures depend on the machine; docs/benchmarks.md)
add_executable(effects_bench bench/effects_bench.cpp)
target_link_libraries(effects_bench PRIVATE shadecheck::harness shadecheck_warnings)
add_executable(speed_bench bench/speed_bench.cpp)
target_link_libraries(speed_bench PRIVATE shadecheck::harness shadecheck::fast PkgConfig::OIIO shadecheck_warnings)
