# Fails where an object compiled for a wider target (band_lanes_avx2.cpp, band_lanes_avx3.cpp)
# defines code other objects may bind to, besides its entry: an inline function or template
# instance of shared linkage emitted there could be the copy the linker keeps for the whole
# program, and run its AVX instructions on a CPU without them. Run by the build after
# shadecheck_fast is linked, and as a test.
#   cmake -DNM=<nm> -DOBJECTS=<a.o|b.o|...> -P lanes_objects.cmake
if(NOT NM OR NOT OBJECTS)
  message(FATAL_ERROR "lanes_objects.cmake: give -DNM=<nm> and -DOBJECTS=<object|object...>")
endif()
string(REPLACE "|" ";" objects "${OBJECTS}")
set(bad "")
foreach(object IN LISTS objects)
  execute_process(COMMAND ${NM} --defined-only --extern-only ${object} OUTPUT_VARIABLE out ERROR_VARIABLE err
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "lanes_objects.cmake: ${NM} cannot read ${object}: ${err}")
  endif()
  string(REPLACE "\n" ";" lines "${out}")
  foreach(line IN LISTS lines)
    if(line STREQUAL "")
      continue()
    endif()
    # The entry (shadecheck::ref::band_lanes_<target>()), and data: nm's D, B, R (initialised,
    # zeroed, read-only), V (a weak object: the exception personality's pointer, the type
    # information a sanitizer's checks emit) and u (a unique global) hold no instructions. Code
    # other than the entry, T (global) or W (weak: an inline function's copy) or i (an indirect
    # function), is refused.
    if(line MATCHES " T _ZN10shadecheck3ref[0-9]+band_lanes_[a-z0-9]+Ev$" OR line MATCHES " [DBRVu] [^ ]+$")
      continue()
    endif()
    string(APPEND bad "\n  ${object}: ${line}")
  endforeach()
endforeach()
if(NOT bad STREQUAL "")
  message(FATAL_ERROR "objects compiled for a wider target define code other objects may link to (give it "
                      "internal linkage: reference/fast/band_lanes-inl.h):${bad}")
endif()
