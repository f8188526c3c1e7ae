# The harness, as layers (docs/architecture.md). Each folder is one library with its headers in
# <layer>/include: a layer sees the headers of the layers it links and no others, so a lower
# layer that includes a higher one's header does not compile (tests/layers/ checks that it
# does not). Lowest first:
#   util      errors, output-path safety, processes and atomic files
#   profiles  shader interface profiles: names -> model quantities
#   gl        GL backends (OSMesa, EGL), GL entry points, the renderer, the golden GLSL
#   browser   whole WebGL pages in headless Chromium: what a page hands WebGL, and its canvas
#   check     case files, the comparator, the runner (worker processes)
#   report    terminal lines, results.json, JUnit, CSV, the case images
#   bench     what accuracy costs (shadecheck bench accuracy)
#   grade     submissions and grading
#   track     history, baselines, diff, merge, the run's report.html
#   api       the public C++ API (check_shader)
#   cli       the shadecheck command, one file per subcommand
# All of it uses reference/ (shadecheck::reference); reference/ uses none of it.

function(shadecheck_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(shadecheck_${name} STATIC ${L_SOURCES})
  add_library(shadecheck::${name} ALIAS shadecheck_${name})
  target_include_directories(shadecheck_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${name}/include
                                                PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${name}/src)
  target_link_libraries(shadecheck_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE} shadecheck_warnings)
endfunction()

shadecheck_layer(util
  SOURCES util/src/safety.cpp util/src/process.cpp
  PUBLIC fmt::fmt)
target_compile_definitions(shadecheck_util PUBLIC SHADECHECK_VERSION="${PROJECT_VERSION}")

# The built-in profiles are files in profiles/ (the format of a user's), compiled into the binary.
set(_profiles_dir ${CMAKE_CURRENT_SOURCE_DIR}/../profiles)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${_profiles_dir}/webgl-guide.toml ${_profiles_dir}/icg.toml ${_profiles_dir}/learnopengl.toml)
file(READ ${_profiles_dir}/webgl-guide.toml SHADECHECK_PROFILE_WEBGL_GUIDE)
file(READ ${_profiles_dir}/icg.toml SHADECHECK_PROFILE_ICG)
file(READ ${_profiles_dir}/learnopengl.toml SHADECHECK_PROFILE_LEARNOPENGL)
configure_file(profiles/src/builtin_profiles.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_profiles.cpp @ONLY)
shadecheck_layer(profiles
  SOURCES profiles/src/profile.cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_profiles.cpp
  PUBLIC shadecheck::util shadecheck::reference
  PRIVATE tomlplusplus::tomlplusplus)

# The golden GLSL, compiled into the binary so that it is found wherever shadecheck runs.
set(_glsl_dir ${CMAKE_CURRENT_SOURCE_DIR}/gl/glsl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${_glsl_dir}/golden.vert ${_glsl_dir}/golden.frag ${_glsl_dir}/lighting.glsl)
file(READ ${_glsl_dir}/golden.vert SHADECHECK_GOLDEN_VERT)
file(READ ${_glsl_dir}/golden.frag SHADECHECK_GOLDEN_FRAG)
file(READ ${_glsl_dir}/lighting.glsl SHADECHECK_GOLDEN_LIGHTING)
configure_file(gl/src/golden_sources.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/golden_sources.cpp @ONLY)
shadecheck_layer(gl
  SOURCES gl/src/gl_api.cpp gl/src/backend.cpp gl/src/backend_osmesa.cpp gl/src/backend_egl.cpp gl/src/renderer.cpp
          gl/src/golden.cpp ${CMAKE_CURRENT_BINARY_DIR}/golden_sources.cpp
  PUBLIC shadecheck::profiles
  PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(shadecheck_gl PUBLIC GL_GLEXT_PROTOTYPES=1
  PRIVATE SHADECHECK_OSMESA_SONAME="${SHADECHECK_OSMESA_SONAME}" SHADECHECK_EGL_SONAME="${SHADECHECK_EGL_SONAME}")
# GL headers only: the libraries themselves are opened at run time.
get_target_property(_osmesa_inc PkgConfig::OSMESA INTERFACE_INCLUDE_DIRECTORIES)
get_target_property(_egl_inc PkgConfig::EGL INTERFACE_INCLUDE_DIRECTORIES)
foreach(_inc IN LISTS _osmesa_inc _egl_inc)
  if(_inc)
    target_include_directories(shadecheck_gl PUBLIC ${_inc})
  endif()
endforeach()

# Whole WebGL pages in headless Chromium (DevTools protocol on a pipe); the capture script is
# compiled into the binary like the profiles.
# The WebGL backend's page script likewise.
set(_capture_js ${CMAKE_CURRENT_SOURCE_DIR}/browser/js/capture.js)
set(_webgl_remote_js ${CMAKE_CURRENT_SOURCE_DIR}/browser/js/webgl_remote.js)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_capture_js} ${_webgl_remote_js})
file(READ ${_capture_js} SHADECHECK_CAPTURE_JS)
file(READ ${_webgl_remote_js} SHADECHECK_WEBGL_REMOTE_JS)
configure_file(browser/src/capture_js.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/capture_js.cpp @ONLY)
shadecheck_layer(browser
  SOURCES browser/src/browser.cpp browser/src/chromium.cpp browser/src/webgl_backend.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/capture_js.cpp
  PUBLIC shadecheck::gl
  PRIVATE nlohmann_json::nlohmann_json)

shadecheck_layer(check
  SOURCES check/src/case_file.cpp check/src/case_reader.cpp check/src/compare.cpp check/src/precision.cpp check/src/runner.cpp
          check/src/worker.cpp check/src/sensitivity.cpp check/src/reference_cache.cpp
  PUBLIC shadecheck::browser nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus tinyobjloader::tinyobjloader shadecheck::fast PkgConfig::XXHASH)
# The reference cache's entries are keyed by the reference's build: a hash of the sources of
# reference/ (and of the profiles' and the runner's sources, which choose its options), taken
# when CMake configures, which
# it does again whenever one of them changes.
file(GLOB_RECURSE _reference_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/../reference/*.h
     ${CMAKE_CURRENT_SOURCE_DIR}/../reference/*.cpp)
list(SORT _reference_sources)
set(_reference_hash_input "")
foreach(_f IN LISTS _reference_sources ITEMS ${CMAKE_CURRENT_SOURCE_DIR}/profiles/src/profile.cpp
        ${CMAKE_CURRENT_SOURCE_DIR}/check/src/runner.cpp)
  file(SHA256 ${_f} _h)
  string(APPEND _reference_hash_input "${_h}")
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_reference_sources}
             ${CMAKE_CURRENT_SOURCE_DIR}/profiles/src/profile.cpp ${CMAKE_CURRENT_SOURCE_DIR}/check/src/runner.cpp)
string(SHA256 _reference_hash "${_reference_hash_input}")
string(SUBSTRING "${_reference_hash}" 0 16 _reference_hash)
set_source_files_properties(check/src/reference_cache.cpp PROPERTIES
  COMPILE_DEFINITIONS "SHADECHECK_REFERENCE_HASH=\"${_reference_hash}\";SHADECHECK_XXH_DISPATCH=$<BOOL:${SHADECHECK_XXH_DISPATCH}>")

shadecheck_layer(report
  SOURCES report/src/report.cpp
  PUBLIC shadecheck::check
  PRIVATE pugixml::pugixml PkgConfig::OIIO)

shadecheck_layer(bench
  SOURCES bench/src/bench_accuracy.cpp
  PUBLIC shadecheck::check
  PRIVATE shadecheck::oracle shadecheck::fast)

shadecheck_layer(grade
  SOURCES grade/src/assignment.cpp grade/src/feedback.cpp grade/src/grade.cpp grade/src/page_grade.cpp grade/src/page_scene.cpp grade/src/js_scan.cpp grade/src/submission.cpp
  PUBLIC shadecheck::report shadecheck::browser
  PRIVATE tomlplusplus::tomlplusplus)

shadecheck_layer(track
  SOURCES track/src/history.cpp track/src/diff.cpp track/src/history_report.cpp track/src/baseline.cpp track/src/merge.cpp
  PUBLIC shadecheck::report
  PRIVATE SQLite::SQLite3)

shadecheck_layer(api
  SOURCES api/src/shadecheck_api.cpp
  PUBLIC shadecheck::check)

# Everything, for the tests and the benchmarks
add_library(shadecheck_harness INTERFACE)
add_library(shadecheck::harness ALIAS shadecheck_harness)
target_link_libraries(shadecheck_harness INTERFACE shadecheck::api shadecheck::bench shadecheck::grade shadecheck::track)

add_executable(shadecheck
  cli/src/main.cpp cli/src/run_command.cpp cli/src/grade_command.cpp cli/src/history_command.cpp
  cli/src/diff_command.cpp cli/src/small_commands.cpp cli/src/check_command.cpp)
target_include_directories(shadecheck PRIVATE cli/src)
target_link_libraries(shadecheck PRIVATE shadecheck::bench shadecheck::grade shadecheck::track CLI11::CLI11 Threads::Threads
                                         shadecheck_warnings)
