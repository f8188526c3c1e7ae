// `shadecheck bench accuracy`: what accuracy costs in time, measured (docs/benchmarks.md).
#pragma once

#include <string>
#include <vector>

namespace shadecheck {

struct AccuracyOptions {
  std::string cases = "cases";         // the library (its scenes are the benchmark's)
  std::string out_dir = "bench-accuracy";
  std::string backend = "osmesa";
  int samples = 200000;                 // kernel evaluations per reference mode
};

// Prints the tables and writes out_dir/accuracy.md, accuracy.csv and accuracy.svg; returns the
// exit code. Throws InputError (a bad case library) and EnvironmentError (no GL, an unwritable
// folder); a GL part that cannot run (no EGL for GLES 3) is a row "not measured" instead.
int bench_accuracy(const AccuracyOptions& opt);

}  // namespace shadecheck
