#include "shadecheck/merge.h"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "shadecheck/errors.h"
#include "shadecheck/report.h"

namespace shadecheck {

nlohmann::json merge_results(const std::vector<std::string>& files) {
  nlohmann::json merged;
  nlohmann::json results = nlohmann::json::array(), errors = nlohmann::json::array(), shards = nlohmann::json::array();
  std::map<std::string, nlohmann::json> mutants;
  std::map<std::string, std::string> id_from;    // run id -> the file it came from
  std::map<int, std::string> shard_from;         // shard k -> the file
  int shard_count = 0;
  double wall = 0.0;
  for (const std::string& f : files) {
    const nlohmann::json j = read_results_file(f);
    // Every field read is checked first: a file is merged whole or refused with its name
    const auto bad = [&](const std::string& why) { throw InputError(f, 0, "cannot be merged: " + why); };
    if (!j.contains("producer") || !j["producer"].is_object()) bad("no 'producer' object");
    if (!j.contains("results") || !j["results"].is_array()) bad("no 'results' array");
    if (j.contains("input_errors") && !j["input_errors"].is_array()) bad("'input_errors' is not an array");
    if (j.contains("mutants") && !j["mutants"].is_array()) bad("'mutants' is not an array");
    if (j.contains("interrupted")) bad("the run was interrupted (" + j["interrupted"].dump() + "): run the shard again");
    if (merged.is_null()) {
      merged = j;
    } else if (j["producer"] != merged["producer"]) {
      throw InputError(f, 0, "produced by another backend or machine than " + files.front() + ": shards must match");
    }
    if (j.contains("selection") && j["selection"].is_object() && j["selection"].contains("shard")) {
      const nlohmann::json& sel = j["selection"];
      if (!sel["shard"].is_number_integer() || !sel.value("shards", nlohmann::json()).is_number_integer())
        bad("'selection' has no whole shard K/N");
      const int k = sel["shard"].get<int>(), n = sel["shards"].get<int>();
      if (shard_count != 0 && n != shard_count)
        bad(fmt::format("shard {}/{}, but {} is of {} shards", k, n, shard_from.begin()->second, shard_count));
      shard_count = n;
      if (const auto it = shard_from.find(k); it != shard_from.end())
        bad(fmt::format("shard {}/{} is also {}: the same shard twice", k, n, it->second));
      shard_from[k] = f;
    }
    std::size_t index = 0;
    for (const auto& r : j["results"]) {
      ++index;
      if (!r.is_object() || !r.contains("id") || !r["id"].is_string() || !r.contains("verdict") || !r["verdict"].is_string())
        bad(fmt::format("result {} has no id or verdict", index));
      const std::string id = r["id"].get<std::string>();
      if (const auto it = id_from.find(id); it != id_from.end())
        bad(fmt::format("run '{}' is also in {}: a shard merged twice?", id, it->second));
      id_from[id] = f;
      results.push_back(r);
    }
    for (const auto& e : j.value("input_errors", nlohmann::json::array())) {
      if (!e.is_string()) bad("an input error that is not text");
      // Every shard loads every file, so each reports the same bad files: once in the merge
      if (std::find(errors.begin(), errors.end(), e) == errors.end()) errors.push_back(e);
    }
    for (const auto& m : j.value("mutants", nlohmann::json::array())) {
      if (!m.is_object() || !m.contains("name") || !m["name"].is_string() || !m.value("runs", nlohmann::json()).is_number_integer() ||
          !m.value("failed_runs", nlohmann::json()).is_number_integer())
        bad("a mutant without name, runs and failed_runs");
      auto& t = mutants[m["name"].get<std::string>()];
      if (t.is_null()) {
        t = m;
        t["runs"] = 0;
        t["failed_runs"] = 0;
      }
      t["runs"] = t["runs"].get<int>() + m["runs"].get<int>();
      t["failed_runs"] = t["failed_runs"].get<int>() + m["failed_runs"].get<int>();
      t["caught"] = t["failed_runs"].get<int>() > 0;
    }
    const double w = j.contains("wall_seconds") && j["wall_seconds"].is_number() ? j["wall_seconds"].get<double>() : 0.0;
    wall = std::max(wall, w);
    shards.push_back({{"file", f}, {"wall_seconds", w}});
  }
  if (shard_count > 0)
    for (int k = 1; k <= shard_count; ++k)
      if (!shard_from.count(k))
        throw InputError(files.front(), 0, fmt::format("shard {}/{} is missing from the merge: give all {} shards", k, shard_count, shard_count));
  std::sort(results.begin(), results.end(), [](const nlohmann::json& a, const nlohmann::json& b) { return a["id"] < b["id"]; });
  // The exit code the unsharded run would give (RunReport::exit_code)
  int code = errors.empty() ? 0 : 2;
  for (const auto& r : results) {
    if (r.contains("write_error")) code = 2;
    if (r.contains("mutant")) continue;
    const std::string v = r["verdict"];
    if (v == "compile-error" || v == "interface-error" || v == "case-error") code = 2;
    if ((v == "fail" || v == "crash" || v == "timeout") && code == 0) code = 1;
  }
  nlohmann::json ms = nlohmann::json::array();
  for (auto& [name, m] : mutants) {
    if (m["runs"].get<int>() > 0 && !m["caught"].get<bool>() && code == 0) code = 1;
    ms.push_back(m);
  }
  merged["results"] = results;
  merged["input_errors"] = errors;
  merged["mutants"] = ms;
  merged["wall_seconds"] = wall;
  merged["exit_code"] = code;
  merged["merged_from"] = shards;
  merged.erase("selection");
  merged.erase("baseline");
  return merged;
}

}  // namespace shadecheck
