#include "shadecheck/case_file.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <sys/resource.h>
#include <unistd.h>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>
#include <tiny_obj_loader.h>
#include <toml++/toml.h>

#include "shadecheck/golden.h"
#include "shadecheck/profile.h"
#include "shadecheck/reference/mesh.h"
#include "case_reader.h"
#include "shadecheck/safety.h"

namespace shadecheck {

namespace fs = std::filesystem;
using ref::dvec3;
using ref::dvec4;

std::string fnv1a64_hex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

bool glob_match(const std::string& p, const std::string& t) {
  // '*' any run, '?' one character
  std::size_t pi = 0, ti = 0, star = std::string::npos, mark = 0;
  while (ti < t.size()) {
    if (pi < p.size() && (p[pi] == '?' || p[pi] == t[ti])) { ++pi; ++ti; }
    else if (pi < p.size() && p[pi] == '*') { star = pi++; mark = ti; }
    else if (star != std::string::npos) { pi = star + 1; ti = ++mark; }
    else return false;
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

std::size_t memory_budget_bytes() {
  if (const char* mb = std::getenv("SHADECHECK_MEMORY_MB"); mb && *mb) {
    char* end = nullptr;
    const double v = std::strtod(mb, &end);
    if (end && *end == '\0' && v > 0.0 && v < 1e9) return static_cast<std::size_t>(v * 1024.0 * 1024.0);
  }
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  double budget = pages > 0 && page > 0 ? 0.5 * double(pages) * double(page) : 4.0 * 1024 * 1024 * 1024;
  rlimit rl{};
  if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) budget = std::min(budget, 0.5 * double(rl.rlim_cur));
  return static_cast<std::size_t>(budget);
}

std::string memory_problem(int width, int height) {
  const double need = double(kReferenceBytesPerPixel) * double(width) * double(height);
  const double budget = double(memory_budget_bytes());
  if (need <= budget) return {};
  return fmt::format("[image] {} x {} needs about {:.1f} GB for the reference and the comparison ({} bytes a pixel), over "
                     "the memory budget of {:.1f} GB (half of this machine's memory or address-space limit; "
                     "SHADECHECK_MEMORY_MB sets it)",
                     width, height, need / 1e9, kReferenceBytesPerPixel, budget / 1e9);
}

Tolerance default_tolerance(Target t) {
  Tolerance tol;
  tol.fail = t == Target::rgba8 ? 1.0 : 1e-5;
  return tol;
}

namespace {

using namespace detail;  // the Reader and the readers of a scene's parts (case_reader.h)

void load_case(const Reader& r, const toml::table& doc, const std::string& text, Suite& suite) {
  r.only(doc, "the case file", {"case", "shader", "image", "mesh", "transform", "camera", "material", "lighting",
                                "light", "tolerance"});
  CaseSpec c;
  c.file = r.file();
  c.file_hash = fnv1a64_hex(text);
  const toml::table& head = *r.table(doc, "case", true, "");
  r.only(head, "[case]", {"name", "description", "targets", "band_ratio_limit", "band_ratio_why", "detects", "blind_to", "blind_why"});
  c.name = r.req_string(head, "name", "[case]");
  if (const std::string why = name_problem(c.name); !why.empty()) r.fail(head.get("name"), "bad case 'name': " + why);
  c.description = r.opt_string(head, "description").value_or("");
  if (const auto limit = r.opt_number(head, "band_ratio_limit")) {
    if (!(*limit >= 1.0 && *limit <= 1e6))
      r.fail(head.get("band_ratio_limit"), "'band_ratio_limit' must be a number in [1, 1e6]");
    c.band_ratio_limit = *limit;
    c.band_ratio_why = r.opt_string(head, "band_ratio_why").value_or("");
    if (c.band_ratio_why.empty())
      r.fail(head.get("band_ratio_limit"), "'band_ratio_limit' needs 'band_ratio_why': why the band may be that much wider");
  } else if (head.get("band_ratio_why")) {
    r.fail(head.get("band_ratio_why"), "'band_ratio_why' without 'band_ratio_limit'");
  }
  // The catalogued mistakes the case is meant to expose: checked against the computed
  // sensitivity matrix by the tests (sensitivity.h)
  // The catalogued mistakes the case is meant to expose, and those its effects would imply but
  // it cannot show (with why): checked against the computed sensitivity matrix (sensitivity.h)
  const auto mistakes = [&](const char* key, std::vector<ref::Mistake>& out) {
    const toml::node* n = head.get(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || a->empty())
      r.fail(n, fmt::format("'{}' must be a non-empty array of mistake names (shadecheck cases --sensitivity lists them)", key));
    const std::vector<ref::Mistake> all = ref::all_mistakes();
    for (const toml::node& e : *a) {
      const auto s = e.value_exact<std::string>();
      const auto it = std::find_if(all.begin(), all.end(), [&](ref::Mistake m) { return s && *s == ref::mistake_name(m); });
      if (it == all.end()) {
        std::string names;
        for (ref::Mistake m : all) names += std::string(names.empty() ? "" : ", ") + ref::mistake_name(m);
        r.fail(&e, fmt::format("'{}' entries are names of the mistake catalogue: {}", key, names));
      }
      out.push_back(*it);
    }
  };
  mistakes("detects", c.detects);
  mistakes("blind_to", c.blind_to);
  c.blind_why = r.opt_string(head, "blind_why").value_or("");
  if (!c.blind_to.empty() && c.blind_why.empty())
    r.fail(head.get("blind_to"), "'blind_to' needs 'blind_why': why the case cannot show those mistakes");
  if (c.blind_to.empty() && head.get("blind_why")) r.fail(head.get("blind_why"), "'blind_why' without 'blind_to'");
  c.targets = {Target::rgba32f, Target::rgba8};
  if (const toml::node* n = head.get("targets")) {
    const toml::array* a = n->as_array();
    if (!a || a->empty()) r.fail(n, "'targets' must be a non-empty array of \"rgba32f\" and \"rgba8\"");
    c.targets.clear();
    for (const toml::node& e : *a) {
      auto s = e.value_exact<std::string>();
      Target t = Target::rgba32f;
      if (s && *s == "rgba32f") t = Target::rgba32f;
      else if (s && *s == "rgba8") t = Target::rgba8;
      else r.fail(&e, "'targets' entries must be \"rgba32f\" or \"rgba8\"");
      if (std::find(c.targets.begin(), c.targets.end(), t) != c.targets.end())
        r.fail(&e, fmt::format("'targets' names \"{}\" twice", *s));
      c.targets.push_back(t);
    }
  }

  // No [shader]: the golden GLSL (profile native), specialised for the case's effects
  c.profile = "native";
  c.vertex = golden_vertex();
  c.fragment = golden_fragment();
  if (const toml::table* sh = r.table(doc, "shader", false, "")) {
    r.only(*sh, "[shader]", {"profile", "vertex", "fragment", "precision"});
    c.precision = r.choice(*sh, "precision", {"highp", "mediump"}, "highp") == "mediump" ? ref::Precision::mediump
                                                                                         : ref::Precision::highp;
    // [shader] with only a precision: still the golden shaders
    if (sh->contains("vertex") || sh->contains("fragment") || sh->contains("profile"))
      c.profile = r.req_string(*sh, "profile", "[shader]");
    if (!builtin_profile(c.profile)) {
      std::string known;
      for (const auto& n : builtin_profile_names()) known += (known.empty() ? "" : ", ") + n;
      r.fail(sh->get("profile"), fmt::format("unknown profile '{}' (known: {})", c.profile, known));
    }
    if (sh->contains("vertex") || sh->contains("fragment") || sh->contains("profile")) {
      c.vertex = r.shader(*sh, "vertex", "[shader]", golden_vertex());
      c.fragment = r.shader(*sh, "fragment", "[shader]", golden_fragment());
    }
  }

  ref::Scene& s = c.scene;
  if (const toml::table* img = r.table(doc, "image", false, "")) {
    r.only(*img, "[image]", {"width", "height", "clear"});
    s.width = r.integer(*img, "width", 256, 1, 8192);
    s.height = r.integer(*img, "height", 256, 1, 8192);
    if (const toml::node* n = img->get("clear")) {
      auto v = r.numbers(*n, "'clear'", 4, 4);
      s.clear_color = dvec4(v[0], v[1], v[2], v[3]);
    }
  }
  if (const std::string why = memory_problem(s.width, s.height); !why.empty())
    r.fail(doc.get("image"), why);
  s.mesh = read_mesh(r, *r.table(doc, "mesh", true, ""));
  if (const toml::table* t = r.table(doc, "transform", false, "")) s.model = read_model(r, *t);
  s.camera = read_camera(r, *r.table(doc, "camera", true, ""), static_cast<double>(s.width) / s.height);

  const toml::table& mat = *r.table(doc, "material", true, "");
  r.only(mat, "[material]", {"base", "ka", "kd", "ks", "shininess", "alpha"});
  s.material.base_from_vertex = r.choice(mat, "base", {"vertex", "material"}, "material") == "vertex";
  if (s.material.base_from_vertex && s.mesh.colors.empty())
    r.fail(mat.get("base"), "base = \"vertex\" needs a colour on the mesh ([mesh] color = [r, g, b])");
  if (s.material.base_from_vertex && (mat.get("ka") || mat.get("kd")))
    r.fail(mat.get("ka") ? mat.get("ka") : mat.get("kd"), "with base = \"vertex\" the mesh colour is k_a and k_d; drop 'ka' and 'kd'");
  s.material.ka = r.color(mat, "ka", dvec3(0.0), 1.0);
  s.material.kd = r.color(mat, "kd", dvec3(0.0), 1.0);
  s.material.ks = r.color(mat, "ks", dvec3(0.0), 1.0);
  s.material.shininess = r.number(mat, "shininess", 1.0);
  if (s.material.shininess < 0.0) r.fail(mat.get("shininess"), "'shininess' must be >= 0");
  s.material.alpha = r.number(mat, "alpha", 1.0);

  const toml::table* lit = r.table(doc, "lighting", false, "");
  if (lit) {
    r.only(*lit, "[lighting]", {"frequency", "specular", "specular_gate", "two_sided", "global_ambient", "attenuation", "cull"});
    s.frequency = r.choice(*lit, "frequency", {"per-vertex", "per-fragment"}, "per-vertex") == "per-vertex"
                      ? ref::Frequency::per_vertex : ref::Frequency::per_fragment;
    s.specular_model = r.choice(*lit, "specular", {"phong", "blinn"}, "phong") == "phong" ? ref::SpecularModel::phong
                                                                                          : ref::SpecularModel::blinn;
    // The lecture's gate (no highlight where l.n <= 0), or a renderer's ungated form, declared
    s.specular_gated = r.choice(*lit, "specular_gate", {"n.l", "none"}, "n.l") == "n.l";
    s.two_sided = r.boolean(*lit, "two_sided", false);
    const std::string cull = r.choice(*lit, "cull", {"none", "back", "front"}, "none");
    s.cull = cull == "none" ? ref::CullMode::none : cull == "back" ? ref::CullMode::back : ref::CullMode::front;
    s.global_ambient = r.color(*lit, "global_ambient", dvec3(0.0), HUGE_VAL);
    if (auto att = r.opt_vec3(*lit, "attenuation")) {
      if (att->x < 0.0 || att->y < 0.0 || att->z < 0.0)
        r.fail(lit->get("attenuation"), "'attenuation' coefficients (a, b, c) must be >= 0");
      if (att->x == 0.0 && att->y == 0.0 && att->z == 0.0)
        r.fail(lit->get("attenuation"), "'attenuation' a = b = c = 0 makes 1/(a + b d + c d^2) infinite at every distance");
      s.attenuation = {true, att->x, att->y, att->z};
    }
  }
  if (const toml::node* n = doc.get("light")) {
    const toml::array* a = n->as_array();
    if (!a || !a->is_array_of_tables()) r.fail(n, "lights are given as [[light]] tables");
    for (const toml::node& e : *a) s.lights.push_back(read_light(r, *e.as_table()));
  }
  const toml::table* tol = r.table(doc, "tolerance", false, "");
  if (tol) r.only(*tol, "[tolerance]", {"rgba32f", "rgba8"});
  c.tolerance_rgba32f = read_tolerance(r, tol, Target::rgba32f);
  c.tolerance_rgba8 = read_tolerance(r, tol, Target::rgba8);

  for (const CaseSpec& other : suite.cases)
    if (other.name == c.name)
      r.fail(head.get("name"), fmt::format("case name '{}' is also used by {}", c.name, other.file));
  suite.cases.push_back(std::move(c));
}

void load_mutant(const Reader& r, const toml::table& doc, const std::string& text, Suite& suite) {
  r.only(doc, "the mutant file", {"mutant"});
  const toml::table& t = *r.table(doc, "mutant", true, "");
  r.only(t, "[mutant]", {"name", "mistake", "profile", "vertex", "fragment", "cases", "edit"});
  MutantSpec m;
  m.file = r.file();
  m.file_hash = fnv1a64_hex(text);
  m.name = r.req_string(t, "name", "[mutant]");
  if (const std::string why = name_problem(m.name); !why.empty()) r.fail(t.get("name"), "bad mutant 'name': " + why);
  m.mistake = r.req_string(t, "mistake", "[mutant]");
  m.profile = r.opt_string(t, "profile").value_or("native");
  if (!builtin_profile(m.profile)) r.fail(t.get("profile"), fmt::format("unknown profile '{}'", m.profile));
  // Shaders default to the golden ones; [[mutant.edit]] tables then change their text
  m.vertex = t.get("vertex") ? r.shader(t, "vertex", "[mutant]", golden_vertex()) : golden_vertex();
  m.fragment = t.get("fragment") ? r.shader(t, "fragment", "[mutant]", golden_fragment()) : golden_fragment();
  if (const toml::node* e = t.get("edit")) {
    const toml::array* a = e->as_array();
    if (!a || !a->is_array_of_tables()) r.fail(e, "edits are given as [[mutant.edit]] tables with 'find' and 'replace'");
    for (const toml::node& en : *a) {
      const toml::table& et = *en.as_table();
      r.only(et, "[[mutant.edit]]", {"find", "replace"});
      const std::string find = r.req_string(et, "find", "[[mutant.edit]]");
      const std::string repl = r.req_string(et, "replace", "[[mutant.edit]]");
      if (find.empty()) r.fail(et.get("find"), "'find' must not be empty");
      std::size_t hits = 0;
      for (ShaderFile* f : {&m.vertex, &m.fragment}) {
        for (std::size_t at = f->text.find(find); at != std::string::npos; at = f->text.find(find, at + repl.size())) {
          f->text.replace(at, find.size(), repl);
          ++hits;
        }
      }
      if (hits == 0)
        r.fail(et.get("find"), fmt::format("'find' text \"{}\" appears in neither {} nor {}", find, m.vertex.path,
                                           m.fragment.path));
    }
    m.vertex.path = m.file + " (" + m.vertex.path + ", edited)";
    m.fragment.path = m.file + " (" + m.fragment.path + ", edited)";
  }
  const toml::node* n = t.get("cases");
  if (!n || !n->is_array() || n->as_array()->empty())
    r.fail_line(n ? static_cast<int>(n->source().begin.line) : Reader::line_of(t),
                "[mutant] needs 'cases', a non-empty array of case-name patterns such as [\"seed.*\"]");
  for (const toml::node& e : *n->as_array()) {
    auto s = e.value_exact<std::string>();
    if (!s) r.fail(&e, "'cases' entries must be strings");
    m.case_patterns.push_back(*s);
  }
  suite.mutants.push_back(std::move(m));
}

}  // namespace

void load_file(const std::string& path, Suite& suite) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw InputError(path, 0, ec && ec != std::errc::no_such_file_or_directory ? "cannot read the case file: " + ec.message()
                                                                               : "no such case file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw InputError(path, 0, "cannot read the case file: " + ec.message());
  if (size > kMaxCaseFileBytes)
    throw InputError(path, 0, fmt::format("a case file of {} bytes: at most {} are read", size, kMaxCaseFileBytes));
  load_text(read_text(path), path, suite);
}

void load_text(const std::string& text, const std::string& path, Suite& suite) {
  toml::table doc;
  try {
    doc = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, static_cast<int>(e.source().begin.line), "syntax error: " + std::string(e.description()));
  }
  const Reader r(path);
  if (doc.contains("mutant")) load_mutant(r, doc, text, suite);
  else if (doc.contains("case")) load_case(r, doc, text, suite);
  else throw InputError(path, 1, "neither a case (a [case] table) nor a mutant (a [mutant] table)");
}

std::vector<std::string> list_case_files(const std::vector<std::string>& paths, std::vector<std::string>* errors) {
  std::vector<std::string> out;
  const auto problem = [&](const std::string& path, const std::string& why) {
    const InputError e(path, 0, why);
    if (!errors) throw e;
    errors->push_back(e.what());
  };
  for (const std::string& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> files;
      // A looping link or an unreadable folder is named and passed over; the rest is read
      fs::recursive_directory_iterator it(p, fs::directory_options::none, ec), end;
      if (ec) problem(p, "cannot read the folder: " + ec.message());
      for (; !ec && it != end; it.increment(ec)) {
        if (it->path().extension() != ".toml") continue;
        std::error_code fe;
        const bool regular = fs::is_regular_file(it->path(), fe);
        if (fe) problem(it->path().string(), "cannot read the case file: " + fe.message());
        else if (regular) files.push_back(it->path().string());
      }
      if (ec) problem(p, "cannot read the folder to its end: " + ec.message());
      std::sort(files.begin(), files.end());
      out.insert(out.end(), files.begin(), files.end());
    } else if (fs::is_regular_file(p, ec)) {
      out.push_back(p);
    } else {
      problem(p, "no such case file or folder");
    }
  }
  return out;
}

Suite load_suite(const std::vector<std::string>& paths) {
  Suite suite;
  for (const std::string& f : list_case_files(paths)) load_file(f, suite);
  return suite;
}

}  // namespace shadecheck
