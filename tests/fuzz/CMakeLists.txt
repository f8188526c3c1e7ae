# libFuzzer targets (clang's -fsanitize=fuzzer), built by the "fuzz" preset with ASan + UBSan over
# the whole project (docs/fuzzing.md; ci/fuzz.sh runs each for a fixed count of inputs).
foreach(_t fuzz_case_file fuzz_obj fuzz_submission fuzz_assignment fuzz_profile fuzz_reference_cache fuzz_page_capture)
  add_executable(${_t} ${_t}.cpp)
  target_link_libraries(${_t} PRIVATE shadecheck::harness)
  target_compile_definitions(${_t} PRIVATE SHADECHECK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${_t} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_targets DEPENDS fuzz_case_file fuzz_obj fuzz_submission fuzz_assignment fuzz_profile fuzz_reference_cache fuzz_page_capture)
