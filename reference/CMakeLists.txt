# The reference: the lighting model and a software rasterizer. Pure C++ over GLM; it links
# nothing of GL and nothing of image files, and the link edges below are the only ones it has.
add_library(shadecheck_reference
  src/effects.cpp
  src/mesh.cpp
  src/raster.cpp
  src/mistakes.cpp)
add_library(shadecheck::reference ALIAS shadecheck_reference)
target_include_directories(shadecheck_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(shadecheck_reference
  PUBLIC glm::glm
  PRIVATE Threads::Threads shadecheck_warnings shadecheck_strict_float)
target_compile_options(shadecheck_reference PUBLIC -ffp-contract=off)

# The oracle: the model in 128-bit MPFR (mpfr_real.h), for property tests and the accuracy
# benchmark. A separate target, so that the reference itself links GLM only.
pkg_check_modules(MPFR REQUIRED IMPORTED_TARGET mpfr)
add_library(shadecheck_oracle INTERFACE)
add_library(shadecheck::oracle ALIAS shadecheck_oracle)
target_link_libraries(shadecheck_oracle INTERFACE shadecheck::reference PkgConfig::MPFR)

# The reference in float mode, for speed (fast_render.h): Highway SIMD and threads. Its own
# target, so that the reference proper keeps to GLM. Highway is used with static dispatch for
# x86-64-v2 (SSE4.2, 4 lanes), which every x86-64 CPU of the last decade has.
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy libhwy-contrib)
add_library(shadecheck_fast fast/fast_render.cpp fast/band_lanes.cpp)
add_library(shadecheck::fast ALIAS shadecheck_fast)
target_link_libraries(shadecheck_fast PUBLIC shadecheck::reference PRIVATE PkgConfig::HWY Threads::Threads shadecheck_warnings)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_options(shadecheck_fast PRIVATE -msse4.2 -mpopcnt)
endif()
