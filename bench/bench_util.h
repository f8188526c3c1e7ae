// Shared by the benchmark programs.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

namespace shadecheck::bench {

// Median of `reps` runs of f, in seconds.
template <typename F> double median_time(int reps, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// The command line every benchmark takes: [CASE PATH...] [--reps N] (paths default to "cases").
struct Args {
  std::vector<std::string> paths;
  int reps = 0;
  std::string parts;  // --parts 1,3: the parts of the benchmark to run (default: all)
  [[nodiscard]] bool part(int k) const { return parts.empty() || parts.find(std::to_string(k)) != std::string::npos; }
};
inline Args parse_args(int argc, char** argv, int default_reps) {
  Args a{{}, default_reps, {}};
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--reps" && i + 1 < argc) a.reps = std::max(1, std::atoi(argv[++i]));
    else if (s == "--parts" && i + 1 < argc) a.parts = argv[++i];
    else a.paths.push_back(s);
  }
  if (a.paths.empty()) a.paths.push_back("cases");
  return a;
}

}  // namespace shadecheck::bench
