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
#include "shadecheck/reference/mistakes.h"
#include "shadecheck/sensitivity.h"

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
                                  "timeout", "memory_mb", "precision", "constants", "specular_gate",
                                  "runtime", "page", "lib", "frame", "page_timeout"};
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
  if (auto g = str(*t, "specular_gate")) {
    if (*g != "n.l" && *g != "none")
      throw InputError(path, line_of(t->get("specular_gate")),
                       "'specular_gate' is \"n.l\" (the lecture's: no highlight where l.n <= 0) or \"none\" (a renderer that does not test it)");
    a.specular_gated = *g == "n.l";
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
  if (const toml::node* cn = t->get("constants")) {
    const toml::table* ct = cn->as_table();
    if (!ct) throw InputError(path, line_of(cn), "'constants' must be a table: [assignment.constants]");
    const auto rgb = [&](const char* key) -> std::optional<ref::dvec3> {
      const toml::node* n = ct->get(key);
      if (!n) return std::nullopt;
      const toml::array* arr = n->as_array();
      ref::dvec3 v(0.0);
      if (!arr || arr->size() != 3)
        throw InputError(path, line_of(n), fmt::format("'{}' must be an array of 3 numbers (r, g, b)", key));
      for (std::size_t i = 0; i < 3; ++i) {
        const toml::node* e = arr->get(i);
        if (!e || (!e->is_integer() && !e->is_floating_point()))
          throw InputError(path, line_of(e ? e : n), fmt::format("'{}' must be an array of 3 numbers (r, g, b)", key));
        v[static_cast<int>(i)] = e->value<double>().value_or(0.0);
        if (!(std::isfinite(v[static_cast<int>(i)]) && v[static_cast<int>(i)] >= 0.0 && v[static_cast<int>(i)] <= 1e6))
          throw InputError(path, line_of(e), fmt::format("'{}' components must lie in [0, 1e6]", key));
      }
      return v;
    };
    for (const auto& [k, v] : *ct) {
      static const char* known[] = {"ks", "specular_light", "ambient_light", "shininess"};
      const std::string_view key = k.str();  // clang 14: a lambda cannot capture a structured binding
      if (std::none_of(std::begin(known), std::end(known), [&](const char* x) { return key == x; }))
        throw InputError(path, line_of(&v),
                         fmt::format("unknown key '{}' in [assignment.constants] (known: ks, specular_light, ambient_light, "
                                     "shininess)",
                                     k.str()));
    }
    a.constants.ks = rgb("ks");
    a.constants.specular_light = rgb("specular_light");
    a.constants.ambient_light = rgb("ambient_light");
    a.constants.shininess = num(*ct, "shininess");
    if (a.constants.shininess && !(*a.constants.shininess >= 0.0 && *a.constants.shininess <= 1e6))
      throw InputError(path, line_of(ct->get("shininess")), "'shininess' must lie in [0, 1e6]");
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
  if (auto rt = str(*t, "runtime")) {
    if (*rt != "gl" && *rt != "browser")
      throw InputError(path, line_of(t->get("runtime")),
                       "'runtime' is gl (the shaders, drawn by the harness) or browser (the whole page, in headless Chromium)");
    a.runtime = *rt;
  }
  a.page = str(*t, "page").value_or("");
  if (a.page.find('/') != std::string::npos || a.page == "." || a.page == "..")
    throw InputError(path, line_of(t->get("page")), "'page' is a file name (\"LightedCube.html\"), not a path");
  if (auto lib = str(*t, "lib")) {
    a.lib_dir = (fs::path(path).parent_path() / *lib).lexically_normal().string();
    std::error_code ec;
    if (!fs::is_directory(a.lib_dir, ec))
      throw InputError(path, line_of(t->get("lib")), fmt::format("'lib': {} is not a folder", a.lib_dir));
  }
  if (auto fr = num(*t, "frame")) {
    if (!(*fr >= 1.0 && *fr <= 1000.0 && *fr == std::floor(*fr)))
      throw InputError(path, line_of(t->get("frame")), "'frame' is a whole number in [1, 1000] (1: the first frame drawn)");
    a.frame = static_cast<int>(*fr);
  }
  a.page_timeout_seconds = num(*t, "page_timeout").value_or(30.0);
  if (!(a.page_timeout_seconds >= 1.0 && a.page_timeout_seconds <= 600.0))
    throw InputError(path, line_of(t->get("page_timeout")), "'page_timeout' must lie in [1, 600] seconds");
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

std::vector<CaseSpec> assignment_cases(const Assignment& a) {
  const Suite suite = load_suite({a.cases_dir});
  std::vector<CaseSpec> cases;
  const AssignmentConstants& k = a.constants;
  for (const AssignmentCase& ac : a.cases) {
    const auto it = std::find_if(suite.cases.begin(), suite.cases.end(), [&](const CaseSpec& c) { return c.name == ac.name; });
    if (it == suite.cases.end()) throw InputError(a.file, 0, "case '" + ac.name + "' is not in the library " + a.cases_dir);
    CaseSpec c = *it;
    c.profile = a.profile;  // the frame the shaders work in, for the bands and the mistakes
    ref::Scene& s = c.scene;
    if (a.specular) s.specular_model = *a.specular;
    if (a.frequency) s.frequency = *a.frequency;
    if (a.specular_gated) s.specular_gated = *a.specular_gated;
    // The shader's own values stand in the scene, and their uniforms are not asked for
    if (k.ks) s.material.ks = *k.ks;
    if (k.shininess) s.material.shininess = *k.shininess;
    if (k.specular_light)
      for (ref::Light& l : s.lights) l.specular = *k.specular_light;
    if (k.ambient_light) {
      s.global_ambient = *k.ambient_light;
      for (ref::Light& l : s.lights) l.ambient = ref::dvec3(0.0);
    }
    if (k.ks || k.specular_light) c.fixed_in_shader.insert(c.fixed_in_shader.end(), {"specular_light", "specular_product"});
    if (k.shininess) c.fixed_in_shader.emplace_back("shininess");
    if (k.ambient_light) c.fixed_in_shader.insert(c.fixed_in_shader.end(), {"ambient_light", "ambient_product"});
    cases.push_back(std::move(c));
  }
  return cases;
}

std::vector<std::string> assignment_warnings(const Assignment& a, const std::vector<CaseSpec>& cases) {
  std::vector<CaseSensitivity> rows;
  for (const CaseSpec& c : cases) rows.push_back(case_sensitivity(c, a.target));
  std::vector<std::string> out;
  for (ref::Mistake m : ref::all_mistakes()) {
    bool possible = false, detected = false;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      possible = possible || ref::mistake_possible(m, cases[i].scene);
      detected = detected || rows[i].detects(m);
    }
    if (possible && !detected)
      out.push_back(fmt::format("{}: no case of this assignment can tell a shader where {} ({}) from a correct one: add a "
                                "case that shows it (docs/case-matrix.md lists the cases that detect each mistake)",
                                a.file, ref::mistake_description(m), ref::mistake_name(m)));
  }
  return out;
}

}  // namespace shadecheck
