// Regression tracking (docs/ci.md): every run's per-case metrics in an SQLite database, the trend
// of a case over runs, and the difference between two runs: regressions, fixes, and drift (a run
// that still passes but whose max error or band use moved by more than a stated factor). The
// pixel hash tells "changed at all" apart from "got worse".
//
// The database is one file (SQLite, embedded). Writers take it in one IMMEDIATE transaction per
// run and wait for each other (busy timeout), so concurrent runs writing one file lose nothing.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "shadecheck/runner.h"

struct sqlite3;

namespace shadecheck {

// $SHADECHECK_HISTORY if set, else ".shadecheck/history.db" (relative to the working folder).
std::string default_history_path();

// What a run was: where it ran and how it ended.
struct RunInfo {
  std::int64_t run_id = 0;   // 0 until recorded (or for a run read from a results file)
  std::string started_utc;   // "2026-12-12T09:30:00.123Z"
  std::string label;         // --label, else $CI_COMMIT_SHA / $GITHUB_SHA, else empty
  std::string source;        // "history.db#12" or the results file it was read from
  std::string shadecheck_version, backend, context, gl_renderer, gl_version, mesa_version, cpu, lp_num_threads;
  std::string selection;     // what was run: "cases --filter * --target all --shard 1/1"
  double wall_seconds = 0.0;
  int exit_code = 0;
  std::vector<std::string> input_errors;
  int passed = 0, failed = 0, other = 0;  // own runs (not mutants): passing, failing, the rest
};

// One run of one case (or of a mutant against it), as history keeps it.
struct CaseMetrics {
  std::string id, case_name, target, mutant, status, unit, image_hash, case_hash, shader_hash, reason;
  double seconds = 0.0;
  std::optional<double> max_error, band_use, mean_error, max_band_width;  // runs that were compared
  bool flake = false;  // against a baseline: failed, then passed on the rerun (or a known flake)
};

struct RunRecord {
  RunInfo info;
  std::vector<CaseMetrics> results;
};

// pass, warn and undefined-only pass; everything else (fail, crash, timeout, not-applicable,
// the error statuses, missing) does not.
bool passing_status(const std::string& status);

RunRecord record_of(const RunReport& rep, const std::string& label, const std::string& selection = "");
// A results.json (a run's, or merged shards'); throws InputError naming the file.
RunRecord record_of_results_file(const std::string& path);

struct TrendPoint {
  RunInfo run;
  CaseMetrics m;
};

class History {
 public:
  // Opens the database, creating it (and its folder) where it does not exist and `create` is
  // set. Throws InputError for a file that is not a shadecheck history (or is missing, without
  // `create`), EnvironmentError where it cannot be opened.
  explicit History(const std::string& path, bool create = true);
  ~History();
  History(const History&) = delete;
  History& operator=(const History&) = delete;

  [[nodiscard]] const std::string& path() const { return path_; }
  // Records a run in one transaction; returns its run id.
  std::int64_t record(const RunRecord& run);
  // The newest `last` runs, oldest first, with their pass/fail counts.
  [[nodiscard]] std::vector<RunInfo> runs(int last) const;
  // "latest", "latest~K" (K runs before the latest), a run id, or a label ("label:X" or X: the
  // newest run so labelled); throws InputError naming the database where there is no such run.
  [[nodiscard]] std::int64_t resolve(const std::string& ref) const;
  // The newest run before `run_id` on the same backend, context and renderer, of the same
  // selection (paths, filter, targets, shard): what "the last run" means when runs on several
  // drivers or shards share the history; throws InputError if none.
  [[nodiscard]] std::int64_t previous_like(std::int64_t run_id) const;
  [[nodiscard]] RunRecord load(std::int64_t run_id) const;
  // The run ids ("case[target]", "case@mutant[target]") whose id equals `pattern` or matches it
  // as a glob, or (the case's own runs) whose case name matches it, in order.
  [[nodiscard]] std::vector<std::string> ids_matching(const std::string& pattern) const;
  // One id over the newest `last` runs that have it, oldest first.
  [[nodiscard]] std::vector<TrendPoint> trend(const std::string& id, int last) const;
  // Deletes every run but the newest `keep` (and their results), then compacts the file;
  // returns how many runs were deleted.
  int prune(int keep);

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

// Reads a run named on the command line: a results.json file, a folder holding one (a run's
// --out), else a run of the history (see History::resolve).
RunRecord load_run(const std::string& ref, const std::string& history_path);

struct DiffOptions {
  double factor = 2.0;  // drift: max error or band use moved by more than this factor, either way
};

enum class Change { regression, missing, fix, drift, changed, added, unchanged };
const char* change_name(Change c);

struct DiffLine {
  std::string id;
  Change kind = Change::unchanged;
  std::string detail;  // "pass -> fail: ...", "max error 1.2e-07 -> 3.1e-06 abs (x26, worse)"
};

struct RunDiff {
  std::vector<DiffLine> lines;  // every id of either run, most serious kind first
  [[nodiscard]] std::size_t count(Change c) const;
  // A regression or a missing run: `shadecheck diff` exits 1
  [[nodiscard]] bool regressed() const { return count(Change::regression) + count(Change::missing) > 0; }
};

// Classifies every run id of A and B. Drift needs both to pass and the same unit; values below a
// floor count as the floor (2^-24 abs, 0.01 LSB, 0.01 of the band) so that noise at zero is not a
// factor of infinity. A mutant's run regresses when it stops failing (the mutant escapes there).
RunDiff diff_runs(const RunRecord& a, const RunRecord& b, const DiffOptions& opt);
// The diff as JSON (schema "shadecheck.diff" v1): the two runs, the factor, the counts per kind
// and every line.
nlohmann::json diff_json(const RunRecord& a, const RunRecord& b, const DiffOptions& opt, const RunDiff& d);

// An SVG sparkline of max error over a trend (log scale, a dot per run, red where the run did
// not pass), `width` x `height` pixels.
std::string trend_svg(const std::vector<TrendPoint>& trend, int width, int height);
// The same as a line of block characters (one per run) for a terminal.
std::string trend_blocks(const std::vector<TrendPoint>& trend);

// report.html of a run: the summary, and per run a row with its verdict, metrics, images, and its
// trend from the history (where `trends` holds one for its id).
void write_run_html(const RunReport& rep, const RunInfo& info,
                    const std::map<std::string, std::vector<TrendPoint>>& trends,
                    const std::string& path);

}  // namespace shadecheck
