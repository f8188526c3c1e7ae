// What the wide-lanes link check (reference/fast/lanes_objects.cmake) must refuse: an object
// compiled with AVX2 flags that emits an inline function of shared linkage (the copy the linker
// might keep for every caller) beside an entry of its own. Compiled, never linked into anything.
#include <cstddef>

namespace shadecheck::probe {

inline __attribute__((noinline)) double sum(const double* v, std::size_t n) {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += v[i];
  return s;
}

double entry(const double* v, std::size_t n) { return sum(v, n); }

}  // namespace shadecheck::probe
