// shadecheck run: every case on every target, each line as its run finishes, the journal, the
// baseline, the history (docs/ci.md).
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include <csignal>
#include <cstring>

#include "shadecheck/baseline.h"
#include "shadecheck/history.h"
#include "shadecheck/process.h"
#include "shadecheck/report.h"
#include "shadecheck/runner.h"
#include "shadecheck/safety.h"

namespace shadecheck::cli {

namespace {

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

struct HistoryArgs {
  std::string path = default_history_path();
  bool off = false;
  std::string label;
};

// Against a baseline: a failing run is rerun once (a changed outcome is a flake, printed, never
// hidden); prints the regressions and unexpected passes; returns the exit code.
int judge_against_baseline(const RunOptions& opt, const RunReport& report,
                           const std::map<std::string, std::string>& baseline, const std::vector<std::string>& flakes,
                           BaselineOutcome& b) {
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
    again.write_images = nullptr;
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

int run_command(RunOptions opt, const std::string& target, const std::string& api, int gl_threads,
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
  if (opt.backend == "browser" && api != "gl")
    throw InputError("--api", 0, "--backend browser always draws through WebGL 2 (GLSL ES 1.00 and 3.00): --api does not apply");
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
  std::cout << time_line(report, opt.out_dir.empty() ? std::string() : std::string("--images ") + image_policy_name(opt.images))
            << "\n";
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

// shadecheck run: its options, bound to the members, and what runs it
struct RunCommand {
  RunOptions opt;
  std::string target = "all", api = "gl";
  int gl_threads = 2;
  bool no_images = false, no_cache = false;
  std::string images = "failures";
  std::string shard = "1/1", baseline_file, flakes_file;
  HistoryArgs hist;

  CLI::App* add(CLI::App& app) {
    CLI::App* run = app.add_subcommand("run", "Run cases: reference against GL, per-pixel report and verdict");
    run->add_option("paths", opt.paths, "case files or folders (searched recursively for *.toml)")->default_str("cases");
    run->add_option("--filter", opt.filter, "glob over case names")->capture_default_str();
    run->add_option("--out", opt.out_dir, "output folder for results.json and images");
    run->add_option("--target", target, "framebuffer: rgba8, rgba32f or all")
        ->check(CLI::IsMember({"rgba8", "rgba32f", "all"}))
        ->capture_default_str();
    run->add_option("--backend", opt.backend,
                    "GL backend: osmesa, egl, or browser (WebGL 2 in headless Chromium: chromium-headless-shell)")
        ->check(CLI::IsMember({"osmesa", "egl", "browser"}))
        ->capture_default_str();
    run->add_option("--chromium", opt.backend_options.chromium,
                    "the browser for --backend browser (default: chromium-headless-shell on PATH)");
    run->add_option("--browser-gl", opt.backend_options.browser_gl,
                    "what --backend browser's WebGL draws with: swiftshader or egl (Mesa, through ANGLE)")
        ->check(CLI::IsMember({"swiftshader", "egl"}))
        ->capture_default_str();
    run->add_option("--api", api, "context: gl (desktop compatibility), gl-core (desktop 3.3+ core), gles2, gles3 (all but gl: EGL only)")
        ->check(CLI::IsMember({"gl", "gl-core", "gles2", "gles3"}))
        ->capture_default_str();
    run->add_option("--gl-threads", gl_threads, "LP_NUM_THREADS for llvmpipe, unless set in the environment")
        ->check(CLI::Range(0, 64))
        ->capture_default_str();
    run->add_option("--images", images,
                    "image files (expected, actual, error map) for: failures (the runs that did not pass, the mutants "
                    "that were not caught), all, or none")
        ->check(CLI::IsMember({"failures", "all", "none"}))
        ->capture_default_str();
    run->add_flag("--no-images", no_images, "write results.json only (--images none)");
    run->add_flag("--no-cache", no_cache,
                  "compute every expected image afresh, without the reference cache (kept beside the history, in "
                  "reference-cache/)");
    run->add_option("--case-timeout", opt.case_timeout,
                    "seconds one run of a case may take (its process is killed: verdict timeout); 0: no worker process, no limit")
        ->check(CLI::Range(0.0, 86400.0))
        ->capture_default_str();

    run->add_option("--baseline", baseline_file, "expected statuses (id,status lines): exit 1 on a regression or an unexpected pass");
    run->add_option("--flakes", flakes_file, "globs over run ids known to be flaky");
    run->add_option("--shard", shard, "K/N: run every Nth case, starting with the Kth (interleaved)")->capture_default_str();
    run->add_option("--history", hist.path, "the SQLite history the run is recorded in ($SHADECHECK_HISTORY)")
        ->capture_default_str();
    run->add_flag("--no-history", hist.off, "record nothing");
    run->add_option("--label", hist.label, "the run's label in the history (default $CI_COMMIT_SHA or $GITHUB_SHA)");
    return run;
  }

  int execute() {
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
    opt.images = no_images ? ImagePolicy::none : images == "all" ? ImagePolicy::all
                                               : images == "none" ? ImagePolicy::none : ImagePolicy::failures;
    if (opt.images != ImagePolicy::none) opt.write_images = write_case_images;
    // The reference cache lives beside the history (none where nothing is recorded)
    if (!no_cache && !hist.off) {
      const std::filesystem::path parent = std::filesystem::path(hist.path).parent_path();
      opt.reference_cache.dir = ((parent.empty() ? std::filesystem::path(".") : parent) / "reference-cache").string();
    }
    return guarded([&] { return run_command(opt, target, api, gl_threads, baseline_file, flakes_file, hist); });
  }
};

Command add_run(CLI::App& app) {
  auto c = std::make_shared<RunCommand>();
  CLI::App* sub = c->add(app);
  return {sub, [c] { return c->execute(); }};
}

}  // namespace shadecheck::cli
