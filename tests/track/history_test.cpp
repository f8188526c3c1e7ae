// The history database and the diff of two runs, on real SQLite files and real processes.
#include "shadecheck/history.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <set>

#include "shadecheck/errors.h"
#include "shadecheck/report.h"
#include "test_util.h"

namespace {

using shadecheck::CaseMetrics;
using shadecheck::Change;
using shadecheck::History;
using shadecheck::RunRecord;
using shadecheck::testing::TempDir;

CaseMetrics metrics(const std::string& id, const std::string& status, std::optional<double> max_error,
                    std::optional<double> band_use, const std::string& hash, const std::string& unit = "abs") {
  CaseMetrics m;
  m.id = id;
  m.case_name = id.substr(0, std::min(id.find('['), id.find('@')));
  if (const auto at = id.find('@'); at != std::string::npos) m.mutant = id.substr(at + 1, id.find('[') - at - 1);
  m.target = unit == "LSB" ? "rgba8" : "rgba32f";
  m.status = status;
  m.unit = unit;
  m.max_error = max_error;
  m.band_use = band_use;
  m.image_hash = hash;
  m.case_hash = "c0ffee";
  m.seconds = 0.25;
  return m;
}

RunRecord run_of(std::vector<CaseMetrics> results, const std::string& label = "") {
  RunRecord r;
  r.info.label = label;
  r.info.backend = "osmesa";
  r.info.context = "test";
  r.results = std::move(results);
  return r;
}

void sql(const std::string& path, const char* text) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, text, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

TEST(History, RecordsAndReadsBackARun) {
  TempDir dir;
  const std::string path = dir.str() + "/sub/history.db";  // the folder is made
  History h(path);
  const std::int64_t one = h.record(run_of({metrics("a[rgba32f]", "pass", 1e-7, 0.1, "h1"),
                                            metrics("b[rgba32f]", "fail", 0.5, 40.0, "h2"),
                                            metrics("c[rgba32f]", "compile-error", std::nullopt, std::nullopt, "")},
                                           "first"));
  RunRecord second = run_of({metrics("a[rgba32f]", "pass", 2e-7, 0.2, "h3")}, "second");
  second.results[0].flake = true;
  second.info.input_errors = {"cases/x.toml:3: unknown key 'lihgt'"};
  const std::int64_t two = h.record(second);
  EXPECT_EQ(two, one + 1);
  EXPECT_EQ(h.resolve("latest"), two);
  EXPECT_EQ(h.resolve("latest~1"), one);
  EXPECT_EQ(h.resolve(std::to_string(one)), one);
  EXPECT_EQ(h.resolve("#" + std::to_string(two)), two);
  EXPECT_THROW((void)h.resolve("latest~2"), shadecheck::InputError);
  EXPECT_THROW((void)h.resolve("99"), shadecheck::InputError);
  EXPECT_THROW((void)h.resolve("latest~x"), shadecheck::InputError);
  EXPECT_EQ(h.resolve("first"), one);  // by label
  EXPECT_EQ(h.resolve("label:second"), two);
  EXPECT_THROW((void)h.resolve("third"), shadecheck::InputError);
  // The run before on the same driver skips runs on others
  RunRecord elsewhere = run_of({}, "egl");
  elsewhere.info.backend = "egl";
  const std::int64_t egl = h.record(elsewhere);
  RunRecord later = run_of({metrics("a[rgba32f]", "pass", 2e-7, 0.2, "h3")}, "later");
  const std::int64_t four = h.record(later);
  EXPECT_EQ(h.previous_like(four), two);
  EXPECT_THROW((void)h.previous_like(egl), shadecheck::InputError);
  RunRecord shard = run_of({}, "shard");  // the same driver, another selection
  shard.info.selection = "cases --shard 2/3";
  const std::int64_t five = h.record(shard);
  EXPECT_THROW((void)h.previous_like(five), shadecheck::InputError);
  EXPECT_EQ(h.load(five).info.selection, "cases --shard 2/3");
  EXPECT_THROW((void)h.previous_like(one), shadecheck::InputError);

  const RunRecord back = h.load(one);
  EXPECT_EQ(back.info.label, "first");
  EXPECT_EQ(back.info.passed, 1);
  EXPECT_EQ(back.info.failed, 2);
  ASSERT_EQ(back.results.size(), 3u);
  EXPECT_EQ(back.results[1].id, "b[rgba32f]");
  EXPECT_EQ(back.results[1].status, "fail");
  EXPECT_DOUBLE_EQ(*back.results[1].max_error, 0.5);
  EXPECT_DOUBLE_EQ(*back.results[1].band_use, 40.0);
  EXPECT_EQ(back.results[1].image_hash, "h2");
  EXPECT_FALSE(back.results[2].max_error.has_value());
  EXPECT_EQ(h.load(two).info.input_errors, second.info.input_errors);
  EXPECT_TRUE(h.load(two).results[0].flake);
  EXPECT_FALSE(back.results[0].flake);

  const auto runs = h.runs(10);
  ASSERT_EQ(runs.size(), 5u);
  EXPECT_EQ(runs[0].run_id, one);  // oldest first
  EXPECT_EQ(h.runs(1).at(0).run_id, five);
  const auto trend = h.trend("a[rgba32f]", 10);
  ASSERT_EQ(trend.size(), 3u);
  EXPECT_DOUBLE_EQ(*trend[0].m.max_error, 1e-7);
  EXPECT_EQ(trend[1].run.label, "second");
  EXPECT_EQ(h.ids_matching("a[rgba32f]"), std::vector<std::string>{"a[rgba32f]"});  // brackets are not a glob here
  EXPECT_EQ(h.ids_matching("*"), (std::vector<std::string>{"a[rgba32f]", "b[rgba32f]", "c[rgba32f]"}));
  EXPECT_EQ(h.ids_matching("b"), std::vector<std::string>{"b[rgba32f]"});  // by case name
  EXPECT_TRUE(h.ids_matching("z*").empty());
  h.record(run_of({metrics("a@mutants.m[rgba32f]", "fail", 0.3, 9.0, "hm")}));
  EXPECT_EQ(h.ids_matching("a"), std::vector<std::string>{"a[rgba32f]"});  // not its mutants'
  EXPECT_EQ(h.ids_matching("a@*"), std::vector<std::string>{"a@mutants.m[rgba32f]"});
  // Reopened by another connection, the same runs
  History again(path, false);
  EXPECT_EQ(again.runs(10).size(), 6u);
  // Pruned to the newest: the older runs and their rows go
  EXPECT_EQ(again.prune(3), 3);
  EXPECT_EQ(again.runs(10).size(), 3u);
  EXPECT_EQ(again.resolve("latest~2"), four);
  EXPECT_THROW((void)again.load(one), shadecheck::InputError);
  EXPECT_EQ(again.trend("b[rgba32f]", 10).size(), 0u);
  EXPECT_EQ(again.trend("a[rgba32f]", 10).size(), 1u);
  EXPECT_EQ(again.prune(3), 0);
  // Ids keep counting after a prune: a run id is never reused
  const std::int64_t latest = again.resolve("latest");
  EXPECT_GT(again.record(run_of({})), latest);
}

TEST(History, RefusesFilesThatAreNotItsOwn) {
  TempDir dir;
  EXPECT_THROW(History(dir.str() + "/none.db", false), shadecheck::InputError);
  const auto refused = [](const std::string& path, const std::string& why) {
    try {
      History h(path);
      ADD_FAILURE() << path << " opened";
    } catch (const shadecheck::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  const std::string junk = dir.write("junk.db", std::string(8192, 'j'));
  refused(junk, junk + ": not an SQLite database");
  const std::string other = dir.str() + "/other.db";
  sql(other, "CREATE TABLE t(x)");
  refused(other, "not a shadecheck history");
  const std::string newer = dir.str() + "/newer.db";
  { History h(newer); }
  sql(newer, "PRAGMA user_version = 99");
  refused(newer, "history schema 99");
  // An empty file (touch) is an empty database: made a history
  const std::string empty = dir.write("empty.db", "");
  History h(empty);
  EXPECT_TRUE(h.runs(5).empty());
}

// Four processes start together on a database that does not exist yet, each recording 25 runs of
// 40 results: every run and every row is there, each run's rows together.
TEST(History, ConcurrentWritersLoseNothing) {
  TempDir dir;
  const std::string path = dir.str() + "/shared.db";
  constexpr int kWriters = 4, kRuns = 25, kRows = 40;
  int go[2];
  ASSERT_EQ(pipe(go), 0);
  std::vector<pid_t> kids;
  for (int w = 0; w < kWriters; ++w) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      close(go[1]);
      char c;
      (void)!read(go[0], &c, 1);  // wait until all are forked
      int rc = 0;
      try {
        History h(path);
        for (int r = 0; r < kRuns; ++r) {
          std::vector<CaseMetrics> rows;
          for (int k = 0; k < kRows; ++k)
            rows.push_back(metrics("case" + std::to_string(k) + "[rgba32f]", "pass", 1e-7 * (w + 1), 0.1, "h"));
          h.record(run_of(std::move(rows), "w" + std::to_string(w) + "-" + std::to_string(r)));
        }
      } catch (const std::exception& e) {
        fprintf(stderr, "writer %d: %s\n", w, e.what());
        rc = 1;
      }
      _exit(rc);
    }
    kids.push_back(pid);
  }
  close(go[0]);
  close(go[1]);  // EOF: all start
  for (pid_t pid : kids) {
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "a writer failed";
  }
  const History h(path, false);
  const auto runs = h.runs(1000);
  ASSERT_EQ(runs.size(), static_cast<std::size_t>(kWriters * kRuns));
  std::set<std::string> labels;
  for (const auto& r : runs) {
    labels.insert(r.label);
    const RunRecord back = h.load(r.run_id);
    ASSERT_EQ(back.results.size(), static_cast<std::size_t>(kRows));
    // One writer's run: every row carries that writer's error
    const double e = *back.results.front().max_error;
    for (const CaseMetrics& m : back.results) EXPECT_DOUBLE_EQ(*m.max_error, e);
    EXPECT_DOUBLE_EQ(e, 1e-7 * (std::stoi(r.label.substr(1)) + 1));
  }
  EXPECT_EQ(labels.size(), static_cast<std::size_t>(kWriters * kRuns));
}

TEST(Diff, ClassifiesRegressionsFixesDriftAndChange) {
  const RunRecord a = run_of({
      metrics("broken[rgba32f]", "pass", 1e-7, 0.1, "h1"),
      metrics("mended[rgba32f]", "fail", 0.3, 9.0, "h2"),
      metrics("worse[rgba32f]", "pass", 1e-7, 0.05, "h3"),
      metrics("better[rgba32f]", "pass", 4e-6, 0.5, "h4"),
      metrics("nearer[rgba32f]", "pass", 1e-7, 0.1, "h5"),       // band use moves, error not
      metrics("warned[rgba32f]", "pass", 1e-7, 0.9, "h6"),
      metrics("wiggle[rgba32f]", "pass", 1e-7, 0.1, "h7"),       // pixels differ, within the factor
      metrics("exact[rgba32f]", "pass", 0.0, 0.0, "h8"),         // 0 -> below the floor: not drift
      metrics("same[rgba32f]", "pass", 1e-7, 0.1, "h9"),
      metrics("codes[rgba8]", "pass", 0.2, 0.0, "ha", "LSB"),    // LSB: 0.2 -> 0.5 is drift
      metrics("x@mutants.m[rgba32f]", "fail", 0.4, 50.0, "hb"),  // a mutant caught...
      metrics("gone[rgba32f]", "pass", 1e-7, 0.1, "hc"),
      metrics("still[rgba32f]", "fail", 0.3, 9.0, "hd"),
  });
  RunRecord b = run_of({
      metrics("broken[rgba32f]", "fail", 0.2, 30.0, "x1"),
      metrics("mended[rgba32f]", "pass", 1e-7, 0.1, "x2"),
      metrics("worse[rgba32f]", "pass", 5e-7, 0.06, "x3"),
      metrics("better[rgba32f]", "pass", 1e-6, 0.4, "x4"),
      metrics("nearer[rgba32f]", "pass", 1.2e-7, 0.7, "x5"),
      metrics("warned[rgba32f]", "warn", 1.1e-7, 1.05, "x6"),
      metrics("wiggle[rgba32f]", "pass", 1.5e-7, 0.12, "x7"),
      metrics("exact[rgba32f]", "pass", 5e-8, 0.01, "x8"),
      metrics("same[rgba32f]", "pass", 1e-7, 0.1, "h9"),
      metrics("codes[rgba8]", "pass", 0.5, 0.0, "xa", "LSB"),
      metrics("x@mutants.m[rgba32f]", "pass", 1e-7, 0.1, "xb"),  // ...escapes
      metrics("still[rgba32f]", "fail", 0.3, 9.0, "hd"),
      metrics("new[rgba32f]", "pass", 1e-7, 0.1, "xe"),
  });
  b.results[0].reason = "12 pixels outside the band";
  const shadecheck::RunDiff d = shadecheck::diff_runs(a, b, {});
  std::map<std::string, Change> kind;
  std::map<std::string, std::string> detail;
  for (const auto& l : d.lines) {
    kind[l.id] = l.kind;
    detail[l.id] = l.detail;
  }
  EXPECT_EQ(kind["broken[rgba32f]"], Change::regression);
  EXPECT_EQ(detail["broken[rgba32f]"], "pass -> fail: 12 pixels outside the band");
  EXPECT_EQ(kind["mended[rgba32f]"], Change::fix);
  EXPECT_EQ(kind["worse[rgba32f]"], Change::drift);
  EXPECT_EQ(detail["worse[rgba32f]"], "pass: max error 1e-07 -> 5e-07 abs (x5, worse)");
  EXPECT_EQ(kind["better[rgba32f]"], Change::drift);
  EXPECT_EQ(detail["better[rgba32f]"], "pass: max error 4e-06 -> 1e-06 abs (x0.25, better)");
  EXPECT_EQ(kind["nearer[rgba32f]"], Change::drift);
  EXPECT_EQ(detail["nearer[rgba32f]"], "pass: band use 0.1 -> 0.7 (x7, worse)");
  EXPECT_EQ(kind["warned[rgba32f]"], Change::drift);
  EXPECT_EQ(detail["warned[rgba32f]"], "warn: pass -> warn");
  EXPECT_EQ(kind["wiggle[rgba32f]"], Change::changed);
  EXPECT_EQ(kind["exact[rgba32f]"], Change::changed);  // 5e-8 is below 2^-24: the floor
  EXPECT_EQ(kind["same[rgba32f]"], Change::unchanged);
  EXPECT_EQ(kind["codes[rgba8]"], Change::drift);
  EXPECT_EQ(kind["x@mutants.m[rgba32f]"], Change::regression);
  EXPECT_EQ(detail["x@mutants.m[rgba32f]"], "fail -> pass: the mutant is no longer caught here");
  EXPECT_EQ(kind["gone[rgba32f]"], Change::missing);
  EXPECT_EQ(kind["still[rgba32f]"], Change::unchanged);
  EXPECT_EQ(kind["new[rgba32f]"], Change::added);
  EXPECT_TRUE(d.regressed());
  EXPECT_EQ(d.count(Change::drift), 5u);
  // Most serious first
  EXPECT_EQ(d.lines.front().kind, Change::regression);
  EXPECT_EQ(d.lines.back().kind, Change::unchanged);
  // A looser factor: the 5x drift stays, the rest is changed pixels
  const shadecheck::RunDiff loose = shadecheck::diff_runs(a, b, {10.0});
  for (const auto& l : loose.lines) {
    if (l.id == "worse[rgba32f]") {
      EXPECT_EQ(l.kind, Change::changed) << l.detail;
    }
  }
  EXPECT_EQ(loose.count(Change::drift), 1u);  // pass -> warn is drift at any factor
  // A run against itself: nothing
  const shadecheck::RunDiff self = shadecheck::diff_runs(b, b, {});
  EXPECT_FALSE(self.regressed());
  EXPECT_EQ(self.count(Change::unchanged), b.results.size());
}

// results.json (what `diff` reads where no history is kept) gives the record the run gave.
TEST(Diff, AResultsFileReadsAsTheRunItCameFrom) {
  TempDir dir;
  shadecheck::RunReport rep;
  rep.driver.backend = "osmesa";
  shadecheck::CaseResult c;
  c.id = "t.x[rgba32f]";
  c.case_name = "t.x";
  c.verdict = shadecheck::Verdict::warn;
  c.has_compare = true;
  c.cmp.unit = "abs";
  c.cmp.max_error = 3e-6;
  c.cmp.max_band_use = 1.2;
  c.image_hash = "0123456789abcdef";
  rep.results.push_back(c);
  c.id = "t.y[rgba32f]";
  c.verdict = shadecheck::Verdict::compile_error;
  c.has_compare = false;
  rep.results.push_back(c);
  const std::string path = dir.str() + "/results.json";
  shadecheck::write_results_json(rep, path);
  const RunRecord direct = shadecheck::record_of(rep, "l");
  const RunRecord file = shadecheck::record_of_results_file(path);
  ASSERT_EQ(file.results.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(file.results[i].id, direct.results[i].id);
    EXPECT_EQ(file.results[i].status, direct.results[i].status);
    EXPECT_EQ(file.results[i].max_error, direct.results[i].max_error);
    EXPECT_EQ(file.results[i].band_use, direct.results[i].band_use);
    EXPECT_EQ(file.results[i].image_hash, direct.results[i].image_hash);
  }
  EXPECT_EQ(shadecheck::diff_runs(direct, file, {}).count(Change::unchanged), 2u);
  EXPECT_THROW(shadecheck::record_of_results_file(dir.write("bad.json", "{\"schema\": \"shadecheck.results\", \"results\": [{}]}")),
               shadecheck::InputError);
  EXPECT_THROW(shadecheck::record_of_results_file(dir.write("nojson.json", "[")), shadecheck::InputError);
}

TEST(Trend, SparklinesFollowTheErrorAndMarkFailures) {
  std::vector<shadecheck::TrendPoint> t(3);
  t[0].m = metrics("a[rgba32f]", "pass", 1e-7, 0.1, "h");
  t[1].m = metrics("a[rgba32f]", "pass", 1e-5, 0.1, "h2");
  t[2].m = metrics("a[rgba32f]", "fail", 1e-3, 3.0, "h3");
  for (int i = 0; i < 3; ++i) t[static_cast<std::size_t>(i)].run.run_id = i + 1;
  EXPECT_EQ(shadecheck::trend_blocks(t), "\u2581\u2585\u2588");
  const std::string svg = shadecheck::trend_svg(t, 100, 20);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("fill=\"#c00\""), std::string::npos);  // the failing run
  EXPECT_NE(svg.find("run 2: pass, max error 1e-05 abs, band use 0.1, pixels changed"), std::string::npos) << svg;
  t[1].m.max_error.reset();
  EXPECT_EQ(shadecheck::trend_blocks(t), "\u2581\u00b7\u2588");
}

}  // namespace
