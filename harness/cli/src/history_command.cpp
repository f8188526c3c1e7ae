// shadecheck history: the runs recorded, or one case's trend over them (docs/ci.md).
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

// shadecheck history: its options, bound to the members, and what runs it
struct HistoryCommand {
  std::string history_case, history_db = default_history_path(), record_label;
  std::vector<std::string> record_files;
  int last = 20, keep = 0;

  CLI::App* add(CLI::App& app) {
    CLI::App* history = app.add_subcommand("history", "Runs recorded in the history, or one case's trend over them");
    history->add_option("case", history_case, "a run id (case[target]) or a glob over ids and case names");
    history->add_option("--history", history_db, "the SQLite history ($SHADECHECK_HISTORY)")->capture_default_str();
    history->add_option("--last", last, "how many runs")->check(CLI::Range(1, 1000000))->capture_default_str();
    history->add_option("--record", record_files, "record these results.json files (merged shards, say) as runs");
    history->add_option("--label", record_label, "the label of the runs --record records");
    history->add_option("--keep", keep, "delete all but the newest N runs (then compact the file)")
        ->check(CLI::Range(1, 100000000));

    return history;
  }

  int execute() {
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
};

Command add_history(CLI::App& app) {
  auto c = std::make_shared<HistoryCommand>();
  CLI::App* sub = c->add(app);
  return {sub, [c] { return c->execute(); }};
}

}  // namespace shadecheck::cli
