#include "shadecheck/grade.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "shadecheck/case_file.h"
#include "shadecheck/errors.h"
#include "shadecheck/profile.h"

namespace shadecheck {

namespace fs = std::filesystem;

namespace {
int line_of(const toml::node* n) { return n ? static_cast<int>(n->source().begin.line) : 0; }
}  // namespace

Assignment load_assignment(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "no such assignment file");
  const auto size = fs::file_size(path, ec);
  if (ec || size > kMaxCaseFileBytes) throw InputError(path, 0, "cannot read the assignment file (or it is over 4 MiB)");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return load_assignment_text(text.str(), path);
}

Assignment load_assignment_text(const std::string& text, const std::string& path) {
  Assignment a;
  a.file = path;
  toml::table doc;
  try {
    doc = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, static_cast<int>(e.source().begin.line), "syntax error: " + std::string(e.description()));
  }
  // Every value of the right type, or an error with its line (never a default in its place)
  const auto str = [&](const toml::table& t, const char* key) -> std::optional<std::string> {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) throw InputError(path, line_of(n), fmt::format("'{}' must be a string", key));
    return n->value<std::string>();
  };
  const auto num = [&](const toml::table& t, const char* key) -> std::optional<double> {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_integer() && !n->is_floating_point())
      throw InputError(path, line_of(n), fmt::format("'{}' must be a number", key));
    const double v = *n->value<double>();
    if (!std::isfinite(v)) throw InputError(path, line_of(n), fmt::format("'{}' must be finite", key));
    return v;
  };
  const toml::table* t = doc["assignment"].as_table();
  if (!t) throw InputError(path, 1, "an assignment file needs an [assignment] table");
  for (const auto& [k, v] : *t) {
    static const char* known[] = {"title", "profile", "profile_file", "specular", "frequency", "cases_dir", "target",
                                  "timeout", "memory_mb", "precision"};
    const std::string_view key = k.str();
    if (std::none_of(std::begin(known), std::end(known), [&](const char* x) { return key == x; }))
      throw InputError(path, line_of(&v), fmt::format("unknown key '{}' in [assignment]", k.str()));
  }
  a.title = str(*t, "title").value_or(fs::path(path).stem().string());
  a.profile = str(*t, "profile").value_or("webgl-guide");
  // A user profile: loaded (and registered) from its file, relative to the assignment
  if (auto pf = str(*t, "profile_file")) {
    const std::string name = load_profile_file((fs::path(path).parent_path() / *pf).lexically_normal().string());
    if (!t->contains("profile")) a.profile = name;
  }
  if (!builtin_profile(a.profile)) throw InputError(path, line_of(t->get("profile")), "unknown profile '" + a.profile + "'");
  if (auto sp = str(*t, "specular")) {
    if (*sp != "phong" && *sp != "blinn") throw InputError(path, line_of(t->get("specular")), "'specular' is phong or blinn");
    a.specular = *sp == "phong" ? ref::SpecularModel::phong : ref::SpecularModel::blinn;
  }
  if (auto fr = str(*t, "frequency")) {
    if (*fr != "per-vertex" && *fr != "per-fragment")
      throw InputError(path, line_of(t->get("frequency")), "'frequency' is per-vertex or per-fragment");
    a.frequency = *fr == "per-vertex" ? ref::Frequency::per_vertex : ref::Frequency::per_fragment;
  }
  if (auto pr = str(*t, "precision")) {
    if (*pr != "as-declared" && *pr != "highp-required")
      throw InputError(path, line_of(t->get("precision")), "'precision' is as-declared or highp-required");
    a.highp_required = *pr == "highp-required";
  }
  if (auto tg = str(*t, "target")) {
    if (*tg != "rgba8" && *tg != "rgba32f") throw InputError(path, line_of(t->get("target")), "'target' is rgba8 or rgba32f");
    a.target = *tg == "rgba8" ? Target::rgba8 : Target::rgba32f;
  }
  a.timeout_seconds = num(*t, "timeout").value_or(5.0);
  a.memory_mb = num(*t, "memory_mb").value_or(2048.0);
  if (!(a.timeout_seconds > 0.0 && a.timeout_seconds <= 3600.0))
    throw InputError(path, line_of(t->get("timeout")), "'timeout' must lie in (0, 3600] seconds");
  if (!(a.memory_mb >= kMinChildMemoryMb && a.memory_mb <= 1048576.0))
    throw InputError(path, line_of(t->get("memory_mb")),
                     fmt::format("'memory_mb' must lie in [{:g}, 1048576] MiB: a child needs about {:g} MiB of address space "
                                 "for llvmpipe's context and code before any shader runs",
                                 kMinChildMemoryMb, kMinChildMemoryMb));
  a.cases_dir = (fs::path(path).parent_path() / str(*t, "cases_dir").value_or("cases")).lexically_normal().string();
  const toml::node* cn = doc.get("case");
  const toml::array* cases = cn ? cn->as_array() : nullptr;
  if (!cases || cases->empty() || !cases->is_array_of_tables())
    throw InputError(path, cn ? line_of(cn) : 1, "an assignment needs [[case]] tables with 'name' and 'points'");
  for (const toml::node& n : *cases) {
    const toml::table& c = *n.as_table();
    for (const auto& [k, v] : c)
      if (k.str() != "name" && k.str() != "points")
        throw InputError(path, line_of(&v), fmt::format("unknown key '{}' in [[case]] (known keys: name, points)", k.str()));
    AssignmentCase ac;
    ac.name = str(c, "name").value_or("");
    ac.points = num(c, "points").value_or(1.0);
    if (ac.name.empty()) throw InputError(path, line_of(&n), "a [[case]] needs a 'name' (a case of the library)");
    if (!(ac.points >= 0.0 && ac.points <= 1e6)) throw InputError(path, line_of(c.get("points")), "'points' must lie in [0, 1e6]");
    a.cases.push_back(ac);
  }
  return a;
}
}  // namespace shadecheck
