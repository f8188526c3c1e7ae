// shadecheck diff: what changed from one run to another: regressions, fixes, drift (docs/ci.md).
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
#include "shadecheck/history.h"

namespace shadecheck::cli {

// shadecheck diff: its options, bound to the members, and what runs it
struct DiffCommand {
  std::string diff_a, diff_b, diff_db = default_history_path();
  DiffOptions dopt;
  bool diff_all = false, fail_on_drift = false;
  std::string diff_json_file;

  CLI::App* add(CLI::App& app) {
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
    diff->add_option("--json", diff_json_file, "also write the diff as JSON (schema shadecheck.diff) to this file");

    return diff;
  }

  int execute() {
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
};

Command add_diff(CLI::App& app) {
  auto c = std::make_shared<DiffCommand>();
  CLI::App* sub = c->add(app);
  return {sub, [c] { return c->execute(); }};
}

}  // namespace shadecheck::cli
