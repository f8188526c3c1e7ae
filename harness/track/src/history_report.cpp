// How history looks: sparklines (SVG for report.html, block characters for the terminal) and a
// run's report.html.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <fmt/format.h>

#include "shadecheck/errors.h"
#include "shadecheck/history.h"
#include "shadecheck/report.h"

namespace fs = std::filesystem;

namespace shadecheck {

namespace {

// log10 of each point's max error, floored so that an exact run (error 0) has a place; NaN where
// the run was not compared.
std::vector<double> log_errors(const std::vector<TrendPoint>& t) {
  std::vector<double> v;
  for (const TrendPoint& p : t) {
    const double floor = p.m.unit == "LSB" ? 1e-2 : std::ldexp(1.0, -24);
    v.push_back(p.m.max_error ? std::log10(std::max(*p.m.max_error, floor)) : std::numeric_limits<double>::quiet_NaN());
  }
  return v;
}

std::pair<double, double> finite_range(const std::vector<double>& v) {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (double x : v)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  if (lo > hi) return {0.0, 1.0};
  if (hi - lo < 1e-9) return {lo - 0.5, hi + 0.5};
  return {lo, hi};
}

std::string metric(const std::optional<double>& v) { return v ? fmt::format("{:.3g}", *v) : std::string("-"); }

}  // namespace

std::string trend_svg(const std::vector<TrendPoint>& t, int width, int height) {
  const std::vector<double> v = log_errors(t);
  const std::pair<double, double> range = finite_range(v);  // named: lambdas below use them (clang 14)
  const double lo = range.first, hi = range.second;
  const double pad = 4.0;
  const auto x_at = [&](std::size_t i) {
    return t.size() < 2 ? width / 2.0 : pad + static_cast<double>(i) * (width - 2 * pad) / static_cast<double>(t.size() - 1);
  };
  const auto y_at = [&](double lv) {
    return std::isfinite(lv) ? height - pad - (lv - lo) / (hi - lo) * (height - 2 * pad) : height - pad;
  };
  std::string s = fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\">",
                              width, height, width, height);
  s += "<title>max error per run (log scale)</title><polyline fill=\"none\" stroke=\"#89a\" stroke-width=\"1\" points=\"";
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::isfinite(v[i])) s += fmt::format("{:.1f},{:.1f} ", x_at(i), y_at(v[i]));
  s += "\"/>";
  for (std::size_t i = 0; i < t.size(); ++i) {
    const TrendPoint& p = t[i];
    const bool ok = passing_status(p.m.status);
    const bool changed = i > 0 && t[i - 1].m.image_hash != p.m.image_hash;
    s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{}\" fill=\"{}\" stroke=\"{}\"><title>run {}{}: {}, max error {} "
                     "{}, band use {}{}</title></circle>",
                     x_at(i), y_at(v[i]), i + 1 == t.size() ? 3 : 2, std::isfinite(v[i]) ? (ok ? "#246" : "#c00") : "none",
                     ok ? "#246" : "#c00", p.run.run_id, p.run.label.empty() ? "" : " (" + html_escape(p.run.label) + ")",
                     html_escape(p.m.status), metric(p.m.max_error), html_escape(p.m.unit), metric(p.m.band_use),
                     changed ? ", pixels changed" : "");
  }
  return s + "</svg>";
}

std::string trend_blocks(const std::vector<TrendPoint>& t) {
  static const char* blocks[] = {"\u2581", "\u2582", "\u2583", "\u2584", "\u2585", "\u2586", "\u2587", "\u2588"};
  const std::vector<double> v = log_errors(t);
  const auto [lo, hi] = finite_range(v);
  std::string s;
  for (double x : v) {
    if (!std::isfinite(x)) {
      s += "\u00b7";
      continue;
    }
    const int k = std::clamp(static_cast<int>(std::floor((x - lo) / (hi - lo) * 8.0)), 0, 7);
    s += blocks[k];
  }
  return s;
}

void write_run_html(const RunReport& rep, const RunInfo& info,
                    const std::map<std::string, std::vector<TrendPoint>>& trends, const std::string& path) {
  const std::string title =
      info.run_id > 0 ? fmt::format("shadecheck run {}", info.run_id) : std::string("shadecheck run (not recorded)");
  std::string h = "<!doctype html><meta charset=\"utf-8\"><title>" + html_escape(title) + "</title>\n";
  h += "<style>body{font-family:sans-serif;margin:1em}table{border-collapse:collapse}td,th{padding:2px 8px;"
       "border-bottom:1px solid #ddd;text-align:left;vertical-align:middle}td.n{text-align:right;font-variant-numeric:"
       "tabular-nums}.pass,.undefined-only{color:#070}.warn{color:#a60}.bad{color:#a00;font-weight:bold}</style>\n";
  h += "<h1>" + html_escape(title) + (info.label.empty() ? "" : " (" + html_escape(info.label) + ")") + "</h1>\n";
  h += "<p>" + html_escape(summary_line(rep)) + "</p>\n";
  h += "<p>" + html_escape(fmt::format("{} ({}) | {} | {} | LP_NUM_THREADS={} | {}", rep.driver.backend,
                                       rep.driver.context, rep.driver.renderer, rep.driver.version,
                                       rep.lp_num_threads, rep.cpu)) +
       "</p>\n";
  if (!info.source.empty()) h += "<p>History: " + html_escape(info.source) + "</p>\n";
  for (const std::string& e : rep.input_errors) h += "<p class=\"bad\">" + html_escape(e) + "</p>\n";
  h += "<table><tr><th>run</th><th>verdict</th><th>max error</th><th>band use</th><th>seconds</th>"
       "<th>max error over the last runs</th><th>images</th></tr>\n";
  for (const CaseResult& r : rep.results) {
    const std::string v = verdict_name(r.verdict);
    const bool ok = passing_status(v);
    // A mutant's run should fail: its failing is the good outcome
    const std::string cls = r.mutant.empty() ? (ok ? v : "bad") : (ok ? "bad" : "pass");
    h += "<tr><td>" + html_escape(r.id) + "</td><td class=\"" + cls + "\" title=\"" + html_escape(r.reason) + "\">" +
         html_escape(v) + "</td>";
    if (r.has_compare)
      h += fmt::format("<td class=\"n\">{:.3g} {}</td><td class=\"n\">{}</td>", r.cmp.max_error, html_escape(r.cmp.unit),
                       std::isfinite(r.cmp.max_band_use) ? fmt::format("{:.3g}", r.cmp.max_band_use) : "-");
    else
      h += "<td></td><td></td>";
    h += fmt::format("<td class=\"n\">{:.3f}</td><td>", r.time.total());
    if (const auto t = trends.find(r.id); t != trends.end() && !t->second.empty())
      h += trend_svg(t->second, 160, 28) + fmt::format(" <small>{} run{}</small>", t->second.size(), t->second.size() == 1 ? "" : "s");
    h += "</td><td>";
    for (const std::string& f : r.images)
      if (fs::path(f).extension() == ".png")
        h += "<a href=\"" + html_escape(f) + "\">" + html_escape(fs::path(f).stem().string()) + "</a> ";
    h += "</td></tr>\n";
  }
  h += "</table>\n";
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << h;
  if (!out) throw EnvironmentError("cannot write " + path);
}

}  // namespace shadecheck
