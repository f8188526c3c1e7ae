# The harness: GL backends, profiles, runner, comparator, reports. Uses the reference; the
# reference never uses it.
add_library(shadecheck_harness
  src/gl/gl_api.cpp
  src/backend.cpp
  src/backend_osmesa.cpp
  src/backend_egl.cpp
  src/profile.cpp
  src/renderer.cpp
  src/compare.cpp
  src/case_file.cpp
  src/safety.cpp
  src/process.cpp
  src/runner.cpp
  src/report.cpp
  src/bench_accuracy.cpp
  src/submission.cpp
  src/grade.cpp
  src/baseline.cpp
  src/history.cpp
  src/history_report.cpp
  src/shadecheck_api.cpp)
add_library(shadecheck::harness ALIAS shadecheck_harness)
target_include_directories(shadecheck_harness
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(shadecheck_harness PUBLIC
  GL_GLEXT_PROTOTYPES=1
  SHADECHECK_VERSION="${PROJECT_VERSION}"
  SHADECHECK_OSMESA_SONAME="${SHADECHECK_OSMESA_SONAME}"
  SHADECHECK_EGL_SONAME="${SHADECHECK_EGL_SONAME}")
# GL headers only: the libraries themselves are opened at run time.
get_target_property(_osmesa_inc PkgConfig::OSMESA INTERFACE_INCLUDE_DIRECTORIES)
get_target_property(_egl_inc PkgConfig::EGL INTERFACE_INCLUDE_DIRECTORIES)
foreach(_inc IN LISTS _osmesa_inc _egl_inc)
  if(_inc)
    target_include_directories(shadecheck_harness PRIVATE ${_inc})
  endif()
endforeach()
target_link_libraries(shadecheck_harness
  PUBLIC shadecheck::reference nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE shadecheck::oracle shadecheck::fast
  PRIVATE tomlplusplus::tomlplusplus tinyobjloader::tinyobjloader pugixml::pugixml PkgConfig::OIIO SQLite::SQLite3 ${CMAKE_DL_LIBS} Threads::Threads
          shadecheck_warnings)

add_executable(shadecheck src/main.cpp)
target_link_libraries(shadecheck PRIVATE shadecheck::harness CLI11::CLI11 shadecheck_warnings)

# The golden GLSL, compiled into the binary so that it is found wherever shadecheck runs.
set(_glsl_dir ${CMAKE_CURRENT_SOURCE_DIR}/glsl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${_glsl_dir}/golden.vert ${_glsl_dir}/golden.frag ${_glsl_dir}/lighting.glsl)
file(READ ${_glsl_dir}/golden.vert SHADECHECK_GOLDEN_VERT)
file(READ ${_glsl_dir}/golden.frag SHADECHECK_GOLDEN_FRAG)
file(READ ${_glsl_dir}/lighting.glsl SHADECHECK_GOLDEN_LIGHTING)
configure_file(src/golden_sources.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/golden_sources.cpp @ONLY)
target_sources(shadecheck_harness PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/golden_sources.cpp src/golden.cpp)
