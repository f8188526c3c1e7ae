// Baselines as Mesa's CI keeps them (docs/ci.md): the expected status of the runs that do not
// pass, and patterns of known flakes.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "shadecheck/runner.h"

namespace shadecheck {

// "id,status" lines (comments with #), e.g. "sphere.x[rgba8],fail". A run not listed is
// expected to pass. Throws InputError naming the file and line.
std::map<std::string, std::string> load_baseline(const std::string& path);
// One glob per line over run ids (comments with #).
std::vector<std::string> load_flakes(const std::string& path);

struct BaselineOutcome {
  std::vector<std::string> regressions;       // "id: expected pass, now fail"
  std::vector<std::string> unexpected_passes; // "id: expected fail, now pass"
  std::vector<std::string> flakes;            // "id: fail, then passed on the rerun" / known flake
  std::vector<std::string> flake_ids;         // the ids of those
  [[nodiscard]] bool ok() const { return regressions.empty() && unexpected_passes.empty(); }
};

// Compares a run with its baseline (the case's own runs; mutants are judged as always). A run
// listed as flaky never counts as a regression; `rerun_passed` holds ids whose failure went away
// on a rerun (flakes, reported, not hidden).
BaselineOutcome compare_to_baseline(const RunReport& rep, const std::map<std::string, std::string>& baseline,
                                    const std::vector<std::string>& flakes, const std::vector<std::string>& rerun_passed);

// failures.csv: the runs that did not pass, as "id,status": usable as the next baseline.
void write_failures_csv(const RunReport& rep, const std::string& path);

}  // namespace shadecheck
