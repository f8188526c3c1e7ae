// shadecheck: the command line.
//   shadecheck run [PATH...] [--filter GLOB] [--out DIR] [--target rgba8|rgba32f|all] [--backend osmesa|egl]
//   shadecheck cases [PATH...] [--markdown]
//   shadecheck grade --assignment FILE SUBMISSION... [--out DIR]
//   shadecheck run ... --shard K/N;  shadecheck merge --out FILE RESULTS...
//   shadecheck bench accuracy [--cases DIR] [--out DIR] [--backend osmesa|egl]
// Exit codes: 0 all good, 1 some case failed (or a mutant was not caught), 2 bad input or environment.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <cstdlib>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "shadecheck/baseline.h"
#include "shadecheck/bench_accuracy.h"
#include "shadecheck/errors.h"
#include "shadecheck/grade.h"
#include "shadecheck/report.h"

#include <nlohmann/json.hpp>
#include "shadecheck/runner.h"

namespace {

int run_command(shadecheck::RunOptions opt, const std::string& target, const std::string& api, int gl_threads,
                const std::string& baseline_file, const std::string& flakes_file) {
  using namespace shadecheck;
  std::map<std::string, std::string> baseline;
  std::vector<std::string> flakes;
  try {
    if (!baseline_file.empty()) baseline = load_baseline(baseline_file);
    if (!flakes_file.empty()) flakes = load_flakes(flakes_file);
  } catch (const InputError& e) {
    std::cerr << "shadecheck: " << e.what() << "\n";
    return 2;
  }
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
  RunReport report;
  try {
    report = run_suite(opt);
  } catch (const EnvironmentError& e) {
    std::cerr << "shadecheck: " << e.what() << "\n";
    return 2;
  }
  std::cout << fmt::format("shadecheck {} | {} ({}) | {} | {} | LP_NUM_THREADS={} | {}\n", SHADECHECK_VERSION,
                           report.driver.backend, report.driver.context, report.driver.renderer, report.driver.version,
                           report.lp_num_threads, report.cpu);
  for (const std::string& e : report.input_errors) std::cout << "ERROR  " << e << "\n";
  for (const CaseResult& r : report.results) std::cout << terminal_line(r) << "\n";
  for (const MutantSummary& m : report.mutants) {
    if (m.runs == 0) continue;
    std::cout << fmt::format("{:<15} {} ({}): failed {} of {} runs\n", m.caught() ? "MUTANT CAUGHT" : "MUTANT MISSED",
                             m.name, m.mistake, m.failed, m.runs);
  }
  std::cout << summary_line(report) << "\n";
  if (!opt.out_dir.empty()) {
    try {
      write_results_json(report, opt.out_dir + "/results.json");
      write_junit_xml(report, opt.out_dir + "/junit.xml");
      write_results_csv(report, opt.out_dir + "/results.csv");
      std::cout << "Results: " << opt.out_dir << "/results.json, junit.xml, results.csv\n";
    } catch (const std::exception& e) {
      std::cerr << "shadecheck: " << e.what() << "\n";
      return 2;
    }
  }
  if (baseline_file.empty() && flakes_file.empty()) return report.exit_code();
  // Against the baseline: a failing run is rerun once, and a changed outcome is a flake
  std::vector<std::string> rerun_passed;
  for (const CaseResult& r : report.results) {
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
    try {
      const RunReport rr = run_suite(again);
      for (const CaseResult& x : rr.results)
        if (x.id == r.id && (x.verdict == Verdict::pass || x.verdict == Verdict::warn)) rerun_passed.push_back(r.id);
    } catch (const EnvironmentError&) {
    }
  }
  const BaselineOutcome b = compare_to_baseline(report, baseline, flakes, rerun_passed);
  for (const std::string& f : b.flakes) std::cout << "FLAKE           " << f << "\n";
  for (const std::string& f : b.regressions) std::cout << "REGRESSION      " << f << "\n";
  for (const std::string& f : b.unexpected_passes) std::cout << "UNEXPECTED PASS " << f << " (update the baseline)\n";
  std::cout << fmt::format("Baseline: {} regression(s), {} unexpected pass(es), {} flake(s)\n", b.regressions.size(),
                           b.unexpected_passes.size(), b.flakes.size());
  if (!opt.out_dir.empty()) {
    try {
      write_failures_csv(report, opt.out_dir + "/failures.csv");
    } catch (const std::exception& e) {
      std::cerr << "shadecheck: " << e.what() << "\n";
      return 2;
    }
  }
  if (!report.input_errors.empty()) return 2;
  return b.ok() ? 0 : 1;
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
  grade->add_option("submissions", submissions, "a submission (folder, .js or .html) or a folder of them")->required();
  grade->add_option("--out", gopt.out_dir, "where results.json, report.html and gradebook.csv go")->capture_default_str();
  grade->add_option("--backend", gopt.backend, "GL backend: osmesa or egl")
      ->check(CLI::IsMember({"osmesa", "egl"}))
      ->capture_default_str();
  grade->add_flag("--no-images", grade_no_images, "no images in the reports");

  std::string shard = "1/1", baseline_file, flakes_file;
  run->add_option("--baseline", baseline_file, "expected statuses (id,status lines): exit 1 on a regression or an unexpected pass");
  run->add_option("--flakes", flakes_file, "globs over run ids known to be flaky");
  run->add_option("--shard", shard, "K/N: run every Nth case, starting with the Kth (interleaved)")->capture_default_str();
  std::vector<std::string> merge_inputs;
  std::string merge_out;
  CLI::App* merge = app.add_subcommand("merge", "Join the results.json of shard runs into one");
  merge->add_option("--out", merge_out, "the merged results.json")->required();
  merge->add_option("inputs", merge_inputs, "results.json files of the shards")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (merge->parsed()) {
    try {
      const nlohmann::json m = shadecheck::merge_results(merge_inputs);
      std::filesystem::create_directories(std::filesystem::path(merge_out).parent_path().empty()
                                              ? std::filesystem::path(".")
                                              : std::filesystem::path(merge_out).parent_path());
      std::ofstream out(merge_out);
      out << m.dump(2) << "\n";
      if (!out) throw shadecheck::EnvironmentError("cannot write " + merge_out);
      std::cout << fmt::format("Merged {} results from {} files into {}; exit code {}\n", m["results"].size(),
                               merge_inputs.size(), merge_out, m["exit_code"].get<int>());
      return m["exit_code"].get<int>();
    } catch (const shadecheck::InputError& e) {
      std::cerr << "shadecheck: " << e.what() << "\n";
      return 2;
    } catch (const shadecheck::EnvironmentError& e) {
      std::cerr << "shadecheck: " << e.what() << "\n";
      return 2;
    }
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
    return run_command(opt, target, api, gl_threads, baseline_file, flakes_file);
  }
  if (grade->parsed()) {
    using namespace shadecheck;
    if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", "2", 1);
    gopt.images = !grade_no_images;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const Assignment a = load_assignment(assignment_file);
      const std::vector<SubmissionGrade> grades = shadecheck::grade(a, submissions, gopt);
      for (const SubmissionGrade& g : grades) {
        std::cout << fmt::format("{:<32} {:>6g} / {:<6g} {}\n", g.name, g.score, g.max_score,
                                 g.status == "graded" ? fmt::format("({:.2f} s)", g.seconds) : g.status + ": " + g.message);
        for (const CaseGrade& c : g.cases) {
          std::cout << fmt::format("    {:<14} {:<40} {:>5g} / {:<5g} {}\n", c.verdict, c.name, c.points, c.max_points,
                                   c.points >= c.max_points ? c.attribution : c.reason);
          if (c.points < c.max_points && !c.mistake.empty()) std::cout << "                   looks like: " << c.mistake << "\n";
          if (c.points < c.max_points && !c.attribution.empty()) std::cout << "                   terms: " << c.attribution << "\n";
        }
      }
      std::cout << fmt::format("Graded {} submission(s) in {:.2f} s; gradebook: {}/gradebook.csv\n", grades.size(),
                               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), gopt.out_dir);
      return 0;
    } catch (const InputError& e) {
      std::cerr << "shadecheck: " << e.what() << "\n";
      return 2;
    } catch (const EnvironmentError& e) {
      std::cerr << "shadecheck: " << e.what() << "\n";
      return 2;
    }
  }
  if (accuracy->parsed()) {
    if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", "2", 1);
    return shadecheck::bench_accuracy(acc);
  }
  if (cases->parsed()) {
    if (list_paths.empty()) list_paths = {"cases"};
    try {
      const shadecheck::Suite suite = shadecheck::load_suite(list_paths);
      std::cout << (markdown ? shadecheck::effects_matrix_markdown(suite) : shadecheck::case_list(suite));
      return 0;
    } catch (const shadecheck::InputError& e) {
      std::cerr << "shadecheck: " << e.what() << "\n";
      return 2;
    }
  }
  return 2;
}
