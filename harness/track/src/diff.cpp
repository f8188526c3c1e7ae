// Runs as records (from a run's report or a results file) and what changed between two of them.
#include "shadecheck/history.h"
#include "records.h"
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

#include "shadecheck/case_file.h"
#include "shadecheck/errors.h"
#include "shadecheck/report.h"

namespace fs = std::filesystem;

namespace shadecheck {

using detail::count_statuses;
using detail::utc_now_minus;

namespace {
std::optional<double> finite(double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; }
bool failing_status(const std::string& s) {
  return s == "fail" || s == "crash" || s == "timeout" || s == "compile-error" || s == "interface-error" ||
         s == "case-error" || s == "missing";
}
}  // namespace

void detail::count_statuses(RunRecord& r) {
  r.info.passed = r.info.failed = r.info.other = 0;
  for (const CaseMetrics& m : r.results) {
    if (!m.mutant.empty()) continue;
    if (passing_status(m.status)) ++r.info.passed;
    else if (failing_status(m.status)) ++r.info.failed;
    else ++r.info.other;
  }
}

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
