# The layers are held by the build (docs/architecture.md): a layer's sources see only the headers
# of the layers it links, so a lower layer that includes a higher layer's header does not compile.
# Each probe is one line, `#include` of a header, compiled with exactly one layer's settings; a
# ctest builds it. The downward includes must compile; every upward one must fail, naming the
# header it cannot find (a failure for any other reason does not pass).
set(_probes
  # layer    header it includes      allowed
  "gl        profile.h               yes"
  "check     golden.h                yes"
  "track     report.h                yes"
  "util      profile.h               no"
  "profiles  renderer.h              no"
  "gl        case_file.h             no"
  "check     report.h                no"   # the runner once wrote images through the report layer
  "report    grade.h                 no"
  "report    history.h               no"
  "grade     history.h               no"
  "track     grade.h                 no"
  "api       grade.h                 no"
  "browser   case_file.h             no"   # the browser captures; reading a capture as a case is grade's
  "grade     browser.h               yes"
  "check     webgl_backend.h         yes"   # the runner opens the browser backend
  "gl        webgl_backend.h         no")   # the GL layer's Backend is implemented above it, not seen
foreach(_p IN LISTS _probes)
  string(REGEX REPLACE " +" ";" _f "${_p}")
  list(GET _f 0 _layer)
  list(GET _f 1 _header)
  list(GET _f 2 _allowed)
  string(REPLACE ".h" "" _stem "${_header}")
  set(_name layer_probe_${_layer}_includes_${_stem})
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${_name}.cpp "#include \"shadecheck/${_header}\"\n")
  add_library(${_name} OBJECT EXCLUDE_FROM_ALL ${CMAKE_CURRENT_BINARY_DIR}/${_name}.cpp)
  target_link_libraries(${_name} PRIVATE shadecheck::${_layer})
  set(_test layers.${_layer}_includes_${_stem})
  add_test(NAME ${_test} COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${_name})
  # One build of the tree at a time
  set_tests_properties(${_test} PROPERTIES RESOURCE_LOCK build_tree)
  if(_allowed STREQUAL "no")
    set_tests_properties(${_test} PROPERTIES PASS_REGULAR_EXPRESSION "shadecheck/${_header}: No such file or directory")
  endif()
endforeach()
