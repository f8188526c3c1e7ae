#include "shadecheck/history.h"
#include "shadecheck/safety.h"
#include "records.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>
#include <sqlite3.h>

#include "shadecheck/case_file.h"
#include "shadecheck/errors.h"
#include "shadecheck/report.h"

namespace fs = std::filesystem;

namespace shadecheck {

using detail::count_statuses;
using detail::utc_now_minus;

std::string detail::utc_now_minus(double seconds) {
  using namespace std::chrono;
  const auto t = system_clock::now() - duration_cast<system_clock::duration>(duration<double>(seconds));
  const std::time_t tt = system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  const auto ms = duration_cast<milliseconds>(t.time_since_epoch()).count() % 1000;
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour,
                     tm.tm_min, tm.tm_sec, ms);
}

namespace {

constexpr int kHistorySchema = 1;
constexpr int kApplicationId = 0x53484443;  // "SHDC" in the database header: a shadecheck history

// Version 1. Runs and their per-case metrics; the run's pass/fail counts are kept with the run so
// that listing runs reads one table.
constexpr const char* kSchemaSql = R"sql(
CREATE TABLE runs(
  run_id INTEGER PRIMARY KEY AUTOINCREMENT,
  started_utc TEXT NOT NULL,
  label TEXT NOT NULL DEFAULT '',
  source TEXT NOT NULL DEFAULT '',
  shadecheck_version TEXT, backend TEXT, context TEXT, gl_renderer TEXT, gl_version TEXT,
  mesa_version TEXT, cpu TEXT, lp_num_threads TEXT,
  wall_seconds REAL, exit_code INTEGER,
  passed INTEGER NOT NULL, failed INTEGER NOT NULL, other INTEGER NOT NULL,
  selection TEXT NOT NULL DEFAULT '');
CREATE TABLE results(
  run_id INTEGER NOT NULL REFERENCES runs(run_id),
  id TEXT NOT NULL, case_name TEXT NOT NULL, target TEXT NOT NULL, mutant TEXT NOT NULL DEFAULT '',
  status TEXT NOT NULL, reason TEXT, seconds REAL, unit TEXT,
  max_error REAL, band_use REAL, mean_error REAL, max_band_width REAL,
  image_hash TEXT, case_hash TEXT, shader_hash TEXT, flake INTEGER NOT NULL DEFAULT 0,
  PRIMARY KEY(run_id, id));
CREATE INDEX results_by_id ON results(id, run_id);
CREATE TABLE input_errors(run_id INTEGER NOT NULL REFERENCES runs(run_id), message TEXT NOT NULL);
)sql";

[[noreturn]] void sql_fail(sqlite3* db, const std::string& path, const char* what) {
  if (sqlite3_errcode(db) == SQLITE_NOTADB) throw InputError(path, 0, "not an SQLite database, so not a shadecheck history");
  throw EnvironmentError(fmt::format("{}: {}: {}{}", path, what, sqlite3_errmsg(db),
                                     sqlite3_errcode(db) == SQLITE_BUSY
                                         ? " (another process held the history for longer than the 2 minutes a writer waits)"
                                         : ""));
}

class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& path, const char* sql) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) fail("cannot prepare a query");
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& bind(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Stmt& bind(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Stmt& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Stmt& bind(int i, const std::optional<double>& v) {
    if (v && std::isfinite(*v)) sqlite3_bind_double(s_, i, *v);
    else sqlite3_bind_null(s_, i);
    return *this;
  }
  // true: a row is there to read
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("query failed");
  }
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  std::string text(int c) const {
    const unsigned char* t = sqlite3_column_text(s_, c);
    return t ? std::string(reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(s_, c))) : "";
  }
  double real(int c) const { return sqlite3_column_double(s_, c); }
  std::int64_t integer(int c) const { return sqlite3_column_int64(s_, c); }
  std::optional<double> maybe(int c) const {
    if (sqlite3_column_type(s_, c) == SQLITE_NULL) return std::nullopt;
    return sqlite3_column_double(s_, c);
  }

 private:
  [[noreturn]] void fail(const char* what) const { sql_fail(db_, path_, what); }
  sqlite3* db_;
  const std::string& path_;
  sqlite3_stmt* s_ = nullptr;
};

void exec(sqlite3* db, const std::string& path, const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) == SQLITE_OK) return;
  sqlite3_free(err);
  sql_fail(db, path, sql);
}

// BEGIN IMMEDIATE takes the write lock at once (waiting on other writers for the busy timeout),
// so two runs never interleave; anything thrown rolls the transaction back.
class Transaction {
 public:
  Transaction(sqlite3* db, const std::string& path) : db_(db), path_(path) { exec(db, path, "BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit() {
    exec(db_, path_, "COMMIT");
    done_ = true;
  }

 private:
  sqlite3* db_;
  const std::string& path_;
  bool done_ = false;
};

constexpr const char* kRunColumns =
    "run_id, started_utc, label, source, shadecheck_version, backend, context, gl_renderer, gl_version, mesa_version, "
    "cpu, lp_num_threads, wall_seconds, exit_code, passed, failed, other, selection";

RunInfo run_info(const Stmt& s, int c0 = 0) {
  RunInfo i;
  i.run_id = s.integer(c0);
  i.started_utc = s.text(c0 + 1);
  i.label = s.text(c0 + 2);
  i.source = s.text(c0 + 3);
  i.shadecheck_version = s.text(c0 + 4);
  i.backend = s.text(c0 + 5);
  i.context = s.text(c0 + 6);
  i.gl_renderer = s.text(c0 + 7);
  i.gl_version = s.text(c0 + 8);
  i.mesa_version = s.text(c0 + 9);
  i.cpu = s.text(c0 + 10);
  i.lp_num_threads = s.text(c0 + 11);
  i.wall_seconds = s.real(c0 + 12);
  i.exit_code = static_cast<int>(s.integer(c0 + 13));
  i.passed = static_cast<int>(s.integer(c0 + 14));
  i.failed = static_cast<int>(s.integer(c0 + 15));
  i.other = static_cast<int>(s.integer(c0 + 16));
  i.selection = s.text(c0 + 17);
  return i;
}

constexpr const char* kResultColumns =
    "id, case_name, target, mutant, status, reason, seconds, unit, max_error, band_use, mean_error, max_band_width, "
    "image_hash, case_hash, shader_hash, flake";

CaseMetrics case_metrics(const Stmt& s, int c0 = 0) {
  CaseMetrics m;
  m.id = s.text(c0);
  m.case_name = s.text(c0 + 1);
  m.target = s.text(c0 + 2);
  m.mutant = s.text(c0 + 3);
  m.status = s.text(c0 + 4);
  m.reason = s.text(c0 + 5);
  m.seconds = s.real(c0 + 6);
  m.unit = s.text(c0 + 7);
  m.max_error = s.maybe(c0 + 8);
  m.band_use = s.maybe(c0 + 9);
  m.mean_error = s.maybe(c0 + 10);
  m.max_band_width = s.maybe(c0 + 11);
  m.image_hash = s.text(c0 + 12);
  m.case_hash = s.text(c0 + 13);
  m.shader_hash = s.text(c0 + 14);
  m.flake = s.integer(c0 + 15) != 0;
  return m;
}

}  // namespace

std::string default_history_path() {
  const char* env = std::getenv("SHADECHECK_HISTORY");
  return env && *env ? env : ".shadecheck/history.db";
}

bool passing_status(const std::string& s) { return s == "pass" || s == "warn" || s == "undefined-only"; }

History::History(const std::string& path, bool create) : path_(path) {
  if (!create && !fs::exists(path))
    throw InputError(path, 0, "no history here yet: `shadecheck run` records into it (see --history)");
  if (const fs::path dir = fs::path(path).parent_path(); !dir.empty()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw EnvironmentError(fmt::format("{}: cannot create the folder: {}", dir.string(), ec.message()));
  }
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw EnvironmentError(path + ": cannot open the history database: " + msg);
  }
  try {
    // Writers wait for each other rather than fail; one run's insert takes milliseconds.
    sqlite3_busy_timeout(db_, 120000);
    Transaction t(db_, path_);
    std::int64_t app = 0, version = 0, tables = 0;
    {
      Stmt s(db_, path_, "PRAGMA application_id");
      if (s.step()) app = s.integer(0);
    }
    {
      Stmt s(db_, path_, "PRAGMA user_version");
      if (s.step()) version = s.integer(0);
    }
    {
      Stmt s(db_, path_, "SELECT count(*) FROM sqlite_schema");
      if (s.step()) tables = s.integer(0);
    }
    if (app == 0 && tables == 0) {
      exec(db_, path_, kSchemaSql);
      exec(db_, path_, fmt::format("PRAGMA application_id = {}; PRAGMA user_version = {}", kApplicationId, kHistorySchema).c_str());
    } else if (app != kApplicationId) {
      throw InputError(path, 0, "an SQLite database, but not a shadecheck history");
    } else if (version > kHistorySchema) {
      throw InputError(path, 0, fmt::format("written by a newer shadecheck (history schema {}; this one reads {})", version,
                                            kHistorySchema));
    }
    t.commit();
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

History::~History() { sqlite3_close(db_); }

std::int64_t History::record(const RunRecord& run) {
  RunRecord counted = run;
  count_statuses(counted);
  const RunInfo& i = counted.info;
  Transaction t(db_, path_);
  {
    Stmt s(db_, path_,
           "INSERT INTO runs(started_utc, label, source, shadecheck_version, backend, context, gl_renderer, gl_version, "
           "mesa_version, cpu, lp_num_threads, wall_seconds, exit_code, passed, failed, other, selection) "
           "VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    s.bind(1, i.started_utc.empty() ? utc_now_minus(i.wall_seconds) : i.started_utc)
        .bind(2, i.label)
        .bind(3, i.source)
        .bind(4, i.shadecheck_version)
        .bind(5, i.backend)
        .bind(6, i.context)
        .bind(7, i.gl_renderer)
        .bind(8, i.gl_version)
        .bind(9, i.mesa_version)
        .bind(10, i.cpu)
        .bind(11, i.lp_num_threads)
        .bind(12, i.wall_seconds)
        .bind(13, i.exit_code)
        .bind(14, i.passed)
        .bind(15, i.failed)
        .bind(16, i.other)
        .bind(17, i.selection);
    s.step();
  }
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  {
    Stmt s(db_, path_,
           "INSERT INTO results(run_id, id, case_name, target, mutant, status, reason, seconds, unit, max_error, band_use, "
           "mean_error, max_band_width, image_hash, case_hash, shader_hash, flake) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    for (const CaseMetrics& m : counted.results) {
      s.bind(1, id)
          .bind(2, m.id)
          .bind(3, m.case_name)
          .bind(4, m.target)
          .bind(5, m.mutant)
          .bind(6, m.status)
          .bind(7, m.reason)
          .bind(8, m.seconds)
          .bind(9, m.unit)
          .bind(10, m.max_error)
          .bind(11, m.band_use)
          .bind(12, m.mean_error)
          .bind(13, m.max_band_width)
          .bind(14, m.image_hash)
          .bind(15, m.case_hash)
          .bind(16, m.shader_hash)
          .bind(17, m.flake ? 1 : 0);
      s.step();
      s.reset();
    }
  }
  {
    Stmt s(db_, path_, "INSERT INTO input_errors(run_id, message) VALUES(?, ?)");
    for (const std::string& e : i.input_errors) {
      s.bind(1, id).bind(2, e);
      s.step();
      s.reset();
    }
  }
  t.commit();
  return id;
}

std::vector<RunInfo> History::runs(int last) const {
  const std::string sql =
      fmt::format("SELECT {} FROM runs ORDER BY run_id DESC LIMIT ?", kRunColumns);
  Stmt s(db_, path_, sql.c_str());
  s.bind(1, last);
  std::vector<RunInfo> out;
  while (s.step()) {
    out.push_back(run_info(s));
    out.back().source = fmt::format("{}#{}", path_, out.back().run_id);
  }
  std::reverse(out.begin(), out.end());
  return out;
}

std::int64_t History::resolve(const std::string& ref) const {
  std::int64_t back = -1;
  if (ref == "latest") {
    back = 0;
  } else if (ref.rfind("latest~", 0) == 0) {
    const std::string k = ref.substr(7);
    if (!k.empty() && std::all_of(k.begin(), k.end(), [](unsigned char c) { return std::isdigit(c); }))
      back = std::stoll(k);
  }
  if (back >= 0) {
    Stmt s(db_, path_, "SELECT run_id FROM runs ORDER BY run_id DESC LIMIT 1 OFFSET ?");
    s.bind(1, back);
    if (s.step()) return s.integer(0);
    throw InputError(path_, 0, back == 0 ? "the history holds no runs yet"
                                         : fmt::format("'{}': the history holds fewer than {} runs", ref, back + 1));
  }
  const std::string digits = !ref.empty() && ref[0] == '#' ? ref.substr(1) : ref;
  if (digits.empty() || digits.size() > 18 ||
      !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); })) {
    // A label: its newest run
    const std::string label = ref.rfind("label:", 0) == 0 ? ref.substr(6) : ref;
    Stmt s(db_, path_, "SELECT run_id FROM runs WHERE label = ? ORDER BY run_id DESC LIMIT 1");
    s.bind(1, label);
    if (s.step()) return s.integer(0);
    throw InputError(path_, 0, "no run labelled '" + label + "' (a run is a run id, latest, latest~K or a label)");
  }
  Stmt s(db_, path_, "SELECT run_id FROM runs WHERE run_id = ?");
  s.bind(1, static_cast<std::int64_t>(std::stoll(digits)));
  if (s.step()) return s.integer(0);
  throw InputError(path_, 0, "no run " + digits + " in the history (`shadecheck history` lists them)");
}

RunRecord History::load(std::int64_t run_id) const {
  RunRecord r;
  {
    const std::string sql = fmt::format("SELECT {} FROM runs WHERE run_id = ?", kRunColumns);
    Stmt s(db_, path_, sql.c_str());
    s.bind(1, run_id);
    if (!s.step()) throw InputError(path_, 0, fmt::format("no run {} in the history", run_id));
    r.info = run_info(s);
    r.info.source = fmt::format("{}#{}", path_, run_id);
  }
  {
    const std::string sql = fmt::format("SELECT {} FROM results WHERE run_id = ? ORDER BY rowid", kResultColumns);
    Stmt s(db_, path_, sql.c_str());
    s.bind(1, run_id);
    while (s.step()) r.results.push_back(case_metrics(s));
  }
  {
    Stmt s(db_, path_, "SELECT message FROM input_errors WHERE run_id = ? ORDER BY rowid");
    s.bind(1, run_id);
    while (s.step()) r.info.input_errors.push_back(s.text(0));
  }
  return r;
}

std::vector<std::string> History::ids_matching(const std::string& pattern) const {
  Stmt s(db_, path_, "SELECT DISTINCT id, case_name, mutant FROM results ORDER BY id");
  std::vector<std::string> out;
  while (s.step()) {
    const std::string id = s.text(0), name = s.text(1);
    const bool mutant = !s.text(2).empty();  // a case's name brings its own runs, not its mutants'
    if (id == pattern || glob_match(pattern, id) || (!mutant && glob_match(pattern, name))) out.push_back(id);
  }
  return out;
}

std::vector<TrendPoint> History::trend(const std::string& id, int last) const {
  const std::string sql = fmt::format(
      "SELECT {}, {} FROM results JOIN runs USING(run_id) WHERE id = ? ORDER BY run_id DESC LIMIT ?", kResultColumns,
      kRunColumns);
  Stmt s(db_, path_, sql.c_str());
  s.bind(1, id).bind(2, last);
  std::vector<TrendPoint> out;
  while (s.step()) {
    TrendPoint p;
    p.m = case_metrics(s);
    p.run = run_info(s, 16);
    p.run.source = fmt::format("{}#{}", path_, p.run.run_id);
    out.push_back(std::move(p));
  }
  std::reverse(out.begin(), out.end());
  return out;
}

int History::prune(int keep) {
  int deleted = 0;
  {
    Transaction t(db_, path_);
    Stmt s(db_, path_, "SELECT count(*) FROM runs WHERE run_id NOT IN (SELECT run_id FROM runs ORDER BY run_id DESC LIMIT ?)");
    s.bind(1, keep);
    if (s.step()) deleted = static_cast<int>(s.integer(0));
    for (const char* sql : {"DELETE FROM results WHERE run_id NOT IN (SELECT run_id FROM runs ORDER BY run_id DESC LIMIT ?)",
                            "DELETE FROM input_errors WHERE run_id NOT IN (SELECT run_id FROM runs ORDER BY run_id DESC LIMIT ?)",
                            "DELETE FROM runs WHERE run_id NOT IN (SELECT run_id FROM runs ORDER BY run_id DESC LIMIT ?)"}) {
      Stmt d(db_, path_, sql);
      d.bind(1, keep);
      d.step();
    }
    t.commit();
  }
  if (deleted > 0) exec(db_, path_, "VACUUM");
  return deleted;
}

RunRecord load_run(const std::string& ref, const std::string& history_path) {
  const std::string ext = fs::path(ref).extension().string();
  if (fs::is_regular_file(ref) && (ext == ".json" || ext == ".jsonl")) return record_of_results_file(ref);
  if (fs::is_directory(ref)) {
    // A run that completed has results.json; one that was killed, only its journal
    for (const char* name : {"results.json", "results.jsonl"})
      if (const fs::path inside = fs::path(ref) / name; fs::is_regular_file(inside)) return record_of_results_file(inside.string());
    throw InputError(ref, 0, "a folder without a results.json or results.jsonl (a run's --out folder has one)");
  }
  if (!fs::exists(history_path))
    throw InputError(ref, 0, "neither a results.json file (or a folder with one) nor a run of a history (there is none at " +
                                 history_path + ")");
  const History h(history_path, false);
  return h.load(h.resolve(ref));
}

std::int64_t History::previous_like(std::int64_t run_id) const {
  Stmt s(db_, path_,
         "SELECT p.run_id FROM runs p JOIN runs r ON r.run_id = ? WHERE p.run_id < r.run_id AND p.backend = r.backend "
         "AND p.context = r.context AND p.gl_renderer = r.gl_renderer AND p.selection = r.selection "
         "ORDER BY p.run_id DESC LIMIT 1");
  s.bind(1, run_id);
  if (s.step()) return s.integer(0);
  throw InputError(path_, 0,
                   fmt::format("no run before run {} on the same backend, context and renderer with the same selection",
                               run_id));
}

}  // namespace shadecheck
