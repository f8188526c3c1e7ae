find_package(GTest REQUIRED)
include(GoogleTest)

set(SHADECHECK_TEST_DEFS
  SHADECHECK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SHADECHECK_BINARY="$<TARGET_FILE:shadecheck>")

# The tests mirror the layers (reference/, util/, gl/, check/, grade/, track/, api/, cli/); their
# helpers are in support/.
include_directories(support)

# Pure reference tests: no GL.
add_executable(reference_tests reference/model_test.cpp reference/raster_test.cpp reference/band_test.cpp
                               reference/property_test.cpp reference/fast_render_test.cpp reference/mistakes_test.cpp)
target_link_libraries(reference_tests PRIVATE shadecheck::reference shadecheck::oracle shadecheck::fast GTest::gtest_main shadecheck_warnings)
gtest_discover_tests(reference_tests)

# Harness tests: comparator, case files, profiles, and real OSMesa contexts.
add_executable(harness_tests util/safety_test.cpp gl/renderer_test.cpp gl/gl_coverage_test.cpp check/case_file_test.cpp check/reference_cache_test.cpp
                             check/compare_test.cpp check/sensitivity_test.cpp check/hard_cases_test.cpp check/hostile_input_test.cpp check/precision_test.cpp
                             grade/submission_test.cpp grade/hostile_submission_test.cpp track/history_test.cpp
                             track/baseline_test.cpp api/api_test.cpp profiles/profile_file_test.cpp check/band_lanes_test.cpp
                             track/reports_in_browser_test.cpp grade/page_scene_test.cpp)
target_link_libraries(harness_tests PRIVATE shadecheck::harness SQLite::SQLite3 GTest::gtest_main shadecheck_warnings)
target_compile_definitions(harness_tests PRIVATE ${SHADECHECK_TEST_DEFS})
gtest_discover_tests(harness_tests PROPERTIES ENVIRONMENT "LP_NUM_THREADS=2")

# End to end: the shadecheck binary in a child process, as a user runs it.
add_executable(cli_tests cli/cli_test.cpp cli/hostile_cli_test.cpp cli/eye_space_test.cpp cli/profiles_test.cpp grade/grade_test.cpp grade/intake_test.cpp grade/corpus_test.cpp
                         grade/page_test.cpp cli/browser_backend_test.cpp)
target_link_libraries(cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json pugixml::pugixml shadecheck_warnings)
target_compile_definitions(cli_tests PRIVATE ${SHADECHECK_TEST_DEFS})
add_dependencies(cli_tests shadecheck)
gtest_discover_tests(cli_tests PROPERTIES ENVIRONMENT "LP_NUM_THREADS=2")

# The bands' kernel compiled for wider targets defines nothing but its entries (the check the
# build runs after shadecheck_fast), and the check refuses an AVX2 object that defines a shared
# inline function
if(SHADECHECK_LANES_CHECK)
  add_test(NAME lanes.wide_objects_define_only_their_entries COMMAND ${SHADECHECK_LANES_CHECK})
  add_library(lanes_shared_inline_probe OBJECT lanes/shared_inline_probe.cpp)
  target_compile_options(lanes_shared_inline_probe PRIVATE -mavx2 -mfma)
  add_test(NAME lanes.check_refuses_a_shared_inline_function
           COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:lanes_shared_inline_probe>,|>"
                   -P ${PROJECT_SOURCE_DIR}/reference/fast/lanes_objects.cmake)
  set_tests_properties(lanes.check_refuses_a_shared_inline_function PROPERTIES
                       PASS_REGULAR_EXPRESSION "probe.cpp.o: [0-9a-f]+ W _ZN10shadecheck5probe3sumEPKdm")
endif()

# The layers held by the build: an upward include does not compile
add_subdirectory(layers)

# CLI smoke tests
add_test(NAME cli.help COMMAND shadecheck --help)
add_test(NAME cli.version COMMAND shadecheck --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "shadecheck ${PROJECT_VERSION}")

# The project's cases as ctest tests, one per case file: `ctest -R lighted_cube`
file(GLOB_RECURSE _case_files RELATIVE ${PROJECT_SOURCE_DIR}/cases ${PROJECT_SOURCE_DIR}/cases/*.toml)
foreach(_f IN LISTS _case_files)
  if(_f MATCHES "^mutants/")
    continue()
  endif()
  string(REGEX REPLACE "\\.toml$" "" _name "${_f}")
  string(REPLACE "/" "." _name "${_name}")
  add_test(NAME case.${_name} COMMAND shadecheck run ${PROJECT_SOURCE_DIR}/cases/${_f} --no-images)
  set_tests_properties(case.${_name} PROPERTIES ENVIRONMENT "LP_NUM_THREADS=2")
endforeach()
