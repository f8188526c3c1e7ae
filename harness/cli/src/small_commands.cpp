// The smaller subcommands: shadecheck cases (the library and its effect sets), bench accuracy
// (what accuracy costs), merge (shard results joined).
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
#include "shadecheck/bench_accuracy.h"
#include "shadecheck/case_file.h"
#include "shadecheck/merge.h"
#include "shadecheck/process.h"
#include "shadecheck/report.h"
#include "shadecheck/sensitivity.h"

namespace shadecheck::cli {

// shadecheck cases: its options, bound to the members, and what runs it
struct CasesCommand {
  std::vector<std::string> list_paths;
  bool markdown = false;
  bool sensitivity = false;
  std::string target = "rgba32f";

  CLI::App* add(CLI::App& app) {
    CLI::App* cases = app.add_subcommand("cases", "List cases and mutants with their effect sets");
    cases->add_option("paths", list_paths, "case files or folders")->default_str("cases");
    cases->add_flag("--markdown", markdown, "print the cases x effects matrix as a Markdown table");
    cases->add_flag("--sensitivity", sensitivity,
                    "print the cases x mistakes matrix (Markdown): which catalogued mistakes each case's band tells "
                    "from the correct shader, and the claims it does not bear out (exit 1)");
    cases->add_option("--target", target, "--sensitivity: the target judged on")
        ->check(CLI::IsMember({"rgba32f", "rgba8"}))
        ->capture_default_str();

    return cases;
  }

  int execute() {
    if (list_paths.empty()) list_paths = {"cases"};
    return guarded([&] {
      const Suite suite = load_suite(list_paths);
      if (sensitivity) {
        const std::vector<CaseSensitivity> rows =
            suite_sensitivity(suite, target == "rgba8" ? Target::rgba8 : Target::rgba32f);
        std::cout << sensitivity_markdown(rows);
        int rc = 0;
        for (std::size_t k = 0; k < rows.size(); ++k)
          for (const std::string& why : unshown_claims(suite.cases[k], rows[k])) {
            std::cerr << "shadecheck: " << suite.cases[k].file << ": " << why << "\n";
            rc = 1;
          }
        return rc;
      }
      std::cout << (markdown ? effects_matrix_markdown(suite) : case_list(suite));
      return 0;
    });
  }
};

Command add_cases(CLI::App& app) {
  auto c = std::make_shared<CasesCommand>();
  CLI::App* sub = c->add(app);
  return {sub, [c] { return c->execute(); }};
}

Command add_bench(CLI::App& app) {
  auto acc_state = std::make_shared<AccuracyOptions>();
  AccuracyOptions& acc = *acc_state;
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

  return {accuracy, [acc_state] {
    if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", "2", 1);
    return guarded([&] { return bench_accuracy(*acc_state); });
  }};
}

// shadecheck merge: its options, bound to the members, and what runs it
struct MergeCommand {
  std::vector<std::string> merge_inputs;
  std::string merge_out;

  CLI::App* add(CLI::App& app) {
    CLI::App* merge = app.add_subcommand("merge", "Join the results.json of shard runs into one");
    merge->add_option("--out", merge_out, "the merged results.json")->required();
    merge->add_option("inputs", merge_inputs, "results.json files of the shards")->required();

    return merge;
  }

  int execute() {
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
};

Command add_merge(CLI::App& app) {
  auto c = std::make_shared<MergeCommand>();
  CLI::App* sub = c->add(app);
  return {sub, [c] { return c->execute(); }};
}

}  // namespace shadecheck::cli
