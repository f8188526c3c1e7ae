// shadecheck: the command line.
//   shadecheck run [PATH...] [--filter GLOB] [--out DIR] [--target rgba8|rgba32f|all] [--backend osmesa|egl]
//   shadecheck cases [PATH...] [--markdown]
//   shadecheck grade --assignment FILE SUBMISSION... [--out DIR]
//   shadecheck run ... --shard K/N;  shadecheck merge --out FILE RESULTS...
//   shadecheck run ... [--baseline FILE] [--flakes FILE] [--history DB | --no-history] [--label TEXT]
//   shadecheck history [CASE] [--history DB] [--last N] [--record RESULTS...] [--keep N]
//   shadecheck diff RUN_A [RUN_B] [--history DB] [--factor F] [--all] [--fail-on-drift] [--json FILE]
//   shadecheck bench accuracy [--cases DIR] [--out DIR] [--backend osmesa|egl]
// Exit codes: 0 all good, 1 some case failed (or a mutant was not caught), 2 bad input or environment.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <cstdlib>
#include <iostream>

#include <csignal>
#include <cerrno>
#include <sys/wait.h>
#include <cstring>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "shadecheck/baseline.h"
#include "shadecheck/bench_accuracy.h"
#include "shadecheck/errors.h"
#include "shadecheck/grade.h"
#include "shadecheck/history.h"
#include "shadecheck/process.h"
#include "shadecheck/safety.h"
#include "shadecheck/report.h"

#include <nlohmann/json.hpp>
#include "shadecheck/runner.h"

namespace {

std::size_t open_descriptors() {
  std::error_code ec;
  std::size_t n = 0;
  for (std::filesystem::directory_iterator it("/proc/self/fd", ec), end; !ec && it != end; it.increment(ec)) ++n;
  return n;
}

// SIGINT / SIGTERM during `run`: the signal's number; the runner stops, the command keeps what is done
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int sig) { g_stop = sig; }
void catch_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking poll returns at once
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// Runs a subcommand's body; bad input and an unusable environment end it with their message and
// exit code 2 (never an uncaught exception).
template <class Body>
int guarded(Body&& body) {
  try {
    return body();
  } catch (const shadecheck::InputError& e) {
    std::cerr << "shadecheck: " << e.what() << "\n";
  } catch (const shadecheck::EnvironmentError& e) {
    std::cerr << "shadecheck: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "shadecheck: " << e.what() << "\n";
  }
  return 2;
}

struct HistoryArgs {
  std::string path = shadecheck::default_history_path();
  bool off = false;
  std::string label;
};

// Against a baseline: a failing run is rerun once (a changed outcome is a flake, printed, never
// hidden); prints the regressions and unexpected passes; returns the exit code.
int judge_against_baseline(const shadecheck::RunOptions& opt, const shadecheck::RunReport& report,
                           const std::map<std::string, std::string>& baseline, const std::vector<std::string>& flakes,
                           shadecheck::BaselineOutcome& b) {
  using namespace shadecheck;
  std::vector<std::string> rerun_passed;
  for (const CaseResult& r : report.results) {
    if (!report.interrupted.empty()) break;  // no reruns after an interruption
    if (!r.mutant.empty() || r.verdict == Verdict::pass || r.verdict == Verdict::warn ||
        r.verdict == Verdict::undefined_only || r.verdict == Verdict::not_applicable)
      continue;
    if (const auto it = baseline.find(r.id); it != baseline.end() && it->second == verdict_name(r.verdict)) continue;
    RunOptions again = opt;
    again.filter = r.case_name;
    again.targets = {r.target};
    again.shard = again.shards = 1;
    again.out_dir.clear();
    again.write_images = false;
    again.on_result = nullptr;  // the rerun is judged here, not printed or journalled as a run of its own
    again.on_driver = nullptr;
    try {
      const RunReport rr = run_suite(again);
      for (const CaseResult& x : rr.results)
        if (x.id == r.id && (x.verdict == Verdict::pass || x.verdict == Verdict::warn)) rerun_passed.push_back(r.id);
    } catch (const EnvironmentError& e) {
      std::cout << "RERUN FAILED    " << r.id << ": " << e.what() << "\n";
    }
  }
  b = compare_to_baseline(report, baseline, flakes, rerun_passed);
  for (const std::string& f : b.flakes) std::cout << "FLAKE           " << f << "\n";
  for (const std::string& f : b.regressions) std::cout << "REGRESSION      " << f << "\n";
  for (const std::string& f : b.unexpected_passes) std::cout << "UNEXPECTED PASS " << f << " (update the baseline)\n";
  std::cout << fmt::format("Baseline: {} regression(s), {} unexpected pass(es), {} flake(s)\n", b.regressions.size(),
                           b.unexpected_passes.size(), b.flakes.size());
  if (!report.input_errors.empty() || !report.interrupted.empty()) return 2;
  return b.ok() ? 0 : 1;
}

int run_command(shadecheck::RunOptions opt, const std::string& target, const std::string& api, int gl_threads,
                const std::string& baseline_file, const std::string& flakes_file, const HistoryArgs& hist) {
  using namespace shadecheck;
  std::map<std::string, std::string> baseline;
  std::vector<std::string> flakes;
  if (!baseline_file.empty()) baseline = load_baseline(baseline_file);
  if (!flakes_file.empty()) flakes = load_flakes(flakes_file);
  if (target == "rgba8") opt.targets = {Target::rgba8};
  else if (target == "rgba32f") opt.targets = {Target::rgba32f};
  // Where the GL library lives, for machines that keep it elsewhere (and for the tests of a
  // missing library).
  const char* lib = std::getenv(opt.backend == "egl" ? "SHADECHECK_EGL_LIBRARY" : "SHADECHECK_OSMESA_LIBRARY");
  if (lib && *lib) opt.backend_options.library = lib;
  opt.backend_options.api = api == "gles2"     ? ContextApi::gles2
                           : api == "gles3"   ? ContextApi::gles3
                           : api == "gl-core" ? ContextApi::gl_core
                                              : ContextApi::gl_compat;

  // Fixed thread count for llvmpipe, unless the environment sets one: runs are reproducible.
  if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", std::to_string(gl_threads).c_str(), 1);
  std::string selection;
  for (const std::string& p : opt.paths) selection += p + " ";
  selection += fmt::format("--filter {} --target {} --shard {}/{}", opt.filter, target, opt.shard, opt.shards);
  const nlohmann::json selection_json{{"paths", opt.paths}, {"filter", opt.filter}, {"target", target},
                                      {"shard", opt.shard}, {"shards", opt.shards}};
  // The output folder is checked before anything runs, and every result is appended to its
  // journal the moment it exists: a killed run leaves what it finished
  Journal journal;
  if (!opt.out_dir.empty()) {
    journal = Journal(opt.out_dir + "/results.jsonl");
    journal.append(nlohmann::json{{"schema", "shadecheck.journal"},
                                  {"schema_version", kJournalSchemaVersion},
                                  {"shadecheck_version", SHADECHECK_VERSION},
                                  {"selection", selection_json}}
                       .dump());
  }
  const auto jline = [](const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); };
  std::string journal_error;
  const auto journal_append = [&](const nlohmann::json& j) {
    try {
      journal.append(jline(j));
    } catch (const std::exception& e) {
      if (journal_error.empty()) journal_error = e.what();
    }
  };
  std::string cpu = cpu_model(), lp = std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : "unset";
  opt.on_driver = [&](const DriverInfo& d) {
    std::cout << fmt::format("shadecheck {} | {} ({}) | {} | {} | LP_NUM_THREADS={} | {}\n", SHADECHECK_VERSION, d.backend,
                             d.context, d.renderer, d.version, lp, cpu)
              << std::flush;
    journal_append({{"producer",
                     {{"backend", d.backend}, {"context", d.context}, {"gl_vendor", d.vendor}, {"gl_renderer", d.renderer},
                      {"gl_version", d.version}, {"glsl_version", d.glsl_version}, {"mesa_version", d.mesa_version},
                      {"cpu", cpu}, {"lp_num_threads", lp}}}});
  };
  opt.on_result = [&](const CaseResult& r) {
    std::cout << terminal_line(r) << "\n" << std::flush;
    journal_append(case_json(r));
  };
  opt.stop = &g_stop;
  g_stop = 0;
  catch_stop_signals();
  const RunReport report = run_suite(opt);
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  for (const std::string& e : report.input_errors) {
    std::cout << "ERROR  " << terminal_safe(e) << "\n";
    journal_append({{"input_error", e}});
  }
  if (!report.interrupted.empty())
    std::cout << fmt::format("INTERRUPTED     by {}: {}; what finished is kept\n", strsignal(g_stop), report.interrupted);
  for (const MutantSummary& m : report.mutants) {
    if (m.runs == 0) continue;
    std::cout << fmt::format("{:<15} {} ({}): failed {} of {} runs\n", m.caught() ? "MUTANT CAUGHT" : "MUTANT MISSED",
                             m.name, m.mistake, m.failed, m.runs);
  }
  std::cout << summary_line(report) << "\n";
  const bool judged = !baseline_file.empty() || !flakes_file.empty();
  BaselineOutcome outcome;
  const int code = judged ? judge_against_baseline(opt, report, baseline, flakes, outcome) : report.exit_code();
  // The results first, so that nothing is lost if the history cannot be written
  if (!opt.out_dir.empty()) {
    nlohmann::json extra = nlohmann::json::object();
    extra["selection"] = selection_json;
    if (judged)
      extra["baseline"] = {{"baseline_file", baseline_file},   {"flakes_file", flakes_file},
                           {"regressions", outcome.regressions}, {"unexpected_passes", outcome.unexpected_passes},
                           {"flakes", outcome.flakes},           {"exit_code", code}};
    write_results_json(report, opt.out_dir + "/results.json", extra);
    write_junit_xml(report, opt.out_dir + "/junit.xml");
    write_results_csv(report, opt.out_dir + "/results.csv");
    write_failures_csv(report, opt.out_dir + "/failures.csv");
  }
  // Recorded with the exit code the command gives
  RunInfo recorded;
  std::map<std::string, std::vector<TrendPoint>> trends;
  std::string history_error;
  if (!hist.off) {
    try {
      const auto t0 = std::chrono::steady_clock::now();
      History h(hist.path);
      RunRecord rec = record_of(report, hist.label, selection);
      for (CaseMetrics& m : rec.results)
        m.flake = std::find(outcome.flake_ids.begin(), outcome.flake_ids.end(), m.id) != outcome.flake_ids.end();
      rec.info.exit_code = code;
      recorded = rec.info;
      recorded.run_id = h.record(rec);
      recorded.source = fmt::format("{}#{}", hist.path, recorded.run_id);
      std::cout << fmt::format("History: run {} recorded in {} ({:.0f} ms)\n", recorded.run_id, hist.path,
                               1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (!opt.out_dir.empty())
        for (const CaseResult& r : report.results) trends[r.id] = h.trend(r.id, 30);
    } catch (const std::exception& e) {
      history_error = e.what();
    }
  }
  if (!opt.out_dir.empty()) {
    write_run_html(report, recorded, trends, opt.out_dir + "/report.html");
    std::cout << "Results: " << opt.out_dir << "/results.json, junit.xml, results.csv, failures.csv, report.html\n";
  }
  journal_append({{"end", {{"exit_code", code}, {"wall_seconds", report.wall_seconds}}}});
  if (!history_error.empty()) {
    std::cerr << "shadecheck: the run is not recorded in the history: " << history_error
              << " (--history FILE elsewhere, or --no-history)\n";
    return 2;
  }
  if (!journal_error.empty()) {
    std::cerr << "shadecheck: the journal is incomplete: " << journal_error << "\n";
    return 2;
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shadecheck: conformance harness for Phong lighting shaders"};
  app.set_version_flag("--version", std::string("shadecheck ") + SHADECHECK_VERSION);
  app.require_subcommand(1);

  shadecheck::RunOptions opt;
  std::string target = "all", api = "gl";
  int gl_threads = 2;
  bool no_images = false;
  CLI::App* run = app.add_subcommand("run", "Run cases: reference against GL, per-pixel report and verdict");
  run->add_option("paths", opt.paths, "case files or folders (searched recursively for *.toml)")->default_str("cases");
  run->add_option("--filter", opt.filter, "glob over case names")->capture_default_str();
  run->add_option("--out", opt.out_dir, "output folder for results.json and images");
  run->add_option("--target", target, "framebuffer: rgba8, rgba32f or all")
      ->check(CLI::IsMember({"rgba8", "rgba32f", "all"}))
      ->capture_default_str();
  run->add_option("--backend", opt.backend, "GL backend: osmesa or egl")
      ->check(CLI::IsMember({"osmesa", "egl"}))
      ->capture_default_str();
  run->add_option("--api", api, "context: gl (desktop compatibility), gl-core (desktop 3.3+ core), gles2, gles3 (all but gl: EGL only)")
      ->check(CLI::IsMember({"gl", "gl-core", "gles2", "gles3"}))
      ->capture_default_str();
  run->add_option("--gl-threads", gl_threads, "LP_NUM_THREADS for llvmpipe, unless set in the environment")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  run->add_flag("--no-images", no_images, "write results.json only");
  run->add_option("--case-timeout", opt.case_timeout,
                  "seconds one run of a case may take (its process is killed: verdict timeout); 0: no worker process, no limit")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();

  std::vector<std::string> list_paths;
  bool markdown = false;
  CLI::App* cases = app.add_subcommand("cases", "List cases and mutants with their effect sets");
  cases->add_option("paths", list_paths, "case files or folders")->default_str("cases");
  cases->add_flag("--markdown", markdown, "print the cases x effects matrix as a Markdown table");

  shadecheck::AccuracyOptions acc;
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks (not tests): what accuracy costs in time");
  CLI::App* accuracy = bench->add_subcommand("accuracy", "Reference modes and GL settings: time per megapixel against error");
  bench->require_subcommand(1);
  accuracy->add_option("--cases", acc.cases, "the case library whose scenes it uses")->capture_default_str();
  accuracy->add_option("--out", acc.out_dir, "where accuracy.md, accuracy.csv and accuracy.svg go")->capture_default_str();
  accuracy->add_option("--backend", acc.backend, "GL backend for the GL side: osmesa or egl")
      ->check(CLI::IsMember({"osmesa", "egl"}))
      ->capture_default_str();
  accuracy->add_option("--samples", acc.samples, "kernel evaluations per reference mode")
      ->check(CLI::Range(1000, 100000000))
      ->capture_default_str();

  std::string assignment_file;
  std::vector<std::string> submissions;
  shadecheck::GradeOptions gopt;
  bool grade_no_images = false;
  CLI::App* grade = app.add_subcommand("grade", "Grade student submissions against an assignment");
  grade->add_option("--assignment", assignment_file, "the assignment file (docs/grading.md)")->required();
  grade->add_option("submissions", submissions,
                    "a submission (a folder at any depth, a page or script file), or a folder of folders (a batch)");
  CLI::Option* grade_out =
      grade->add_option("--out", gopt.out_dir, "where results.json, report.html and gradebook.csv go")->capture_default_str();
  bool gradescope = false;
  grade->add_flag("--gradescope", gradescope,
                  "Gradescope's autograder: the submission is /autograder/submission (or the one given) and "
                  "/autograder/results/results.json (or --out's) is written");
  grade->add_option("--backend", gopt.backend, "GL backend: osmesa or egl")
      ->check(CLI::IsMember({"osmesa", "egl"}))
      ->capture_default_str();
  grade->add_flag("--no-images", grade_no_images, "no images in the reports");

  std::string shard = "1/1", baseline_file, flakes_file;
  run->add_option("--baseline", baseline_file, "expected statuses (id,status lines): exit 1 on a regression or an unexpected pass");
  run->add_option("--flakes", flakes_file, "globs over run ids known to be flaky");
  run->add_option("--shard", shard, "K/N: run every Nth case, starting with the Kth (interleaved)")->capture_default_str();
  HistoryArgs hist;
  run->add_option("--history", hist.path, "the SQLite history the run is recorded in ($SHADECHECK_HISTORY)")
      ->capture_default_str();
  run->add_flag("--no-history", hist.off, "record nothing");
  run->add_option("--label", hist.label, "the run's label in the history (default $CI_COMMIT_SHA or $GITHUB_SHA)");
  std::vector<std::string> merge_inputs;
  std::string merge_out;
  CLI::App* merge = app.add_subcommand("merge", "Join the results.json of shard runs into one");
  merge->add_option("--out", merge_out, "the merged results.json")->required();
  merge->add_option("inputs", merge_inputs, "results.json files of the shards")->required();

  std::string history_case, history_db = shadecheck::default_history_path(), record_label;
  std::vector<std::string> record_files;
  int last = 20;
  CLI::App* history = app.add_subcommand("history", "Runs recorded in the history, or one case's trend over them");
  history->add_option("case", history_case, "a run id (case[target]) or a glob over ids and case names");
  history->add_option("--history", history_db, "the SQLite history ($SHADECHECK_HISTORY)")->capture_default_str();
  history->add_option("--last", last, "how many runs")->check(CLI::Range(1, 1000000))->capture_default_str();
  history->add_option("--record", record_files, "record these results.json files (merged shards, say) as runs");
  history->add_option("--label", record_label, "the label of the runs --record records");
  int keep = 0;
  history->add_option("--keep", keep, "delete all but the newest N runs (then compact the file)")
      ->check(CLI::Range(1, 100000000));

  std::string diff_a, diff_b, diff_db = shadecheck::default_history_path();
  shadecheck::DiffOptions dopt;
  bool diff_all = false, fail_on_drift = false;
  CLI::App* diff = app.add_subcommand("diff", "What changed from run A to run B: regressions, fixes, drift");
  diff->add_option("run_a", diff_a,
                   "a results.json (or a run's --out folder), or a run of the history: its id, latest, latest~K, a label")
      ->required();
  diff->add_option("run_b", diff_b,
                   "the same for the later run; without it, RUN_A (of the history) against the run before it on the same "
                   "backend, context and renderer");
  diff->add_option("--history", diff_db, "the SQLite history ($SHADECHECK_HISTORY)")->capture_default_str();
  diff->add_option("--factor", dopt.factor, "drift: max error or band use moved by more than this factor")
      ->check(CLI::Range(1.0, 1e12))
      ->capture_default_str();
  diff->add_flag("--all", diff_all, "list unchanged runs too");
  diff->add_flag("--fail-on-drift", fail_on_drift, "exit 1 on drift as on a regression");
  std::string diff_json_file;
  diff->add_option("--json", diff_json_file, "also write the diff as JSON (schema shadecheck.diff) to this file");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  using namespace shadecheck;
  if (merge->parsed()) {
    return guarded([&] {
      const nlohmann::json m = merge_results(merge_inputs);
      std::filesystem::create_directories(std::filesystem::path(merge_out).parent_path().empty()
                                              ? std::filesystem::path(".")
                                              : std::filesystem::path(merge_out).parent_path());
      std::ofstream out(merge_out);
      out << m.dump(2) << "\n";
      if (!out) throw EnvironmentError("cannot write " + merge_out);
      std::cout << fmt::format("Merged {} results from {} files into {}; exit code {}\n", m["results"].size(),
                               merge_inputs.size(), merge_out, m["exit_code"].get<int>());
      return m["exit_code"].get<int>();
    });
  }
  if (run->parsed()) {
    if (opt.paths.empty()) opt.paths = {"cases"};
    {
      int k = 0, n = 0;
      char slash = 0;
      std::istringstream ss(shard);
      if (!(ss >> k >> slash >> n) || slash != '/' || n < 1 || k < 1 || k > n || !ss.eof()) {
        std::cerr << "shadecheck: --shard must be K/N with 1 <= K <= N, not '" << shard << "'\n";
        return 2;
      }
      opt.shard = k;
      opt.shards = n;
    }
    opt.write_images = !no_images;
    return guarded([&] { return run_command(opt, target, api, gl_threads, baseline_file, flakes_file, hist); });
  }
  if (history->parsed()) {
    return guarded([&] {
      if (!record_files.empty()) {
        History h(history_db);
        for (const std::string& f : record_files) {
          RunRecord r = record_of_results_file(f);
          r.info.label = record_label;
          std::cout << fmt::format("History: run {} recorded from {} in {}\n", h.record(r), f, history_db);
        }
        if (history_case.empty() && keep == 0) return 0;
      }
      if (keep > 0) {
        History h(history_db, false);
        const int n = h.prune(keep);
        std::cout << fmt::format("History: {} run(s) deleted, the newest {} kept in {}\n", n, keep, history_db);
        if (history_case.empty()) return 0;
      }
      const History h(history_db, false);
      if (history_case.empty()) {
        const std::vector<RunInfo> runs = h.runs(last);
        std::cout << fmt::format("{:>5}  {:<24}  {:<20}  {:<36}  {:>5} {:>5} {:>5}  {:>8}  {}\n", "run", "started (UTC)",
                                 "label", "backend (context)", "pass", "fail", "other", "wall s", "exit");
        for (const RunInfo& r : runs)
          std::cout << fmt::format("{:>5}  {:<24}  {:<20}  {:<36}  {:>5} {:>5} {:>5}  {:>8.2f}  {}\n", r.run_id, r.started_utc,
                                   r.label.substr(0, 20), r.backend + " (" + r.context + ")", r.passed, r.failed, r.other,
                                   r.wall_seconds, r.exit_code);
        std::cout << fmt::format("{} run(s) shown from {}\n", runs.size(), history_db);
        return 0;
      }
      const std::vector<std::string> ids = h.ids_matching(history_case);
      if (ids.empty()) throw InputError(history_db, 0, "no run of the history matches '" + history_case + "'");
      for (const std::string& id : ids) {
        const std::vector<TrendPoint> t = h.trend(id, last);
        std::size_t changes = 0;
        for (std::size_t i = 1; i < t.size(); ++i) changes += t[i].m.image_hash != t[i - 1].m.image_hash;
        std::cout << fmt::format("{}  {}  (max error, {} runs; pixels changed {} time(s))\n", id, trend_blocks(t), t.size(),
                                 changes);
        for (std::size_t i = 0; i < t.size(); ++i) {
          const TrendPoint& p = t[i];
          const auto num = [](const std::optional<double>& v) { return v ? fmt::format("{:.4g}", *v) : std::string("-"); };
          std::cout << fmt::format("  run {:>4}  {:<24}  {:<20}  {:<15} max error {:>10} {:<3}  band use {:>8}  pixels {}{}{}\n",
                                   p.run.run_id, p.run.started_utc, p.run.label.substr(0, 20), p.m.status, num(p.m.max_error),
                                   p.m.unit, num(p.m.band_use), p.m.image_hash.substr(0, 8),
                                   i > 0 && t[i - 1].m.image_hash != p.m.image_hash ? " (changed)" : "",
                                   p.m.flake ? " (flake)" : "");
        }
      }
      return 0;
    });
  }
  if (diff->parsed()) {
    return guarded([&] {
      if (dopt.factor <= 1.0) throw InputError("", 0, "--factor must be above 1");
      RunRecord a, b;
      if (diff_b.empty()) {
        if (!std::filesystem::exists(diff_db)) throw InputError(diff_db, 0, "no history here yet: with one run, diff needs one");
        const History h(diff_db, false);
        const std::int64_t later = h.resolve(diff_a);
        b = h.load(later);
        a = h.load(h.previous_like(later));
      } else {
        a = load_run(diff_a, diff_db);
        b = load_run(diff_b, diff_db);
      }
      const auto describe = [](const RunInfo& r) {
        return fmt::format("{} ({}{}, {} ({}), {} pass / {} fail{})", r.source, r.started_utc.empty() ? "" : r.started_utc,
                           r.label.empty() ? "" : " " + r.label, r.backend, r.context, r.passed, r.failed,
                           r.selection.empty() ? "" : "; " + r.selection);
      };
      std::cout << "A: " << describe(a.info) << "\nB: " << describe(b.info) << "\n";
      if (a.info.backend != b.info.backend || a.info.context != b.info.context || a.info.gl_renderer != b.info.gl_renderer ||
          a.info.mesa_version != b.info.mesa_version)
        std::cout << "NOTE            A and B ran on different drivers or contexts: changes may be the driver's\n";
      const RunDiff d = diff_runs(a, b, dopt);
      for (const DiffLine& l : d.lines) {
        if (l.kind == Change::unchanged && !diff_all) continue;
        std::string kind = change_name(l.kind);
        for (char& c : kind) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        std::cout << fmt::format("{:<15} {} {}\n", kind, l.id, l.detail);
      }
      std::cout << fmt::format(
          "Diff: {} regression(s), {} missing, {} fix(es), {} drift (factor {:g}), {} changed, {} added, {} unchanged\n",
          d.count(Change::regression), d.count(Change::missing), d.count(Change::fix), d.count(Change::drift), dopt.factor,
          d.count(Change::changed), d.count(Change::added), d.count(Change::unchanged));
      if (!diff_json_file.empty()) {
        std::ofstream out(diff_json_file);
        out << diff_json(a, b, dopt, d).dump(2) << "\n";
        if (!out) throw EnvironmentError("cannot write " + diff_json_file);
      }
      return d.regressed() || (fail_on_drift && d.count(Change::drift) > 0) ? 1 : 0;
    });
  }
  if (grade->parsed()) {
    if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", "2", 1);
    gopt.images = !grade_no_images;
    if (gradescope) {
      gopt.single = true;
      if (submissions.empty()) submissions = {"/autograder/submission"};
      if (grade_out->count() == 0) gopt.out_dir = "/autograder/results";
    }
    if (submissions.empty()) {
      std::cerr << "shadecheck: grade needs a submission (a folder or a file), or --gradescope\n";
      return 2;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t fds_at_start = open_descriptors();
    const int rc = guarded([&] {
      const Assignment a = load_assignment(assignment_file);
      const std::vector<SubmissionGrade> grades = shadecheck::grade(a, submissions, gopt);
      if (gradescope && grades.size() == 1) {
        // Exactly where Gradescope reads it
        std::ifstream in(gopt.out_dir + "/" + grades[0].name + "/results.json", std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        write_file_atomic(gopt.out_dir + "/results.json", text.str());
      }
      for (const SubmissionGrade& g : grades) {
        // Student text (names, driver logs with a student's #error) never reaches the terminal raw
        std::cout << fmt::format("{:<32} {:>6g} / {:<6g} {}\n", g.name, g.score, g.max_score,
                                 g.status == "graded" ? fmt::format("({:.2f} s)", g.seconds)
                                                      : g.status + ": " + terminal_safe(g.message));
        if (g.status == "graded" && !g.message.empty()) std::cout << "    " << terminal_safe(g.message) << "\n";
        for (const std::string& n : g.notes) std::cout << "    note: " << terminal_safe(n) << "\n";
        for (const CaseGrade& c : g.cases) {
          std::cout << fmt::format("    {:<14} {:<40} {:>5g} / {:<5g} {}\n", c.verdict, c.name, c.points, c.max_points,
                                   terminal_safe(c.points >= c.max_points ? c.attribution : c.reason));
          if (c.points < c.max_points && !c.mistake.empty()) std::cout << "                   looks like: " << c.mistake << "\n";
          if (c.points < c.max_points && !c.attribution.empty()) std::cout << "                   terms: " << c.attribution << "\n";
        }
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cout << fmt::format("Graded {} submission(s) in {:.2f} s ({:.2f} s per submission); gradebook: {}/gradebook.csv\n",
                               grades.size(), wall, grades.empty() ? 0.0 : wall / double(grades.size()), gopt.out_dir);
      // Every child reaped, every descriptor closed: said, so that a leak shows
      errno = 0;
      const bool children_left = waitpid(-1, nullptr, WNOHANG) >= 0 || errno != ECHILD;
      std::cout << fmt::format("Processes: {} child process(es) left; file descriptors: {} open at the start, {} at the end\n",
                               children_left ? "some" : "0", fds_at_start, open_descriptors());
      return 0;
    });
    if (rc == 2 && gradescope) {
      // Gradescope shows the student results.json only: a broken autograder says so there
      try {
        write_file_atomic(gopt.out_dir + "/results.json",
                          nlohmann::json{{"score", 0},
                                         {"output", "The autograder could not grade this submission (an error of the "
                                                    "assignment or the grading machine, not of your work); the course "
                                                    "staff see the details in the autograder's output."},
                                         {"tests", nlohmann::json::array()}}
                                  .dump(2) +
                              "\n");
      } catch (const std::exception& e) {
        std::cerr << "shadecheck: " << e.what() << "\n";
      }
    }
    return rc;
  }
  if (accuracy->parsed()) {
    if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", "2", 1);
    return guarded([&] { return bench_accuracy(acc); });
  }
  if (cases->parsed()) {
    if (list_paths.empty()) list_paths = {"cases"};
    return guarded([&] {
      const Suite suite = load_suite(list_paths);
      std::cout << (markdown ? effects_matrix_markdown(suite) : case_list(suite));
      return 0;
    });
  }
  return 2;
}
