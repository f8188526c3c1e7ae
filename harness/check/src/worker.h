// The runner's worker process (private to the check layer): the jobs of a run, the line format in
// which a worker sends each result to the runner, and the worker's main loop. The runner
// (runner.cpp) forks workers, reads their lines, and kills and replaces one that hangs or dies.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "shadecheck/runner.h"

namespace shadecheck::detail {

// One run of the suite: a case on a target, with its own shaders or a mutant's
struct Job {
  std::size_t c;
  Target t;
  int mutant;  // index into the suite's mutants, or -1
};

// One line a result: what the worker knows of it (the runner fills in the ids and what the case
// says); numbers that may be NaN or infinite travel as strings. unwire throws on a malformed record.
nlohmann::json wire(const CaseResult& r, std::size_t job);
void unwire(const nlohmann::json& j, CaseResult& r);
nlohmann::json driver_wire(const DriverInfo& d);
DriverInfo driver_of(const nlohmann::json& j);
std::string dump_line(const nlohmann::json& j);

// Runs jobs [first, end) in this process; `emit` gets each result as it is made and returns false
// to stop.
void run_jobs(const Suite& suite, const std::vector<Job>& jobs, std::size_t first, Renderer& renderer, const RunOptions& opt,
              const std::function<bool(std::size_t, const CaseResult&)>& emit);

// The worker: dies with `parent`, opens the backend, says which driver it has, runs jobs from
// `first`, one line each to `fd`, and exits.
[[noreturn]] void worker(const Suite& suite, const std::vector<Job>& jobs, std::size_t first, const RunOptions& opt, int fd,
                         pid_t parent);

}  // namespace shadecheck::detail
