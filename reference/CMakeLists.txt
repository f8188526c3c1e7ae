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
add_library(shadecheck_fast fast/fast_render.cpp fast/band_lanes.cpp fast/band_lanes_baseline.cpp)
add_library(shadecheck::fast ALIAS shadecheck_fast)
target_link_libraries(shadecheck_fast PUBLIC shadecheck::reference PRIVATE PkgConfig::HWY Threads::Threads shadecheck_warnings)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_options(shadecheck_fast PRIVATE -msse4.2 -mpopcnt)
endif()
# The fuzz preset turns this off: its targets never need the lanes' speed (they get the baseline's
# lanes, the same code), and compiling the kernel twice more with clang's sanitizers added about a
# fifth to CI's time.
option(SHADECHECK_WIDE_LANES "Compile the bands' lanes for AVX2 and AVX-512 as well (x86-64)" ON)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND SHADECHECK_WIDE_LANES)
  # The bands' kernel is compiled for AVX2 and AVX-512 too, each file with its target's flags
  # (Highway's static target), and band_lanes.cpp takes the widest the CPU supports. Code built
  # with such flags must not be reachable from anywhere else: a shared inline function it emitted
  # could be the copy the linker keeps, and run on a CPU without the instructions. So these
  # objects may define no code outside themselves but their entries (data holds no
  # instructions), which the build checks (lanes_objects.cmake, also a test).
  set(avx2_flags -msse4.2 -mpopcnt -mpclmul -maes -mavx -mavx2 -mfma -mbmi -mbmi2 -mf16c)
  add_library(shadecheck_lanes_wide OBJECT fast/band_lanes_avx2.cpp fast/band_lanes_avx3.cpp)
  target_link_libraries(shadecheck_lanes_wide PRIVATE shadecheck::reference PkgConfig::HWY shadecheck_warnings)
  set_source_files_properties(fast/band_lanes_avx2.cpp PROPERTIES COMPILE_OPTIONS "${avx2_flags}")
  set_source_files_properties(fast/band_lanes_avx3.cpp PROPERTIES COMPILE_OPTIONS
                              "${avx2_flags};-mavx512f;-mavx512vl;-mavx512dq;-mavx512bw")
  target_sources(shadecheck_fast PRIVATE $<TARGET_OBJECTS:shadecheck_lanes_wide>)
  target_compile_definitions(shadecheck_fast PRIVATE SHADECHECK_WIDE_LANES)
  set(lanes_check ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:shadecheck_lanes_wide>,|>"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/fast/lanes_objects.cmake)
  add_custom_command(TARGET shadecheck_fast POST_BUILD COMMAND ${lanes_check} VERBATIM)
  set(SHADECHECK_LANES_CHECK ${lanes_check} PARENT_SCOPE)
endif()
