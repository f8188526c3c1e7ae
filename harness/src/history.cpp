#include "shadecheck/history.h"
#include "shadecheck/safety.h"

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

std::string utc_now_minus(double seconds) {
  using namespace std::chrono;
  const auto t = system_clock::now() - duration_cast<system_clock::duration>(duration<double>(seconds));
  const std::time_t tt = system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  const auto ms = duration_cast<milliseconds>(t.time_since_epoch()).count() % 1000;
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour,
                     tm.tm_min, tm.tm_sec, ms);
}

std::optional<double> finite(double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; }

bool failing_status(const std::string& s) {
  return s == "fail" || s == "crash" || s == "timeout" || s == "compile-error" || s == "interface-error" ||
         s == "case-error" || s == "missing";
}

void count_statuses(RunRecord& r) {
  r.info.passed = r.info.failed = r.info.other = 0;
  for (const CaseMetrics& m : r.results) {
    if (!m.mutant.empty()) continue;
    if (passing_status(m.status)) ++r.info.passed;
    else if (failing_status(m.status)) ++r.info.failed;
    else ++r.info.other;
  }
}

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

RunRecord record_of(const RunReport& rep, const std::string& label, const std::string& selection) {
  RunRecord r;
  RunInfo& i = r.info;
  i.selection = selection;
  i.started_utc = utc_now_minus(rep.wall_seconds);
  i.label = label;
  if (i.label.empty())
    for (const char* var : {"CI_COMMIT_SHA", "GITHUB_SHA"})
      if (const char* v = std::getenv(var); v && *v && i.label.empty()) i.label = v;
  i.shadecheck_version = SHADECHECK_VERSION;
  i.backend = rep.driver.backend;
  i.context = rep.driver.context;
  i.gl_renderer = rep.driver.renderer;
  i.gl_version = rep.driver.version;
  i.mesa_version = rep.driver.mesa_version;
  i.cpu = rep.cpu;
  i.lp_num_threads = rep.lp_num_threads;
  i.wall_seconds = rep.wall_seconds;
  i.exit_code = rep.exit_code();
  i.input_errors = rep.input_errors;
  for (const CaseResult& c : rep.results) {
    CaseMetrics m;
    m.id = c.id;
    m.case_name = c.case_name;
    m.target = target_name(c.target);
    m.mutant = c.mutant;
    m.status = verdict_name(c.verdict);
    m.reason = c.reason;
    m.seconds = c.time.total();
    m.image_hash = c.image_hash;
    m.case_hash = c.case_hash;
    m.shader_hash = c.shader_hash;
    if (c.has_compare) {
      m.unit = c.cmp.unit;
      m.max_error = finite(c.cmp.max_error);
      m.band_use = finite(c.cmp.max_band_use);
      m.mean_error = finite(c.cmp.mean_error);
      m.max_band_width = finite(c.cmp.max_band_width);
    }
    r.results.push_back(std::move(m));
  }
  count_statuses(r);
  return r;
}

RunRecord record_of_results_file(const std::string& path) {
  const nlohmann::json j = read_results_file(path);
  RunRecord r;
  try {
    RunInfo& i = r.info;
    i.source = path;
    i.shadecheck_version = j.value("shadecheck_version", "");
    const nlohmann::json p = j.value("producer", nlohmann::json::object());
    i.backend = p.value("backend", "");
    i.context = p.value("context", "");
    i.gl_renderer = p.value("gl_renderer", "");
    i.gl_version = p.value("gl_version", "");
    i.mesa_version = p.value("mesa_version", "");
    i.cpu = p.value("cpu", "");
    i.lp_num_threads = p.value("lp_num_threads", "");
    i.wall_seconds = j.value("wall_seconds", 0.0);
    i.exit_code = j.value("exit_code", 0);
    i.input_errors = j.value("input_errors", std::vector<std::string>{});
    const auto metric = [](const nlohmann::json& m, const char* k) -> std::optional<double> {
      if (!m.contains(k) || !m[k].is_number()) return std::nullopt;
      const double v = m[k].get<double>();
      return v >= 0.0 ? std::optional<double>(v) : std::nullopt;  // -1: not finite
    };
    std::map<std::string, bool> seen, flaky;
    if (j.contains("baseline"))
      for (const std::string& f : j["baseline"].value("flakes", std::vector<std::string>{}))
        flaky[f.substr(0, f.find(": "))] = true;
    std::size_t n = 0;
    for (const nlohmann::json& c : j.at("results")) {
      ++n;
      if (!c.contains("id") || !c.contains("verdict"))
        throw InputError(path, 0, fmt::format("result {} has no id or verdict", n));
      CaseMetrics m;
      m.id = c["id"].get<std::string>();
      if (seen[m.id]) throw InputError(path, 0, "run '" + m.id + "' appears twice (a shard merged twice?)");
      seen[m.id] = true;
      m.case_name = c.value("case", "");
      m.target = c.value("target", "");
      if (c.contains("mutant")) m.mutant = c["mutant"].value("name", "");
      if (!c["id"].is_string() || !c["verdict"].is_string())
        throw InputError(path, 0, fmt::format("result {}: id and verdict must be text", n));
      m.status = c["verdict"].get<std::string>();
      static const char* known[] = {"pass", "warn", "fail", "undefined-only", "not-applicable", "compile-error",
                                    "interface-error", "case-error", "crash", "timeout"};
      if (std::none_of(std::begin(known), std::end(known), [&](const char* k) { return m.status == k; }))
        throw InputError(path, 0, fmt::format("result {} ({}): unknown verdict '{}'", n, utf8_clean(c["id"].get<std::string>()),
                                              utf8_clean(m.status)));
      m.flake = flaky.count(m.id) > 0;
      m.reason = c.value("reason", "");
      m.image_hash = c.value("image_hash", "");
      m.case_hash = c.value("case_hash", "");
      m.shader_hash = c.value("shader_hash", "");
      if (c.contains("seconds") && c["seconds"].is_object())
        for (const auto& [k, v] : c["seconds"].items()) m.seconds += v.get<double>();
      if (c.contains("metrics")) {
        const nlohmann::json& mm = c["metrics"];
        m.unit = mm.value("unit", "");
        m.max_error = metric(mm, "max_error");
        m.band_use = metric(mm, "max_band_use");
        m.mean_error = metric(mm, "mean_error");
        m.max_band_width = metric(mm, "max_band_width");
      }
      r.results.push_back(std::move(m));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, std::string("malformed results file: ") + e.what());
  }
  count_statuses(r);
  return r;
}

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

const char* change_name(Change c) {
  switch (c) {
    case Change::regression: return "regression";
    case Change::missing: return "missing";
    case Change::fix: return "fix";
    case Change::drift: return "drift";
    case Change::changed: return "changed";
    case Change::added: return "added";
    case Change::unchanged: return "unchanged";
  }
  return "?";
}

std::size_t RunDiff::count(Change c) const {
  return static_cast<std::size_t>(std::count_if(lines.begin(), lines.end(), [&](const DiffLine& l) { return l.kind == c; }));
}

RunDiff diff_runs(const RunRecord& a, const RunRecord& b, const DiffOptions& opt) {
  std::map<std::string, const CaseMetrics*> in_a;
  for (const CaseMetrics& m : a.results) in_a[m.id] = &m;
  RunDiff d;
  const auto value = [](const std::optional<double>& v) { return v ? fmt::format("{:.3g}", *v) : std::string("-"); };
  std::map<std::string, bool> in_b;
  for (const CaseMetrics& nb : b.results) {
    in_b[nb.id] = true;
    DiffLine l{nb.id, Change::unchanged, ""};
    const auto it = in_a.find(nb.id);
    if (it == in_a.end()) {
      l.kind = Change::added;
      l.detail = "only in B: " + nb.status;
      d.lines.push_back(std::move(l));
      continue;
    }
    const CaseMetrics& na = *it->second;
    const bool pa = passing_status(na.status), pb = passing_status(nb.status);
    const bool mutant = !nb.mutant.empty();
    const std::string moved = na.status + " -> " + nb.status;
    const bool pixels_differ = na.image_hash != nb.image_hash;
    if (mutant && !pa && pb) {
      l.kind = Change::regression;
      l.detail = moved + ": the mutant is no longer caught here";
    } else if (mutant && pa && !pb) {
      l.kind = Change::fix;
      l.detail = moved + ": the mutant is caught here now";
    } else if (!mutant && pa && !pb) {
      l.kind = Change::regression;
      l.detail = moved + ": " + nb.reason;
    } else if (!mutant && !pa && pb) {
      l.kind = Change::fix;
      l.detail = moved + fmt::format(" (max error {} {})", value(nb.max_error), nb.unit);
    } else if (!mutant && pa && pb) {
      std::vector<std::string> parts;
      if (na.status != nb.status) parts.push_back(moved);
      const auto drift = [&](const char* what, const std::optional<double>& x, const std::optional<double>& y, double floor,
                             const std::string& unit) {
        if (!x || !y) return;
        const double r = std::max(*y, floor) / std::max(*x, floor);
        if (r > opt.factor || r * opt.factor < 1.0)
          parts.push_back(fmt::format("{} {:.3g} -> {:.3g}{} (x{:.3g}, {})", what, *x, *y, unit, r,
                                      r > 1.0 ? "worse" : "better"));
      };
      if (na.unit == nb.unit) {
        drift("max error", na.max_error, nb.max_error, nb.unit == "LSB" ? 0.01 : std::ldexp(1.0, -24), " " + nb.unit);
        drift("band use", na.band_use, nb.band_use, 0.01, "");
      }
      if (!parts.empty()) {
        l.kind = Change::drift;
        l.detail = fmt::format("{}: ", nb.status);
        for (std::size_t k = 0; k < parts.size(); ++k) l.detail += (k ? "; " : "") + parts[k];
      }
    } else if (na.status != nb.status) {
      l.kind = Change::changed;
      l.detail = moved;
    }
    if (l.kind == Change::unchanged && pixels_differ) {
      l.kind = Change::changed;
      l.detail = fmt::format("{}: pixels differ (hash {} -> {}), max error {} -> {} {}", nb.status, na.image_hash,
                             nb.image_hash, value(na.max_error), value(nb.max_error), nb.unit);
    }
    if (nb.flake && l.kind != Change::unchanged) l.detail += " (a flake in B: it passed on its rerun or is a known flake)";
    if (l.kind != Change::unchanged) {
      const bool case_changed = na.case_hash != nb.case_hash, shaders_changed = na.shader_hash != nb.shader_hash;
      if (case_changed || shaders_changed)
        l.detail += fmt::format(" [{}{}{} changed]", case_changed ? "the case file" : "", case_changed && shaders_changed ? " and " : "",
                                shaders_changed ? "the shaders" : "");
    }
    d.lines.push_back(std::move(l));
  }
  for (const CaseMetrics& na : a.results)
    if (!in_b.count(na.id)) d.lines.push_back({na.id, Change::missing, "in A (" + na.status + "), not run in B"});
  std::stable_sort(d.lines.begin(), d.lines.end(),
                   [](const DiffLine& x, const DiffLine& y) { return static_cast<int>(x.kind) < static_cast<int>(y.kind); });
  return d;
}

nlohmann::json diff_json(const RunRecord& a, const RunRecord& b, const DiffOptions& opt, const RunDiff& d) {
  const auto run = [](const RunInfo& r) {
    return nlohmann::json{{"source", r.source}, {"run_id", r.run_id}, {"started_utc", r.started_utc}, {"label", r.label},
                          {"backend", r.backend}, {"context", r.context}, {"gl_renderer", r.gl_renderer},
                          {"mesa_version", r.mesa_version}, {"passed", r.passed}, {"failed", r.failed}};
  };
  nlohmann::json counts = nlohmann::json::object(), lines = nlohmann::json::array();
  for (Change c : {Change::regression, Change::missing, Change::fix, Change::drift, Change::changed, Change::added,
                   Change::unchanged})
    counts[change_name(c)] = d.count(c);
  for (const DiffLine& l : d.lines) lines.push_back({{"id", l.id}, {"kind", change_name(l.kind)}, {"detail", l.detail}});
  return {{"schema", "shadecheck.diff"}, {"schema_version", 1}, {"a", run(a.info)}, {"b", run(b.info)},
          {"factor", opt.factor}, {"regressed", d.regressed()}, {"counts", counts}, {"lines", lines}};
}

}  // namespace shadecheck
