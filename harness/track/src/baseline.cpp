#include "shadecheck/baseline.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "shadecheck/case_file.h"
#include "shadecheck/errors.h"

namespace shadecheck {

namespace {
std::vector<std::pair<int, std::string>> lines_of(const std::string& path) {
  std::error_code ec;
  // A folder, a device or a fifo is no baseline (an empty read of one would silently expect "pass")
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, 0, "not a regular file");
  if (std::filesystem::file_size(path, ec) > (64u << 20)) throw InputError(path, 0, "a file over 64 MiB");
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot read the file");
  std::vector<std::pair<int, std::string>> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos) continue;
    const auto e = line.find_last_not_of(" \t\r");
    out.emplace_back(n, line.substr(b, e - b + 1));
  }
  return out;
}
bool passing(const std::string& status) { return status == "pass" || status == "warn" || status == "undefined-only"; }
}  // namespace

std::map<std::string, std::string> load_baseline(const std::string& path) {
  static const char* known[] = {"pass", "warn", "fail", "undefined-only", "not-applicable", "compile-error",
                                "interface-error", "case-error", "crash", "timeout"};
  std::map<std::string, std::string> out;
  for (const auto& [n, line] : lines_of(path)) {
    const auto comma = line.rfind(',');
    if (comma == std::string::npos) throw InputError(path, n, "expected 'id,status', not '" + line + "'");
    std::string status = line.substr(comma + 1);
    std::transform(status.begin(), status.end(), status.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (std::none_of(std::begin(known), std::end(known), [&](const char* k) { return status == k; }))
      throw InputError(path, n, "unknown status '" + status + "'");
    out[line.substr(0, comma)] = status;
  }
  return out;
}

std::vector<std::string> load_flakes(const std::string& path) {
  std::vector<std::string> out;
  for (const auto& [n, line] : lines_of(path)) out.push_back(line);
  return out;
}

BaselineOutcome compare_to_baseline(const RunReport& rep, const std::map<std::string, std::string>& baseline,
                                    const std::vector<std::string>& flakes, const std::vector<std::string>& rerun_passed) {
  BaselineOutcome o;
  std::map<std::string, bool> seen;
  for (const CaseResult& r : rep.results) {
    if (!r.mutant.empty()) continue;
    seen[r.id] = true;
    const std::string now = verdict_name(r.verdict);
    const auto it = baseline.find(r.id);
    const std::string expected = it == baseline.end() ? "pass" : it->second;
    const bool flaky = std::any_of(flakes.begin(), flakes.end(), [&](const std::string& p) { return glob_match(p, r.id); });
    const bool reran = std::find(rerun_passed.begin(), rerun_passed.end(), r.id) != rerun_passed.end();
    if (reran) {
      // A changed outcome: a flake, reported, and no regression
      o.flakes.push_back(r.id + ": " + now + ", then passed on the rerun");
      o.flake_ids.push_back(r.id);
      continue;
    }
    if (passing(now) == passing(expected) && (passing(now) || now == expected)) continue;
    if (passing(now)) {
      o.unexpected_passes.push_back(r.id + ": expected " + expected + ", now " + now);
    } else if (flaky) {
      o.flakes.push_back(r.id + ": " + now + " (a known flake)");
      o.flake_ids.push_back(r.id);
    } else {
      o.regressions.push_back(r.id + ": expected " + expected + ", now " + now);
    }
  }
  // A run the baseline expects that did not happen at all is missing
  for (const auto& [id, status] : baseline)
    if (!seen.count(id)) o.regressions.push_back(id + ": expected " + status + ", now missing");
  return o;
}

void write_failures_csv(const RunReport& rep, const std::string& path) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream out(path);
  out << "# shadecheck failures: usable as the next --baseline\n";
  for (const CaseResult& r : rep.results)
    if (r.mutant.empty() && !passing(verdict_name(r.verdict))) out << r.id << "," << verdict_name(r.verdict) << "\n";
  if (!out) throw EnvironmentError("cannot write " + path);
}

}  // namespace shadecheck
