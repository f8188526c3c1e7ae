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

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Reads typed values out of a parsed TOML document, naming file and line in every error.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const toml::node* node, const std::string& msg) const {
    throw InputError(file_, node ? static_cast<int>(node->source().begin.line) : 0, msg);
  }
  [[noreturn]] void fail_line(int line, const std::string& msg) const { throw InputError(file_, line, msg); }

  // Rejects keys not in `allowed` (catches typos such as 'lihgt').
  void only(const toml::table& t, const std::string& where, std::initializer_list<const char*> allowed) const {
    for (const auto& [k, v] : t) {
      const std::string_view key = k.str();  // (a structured binding cannot be captured before C++20 in clang 14)
      const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; });
      if (!known) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(&v, fmt::format("unknown key '{}' in {} (known keys: {})", k.str(), where, list));
      }
    }
  }

  const toml::table* table(const toml::table& t, const char* key, bool required, const std::string& where) const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail_line(line_of(t), fmt::format("missing table [{}]{}", key, where.empty() ? "" : " in " + where));
      return nullptr;
    }
    if (!n->is_table()) fail(n, fmt::format("'{}' must be a table", key));
    return n->as_table();
  }

  double number(const toml::node& n, const std::string& what) const {
    double v;
    if (auto i = n.value_exact<std::int64_t>()) v = static_cast<double>(*i);
    else if (auto d = n.value_exact<double>()) v = *d;
    else fail(&n, fmt::format("{} must be a number", what));
    if (!std::isfinite(v)) fail(&n, fmt::format("{} is {}: parameters must be finite", what, v));
    return v;
  }

  std::optional<double> opt_number(const toml::table& t, const char* key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    return number(*n, fmt::format("'{}'", key));
  }
  double number(const toml::table& t, const char* key, double fallback) const {
    return opt_number(t, key).value_or(fallback);
  }
  double req_number(const toml::table& t, const char* key, const std::string& where) const {
    auto v = opt_number(t, key);
    if (!v) fail_line(line_of(t), fmt::format("missing number '{}' in {}", key, where));
    return *v;
  }

  std::vector<double> numbers(const toml::node& n, const std::string& what, std::size_t min, std::size_t max) const {
    const toml::array* a = n.as_array();
    if (!a) fail(&n, fmt::format("{} must be an array of numbers", what));
    if (a->size() < min || a->size() > max)
      fail(&n, min == max ? fmt::format("{} must have {} numbers, not {}", what, min, a->size())
                          : fmt::format("{} must have {} to {} numbers, not {}", what, min, max, a->size()));
    std::vector<double> out;
    for (const toml::node& e : *a) out.push_back(number(e, what));
    return out;
  }

  std::optional<dvec3> opt_vec3(const toml::table& t, const char* key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    auto v = numbers(*n, fmt::format("'{}'", key), 3, 3);
    return dvec3(v[0], v[1], v[2]);
  }
  dvec3 vec3(const toml::table& t, const char* key, dvec3 fallback) const { return opt_vec3(t, key).value_or(fallback); }
  dvec3 req_vec3(const toml::table& t, const char* key, const std::string& where) const {
    auto v = opt_vec3(t, key);
    if (!v) fail_line(line_of(t), fmt::format("missing '{}' (3 numbers) in {}", key, where));
    return *v;
  }

  // A colour or reflection coefficient: each channel in [lo, hi].
  dvec3 color(const toml::table& t, const char* key, dvec3 fallback, double hi) const {
    auto v = opt_vec3(t, key);
    if (!v) return fallback;
    for (int c = 0; c < 3; ++c)
      if ((*v)[c] < 0.0 || (*v)[c] > hi)
        fail(t.get(key), hi == 1.0 ? fmt::format("'{}' channels must lie in [0, 1]", key)
                                   : fmt::format("'{}' channels must be >= 0", key));
    return *v;
  }

  std::optional<std::string> opt_string(const toml::table& t, const char* key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    auto s = n->value_exact<std::string>();
    if (!s) fail(n, fmt::format("'{}' must be a string", key));
    return *s;
  }
  std::string req_string(const toml::table& t, const char* key, const std::string& where) const {
    auto s = opt_string(t, key);
    if (!s) fail_line(line_of(t), fmt::format("missing string '{}' in {}", key, where));
    return *s;
  }
  std::string choice(const toml::table& t, const char* key, std::initializer_list<const char*> options,
                     const char* fallback) const {
    auto s = opt_string(t, key);
    if (!s) return fallback;
    for (const char* o : options)
      if (*s == o) return *s;
    std::string list;
    for (const char* o : options) list += (list.empty() ? "" : ", ") + std::string(o);
    fail(t.get(key), fmt::format("'{}' must be one of {}, not '{}'", key, list, *s));
  }
  bool boolean(const toml::table& t, const char* key, bool fallback) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    auto b = n->value_exact<bool>();
    if (!b) fail(n, fmt::format("'{}' must be true or false", key));
    return *b;
  }
  int integer(const toml::table& t, const char* key, int fallback, int lo, int hi) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    auto i = n->value_exact<std::int64_t>();
    if (!i || *i < lo || *i > hi) fail(n, fmt::format("'{}' must be an integer in [{}, {}]", key, lo, hi));
    return static_cast<int>(*i);
  }

  // A shader path relative to the case file.
  // "golden" names the project's golden shader of that stage.
  ShaderFile shader(const toml::table& t, const char* key, const std::string& where, const ShaderFile& golden) const {
    const std::string rel = req_string(t, key, where);
    if (rel == "golden") return golden;
    const fs::path p = fs::path(file_).parent_path() / rel;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) fail(t.get(key), fmt::format("cannot read shader '{}' ({}): no such file", rel, p.string()));
    return {p.lexically_normal().string(), read_text(p.string())};
  }

  static int line_of(const toml::table& t) { return static_cast<int>(t.source().begin.line); }
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// A Wavefront OBJ mesh through tinyobjloader: triangulated, one vertex per distinct
// (position, normal) pair. Without normals in the file, smooth normals are computed (the
// area-weighted sum of the faces around each position). Every face index is checked against the
// vertex and normal counts (tinyobjloader turns negative indices into relative ones and leaves
// the range to us).
ref::Mesh mesh_of_obj(const tinyobj::ObjReader& obj, const std::string& path,
                      const std::function<void(const std::string&)>& fail) {
  const tinyobj::attrib_t& a = obj.GetAttrib();
  ref::Mesh m;
  m.name = fs::path(path).filename().string();
  std::map<std::pair<int, int>, std::uint32_t> seen;
  const bool have_normals = !a.normals.empty();
  const auto nv = static_cast<long long>(a.vertices.size() / 3), nn = static_cast<long long>(a.normals.size() / 3);
  for (const tinyobj::shape_t& shape : obj.GetShapes()) {
    for (const tinyobj::index_t& i : shape.mesh.indices) {
      const int vn = have_normals ? i.normal_index : -1;
      if (have_normals && vn < 0)
        fail(fmt::format("mesh '{}': shape '{}' has faces without normals while others have them", path, shape.name));
      if (i.vertex_index < 0 || i.vertex_index >= nv)
        fail(fmt::format("mesh '{}': shape '{}' has a face with vertex index {} (1-based), but the file has {} vertices", path,
                         shape.name, static_cast<long long>(i.vertex_index) + 1, nv));
      if (have_normals && vn >= nn)
        fail(fmt::format("mesh '{}': shape '{}' has a face with normal index {} (1-based), but the file has {} normals", path,
                         shape.name, static_cast<long long>(vn) + 1, nn));
      auto [it, fresh] = seen.try_emplace({i.vertex_index, vn}, static_cast<std::uint32_t>(m.positions.size()));
      if (fresh) {
        const auto vi = static_cast<std::size_t>(i.vertex_index);
        m.positions.emplace_back(a.vertices[3 * vi], a.vertices[3 * vi + 1], a.vertices[3 * vi + 2]);
        const auto ni = static_cast<std::size_t>(std::max(vn, 0));
        m.normals.push_back(have_normals ? dvec3(a.normals[3 * ni], a.normals[3 * ni + 1], a.normals[3 * ni + 2]) : dvec3(0.0));
      }
      m.indices.push_back(it->second);
    }
  }
  if (m.indices.empty()) fail(fmt::format("mesh '{}' has no faces", path));
  for (const dvec3& p : m.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      fail(fmt::format("mesh '{}' has a vertex that is not finite", path));
  for (const dvec3& n : m.normals)
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z))
      fail(fmt::format("mesh '{}' has a normal that is not finite", path));
  if (!have_normals) {
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const dvec3& p0 = m.positions[m.indices[t]];
      const dvec3 n = glm::cross(m.positions[m.indices[t + 1]] - p0, m.positions[m.indices[t + 2]] - p0);
      for (int k = 0; k < 3; ++k) m.normals[m.indices[t + static_cast<std::size_t>(k)]] += n;
    }
    for (dvec3& n : m.normals)
      if (glm::length(n) > 0.0) n = glm::normalize(n);  // unit, as a file's normals would be
  }
  return m;
}

tinyobj::ObjReaderConfig obj_config() {
  tinyobj::ObjReaderConfig cfg;
  cfg.triangulate = true;
  cfg.vertex_color = false;
  cfg.mtl_search_path = "/nonexistent/";  // material files are never read
  return cfg;
}

}  // namespace

ref::Mesh parse_obj_text(const std::string& text, const std::string& path) {
  tinyobj::ObjReader obj;
  if (!obj.ParseFromString(text, "", obj_config())) {
    std::string msg = obj.Error();
    while (!msg.empty() && msg.back() == '\n') msg.pop_back();
    throw InputError(path, 0, "not a valid OBJ file: " + msg);
  }
  return mesh_of_obj(obj, path, [&](const std::string& msg) { throw InputError(path, 0, msg); });
}

namespace {

ref::Mesh load_obj(const std::string& path, const Reader& r, const toml::node* where) {
  tinyobj::ObjReader obj;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) r.fail(where, fmt::format("cannot read mesh '{}': no such file", path));
  if (!obj.ParseFromString(read_text(path), "", obj_config())) {
    std::string msg = obj.Error();
    while (!msg.empty() && msg.back() == '\n') msg.pop_back();
    r.fail(where, fmt::format("mesh '{}' is not a valid OBJ file: {}", path, msg));
  }
  return mesh_of_obj(obj, path, [&](const std::string& msg) { r.fail(where, msg); });
}

ref::Mesh read_mesh(const Reader& r, const toml::table& t) {
  r.only(t, "[mesh]",
         {"kind", "color", "stacks", "slices", "divisions", "major", "minor", "rings", "sides", "file", "normal"});
  const std::string kind = r.choice(t, "kind", {"cube", "sphere", "plane", "torus", "obj"}, "cube");
  ref::Mesh m;
  // Generated meshes of at most kMaxVertices vertices (a 4096 x 4096 sphere would be 16.8 million)
  constexpr long long kMaxVertices = 1ll << 22;
  const auto grid = [&](const char* a, int na, const char* b, int nb) {
    if ((na + 1ll) * (nb + 1ll) > kMaxVertices)
      r.fail_line(Reader::line_of(t), fmt::format("a mesh of {} x {} ({} x {}) has more than {} vertices", a, b, na, nb, kMaxVertices));
  };
  if (kind == "cube") {
    m = ref::make_cube();
  } else if (kind == "sphere") {
    const int stacks = r.integer(t, "stacks", 16, 2, 4096), slices = r.integer(t, "slices", 32, 3, 4096);
    grid("stacks", stacks, "slices", slices);
    m = ref::make_sphere(stacks, slices);
  } else if (kind == "plane") {
    const int divisions = r.integer(t, "divisions", 1, 1, 4096);
    grid("divisions", divisions, "divisions", divisions);
    m = ref::make_plane(divisions);
  } else if (kind == "torus") {
    const double major = r.number(t, "major", 1.0), minor = r.number(t, "minor", 0.4);
    if (!(minor > 0.0 && major > minor)) r.fail_line(Reader::line_of(t), "a torus needs major > minor > 0");
    const int rings = r.integer(t, "rings", 32, 3, 4096), sides = r.integer(t, "sides", 16, 3, 4096);
    grid("rings", rings, "sides", sides);
    m = ref::make_torus(major, minor, rings, sides);
  } else {
    const std::string rel = r.req_string(t, "file", "[mesh] of kind \"obj\"");
    m = load_obj((fs::path(r.file()).parent_path() / rel).lexically_normal().string(), r, t.get("file"));
  }
  // Every vertex normal replaced (the hard cases: zero, tiny, subnormal or tilted normals)
  if (const auto n = r.opt_vec3(t, "normal")) m.normals.assign(m.positions.size(), *n);
  if (const toml::node* n = t.get("color")) {
    auto v = r.numbers(*n, "'color'", 3, 4);
    for (double c : v)
      if (c < 0.0 || c > 1.0) r.fail(n, "'color' channels must lie in [0, 1]");
    ref::set_uniform_color(m, dvec4(v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0));
  }
  return m;
}

ref::dmat4 read_model(const Reader& r, const toml::table& t) {
  r.only(t, "[transform]", {"model"});
  ref::dmat4 M(1.0);
  const toml::node* n = t.get("model");
  if (!n) return M;
  const toml::array* ops = n->as_array();
  if (!ops) r.fail(n, "'model' must be an array of transforms, e.g. [{ rotate = [30, 0, 1, 0] }]");
  // Listed outermost first: M = op1 * op2 * ..., as the book's setRotate(...).translate(...)
  for (const toml::node& op : *ops) {
    const toml::table* o = op.as_table();
    if (!o || o->size() != 1) r.fail(&op, "each model transform is one of { translate = [x, y, z] }, { rotate = [degrees, x, y, z] }, { scale = [x, y, z] }");
    const auto first = o->begin();
    const std::string key(first->first.str());
    const toml::node& val = first->second;
    if (key == "translate") {
      auto v = r.numbers(val, "'translate'", 3, 3);
      M = glm::translate(M, dvec3(v[0], v[1], v[2]));
    } else if (key == "scale") {
      auto v = r.numbers(val, "'scale'", 3, 3);
      if (v[0] == 0.0 || v[1] == 0.0 || v[2] == 0.0) r.fail(&val, "'scale' must not be zero on any axis (the normal matrix would not exist)");
      M = glm::scale(M, dvec3(v[0], v[1], v[2]));
    } else if (key == "rotate") {
      auto v = r.numbers(val, "'rotate'", 4, 4);
      const dvec3 axis(v[1], v[2], v[3]);
      if (glm::length(axis) == 0.0) r.fail(&val, "'rotate' needs a non-zero axis");
      M = glm::rotate(M, glm::radians(v[0]), glm::normalize(axis));
    } else {
      r.fail(&val, fmt::format("unknown model transform '{}' (translate, rotate or scale)", key));
    }
  }
  return M;
}

ref::Camera read_camera(const Reader& r, const toml::table& t, double aspect_default) {
  r.only(t, "[camera]", {"projection", "fovy", "aspect", "near", "far", "left", "right", "bottom", "top", "eye",
                         "target", "up"});
  ref::Camera c;
  const std::string proj = r.choice(t, "projection", {"perspective", "orthographic"}, "perspective");
  const double near = r.number(t, "near", 1.0), far = r.number(t, "far", 100.0);
  if (!(far > near)) r.fail_line(Reader::line_of(t), "[camera] needs far > near");
  if (proj == "perspective") {
    const double fovy = r.number(t, "fovy", 30.0), aspect = r.number(t, "aspect", aspect_default);
    if (!(fovy > 0.0 && fovy < 180.0)) r.fail(t.get("fovy"), "'fovy' must lie in (0, 180) degrees");
    if (!(near > 0.0)) r.fail(t.get("near"), "'near' must be > 0 for a perspective camera");
    if (!(aspect > 0.0)) r.fail(t.get("aspect"), "'aspect' must be > 0");
    c.projection = glm::perspective(glm::radians(fovy), aspect, near, far);
  } else {
    c.orthographic = true;
    const double l = r.number(t, "left", -1.0), rr = r.number(t, "right", 1.0);
    const double b = r.number(t, "bottom", -1.0), tp = r.number(t, "top", 1.0);
    if (!(rr > l) || !(tp > b)) r.fail_line(Reader::line_of(t), "[camera] needs right > left and top > bottom");
    c.projection = glm::ortho(l, rr, b, tp, near, far);
  }
  c.eye = r.vec3(t, "eye", dvec3(0.0, 0.0, 5.0));
  const dvec3 target = r.vec3(t, "target", dvec3(0.0));
  const dvec3 up = r.vec3(t, "up", dvec3(0.0, 1.0, 0.0));
  if (glm::length(glm::cross(target - c.eye, up)) == 0.0)
    r.fail_line(Reader::line_of(t), "[camera] 'up' must not be parallel to the view direction (or eye equal to target)");
  c.view = glm::lookAt(c.eye, target, up);
  return c;
}

ref::Light read_light(const Reader& r, const toml::table& t) {
  r.only(t, "[[light]]", {"type", "direction", "position", "ambient", "diffuse", "specular"});
  ref::Light l;
  const std::string type = r.choice(t, "type", {"directional", "point"}, "directional");
  if (type == "directional") {
    l.kind = ref::LightKind::directional;
    if (t.get("position")) r.fail(t.get("position"), "a directional light has a 'direction', not a 'position'");
    const dvec3 d = r.req_vec3(t, "direction", "[[light]]");
    if (glm::length(d) == 0.0) r.fail(t.get("direction"), "'direction' must not be the zero vector");
    l.direction = glm::normalize(d);  // as the book's lightDirection.normalize()
  } else {
    l.kind = ref::LightKind::point;
    if (t.get("direction")) r.fail(t.get("direction"), "a point light has a 'position', not a 'direction'");
    l.position = r.req_vec3(t, "position", "[[light]]");
  }
  l.ambient = r.color(t, "ambient", dvec3(0.0), HUGE_VAL);
  l.diffuse = r.color(t, "diffuse", dvec3(0.0), HUGE_VAL);
  l.specular = r.color(t, "specular", dvec3(0.0), HUGE_VAL);
  return l;
}

Tolerance read_tolerance(const Reader& r, const toml::table* t, Target target) {
  Tolerance tol = default_tolerance(target);
  if (!t) return tol;
  const char* name = target_name(target);
  const toml::table* s = r.table(*t, name, false, "[tolerance]");
  if (!s) return tol;
  const std::string where = fmt::format("[tolerance.{}]", name);
  r.only(*s, where, {"mode", "fail", "warn", "fail_percent", "hard_fail"});
  // Thresholds on |actual - value| make a threshold tolerance unless the mode says otherwise
  const bool thresholds = s->contains("fail") || s->contains("warn") || s->contains("hard_fail");
  const std::string mode = r.choice(*s, "mode", {"band", "threshold"}, thresholds ? "threshold" : "band");
  tol.mode = mode == "band" ? ToleranceMode::band : ToleranceMode::threshold;
  if (tol.mode == ToleranceMode::band && thresholds)
    r.fail(s->get("mode"), "'fail', 'warn' and 'hard_fail' are thresholds; a band tolerance takes 'fail_percent' alone");
  tol.fail = r.number(*s, "fail", tol.fail);
  tol.warn = r.number(*s, "warn", tol.warn);
  tol.fail_percent = r.number(*s, "fail_percent", tol.fail_percent);
  tol.hard_fail = r.number(*s, "hard_fail", tol.hard_fail);
  if (tol.fail < 0.0 || tol.warn < 0.0 || tol.hard_fail < 0.0 || tol.fail_percent < 0.0 || tol.fail_percent > 100.0)
    r.fail(s, "thresholds ('fail', 'warn', 'hard_fail') must be >= 0 and 'fail_percent' within [0, 100]");
  return tol;
}

void load_case(const Reader& r, const toml::table& doc, const std::string& text, Suite& suite) {
  r.only(doc, "the case file", {"case", "shader", "image", "mesh", "transform", "camera", "material", "lighting",
                                "light", "tolerance"});
  CaseSpec c;
  c.file = r.file();
  c.file_hash = fnv1a64_hex(text);
  const toml::table& head = *r.table(doc, "case", true, "");
  r.only(head, "[case]", {"name", "description", "targets"});
  c.name = r.req_string(head, "name", "[case]");
  if (const std::string why = name_problem(c.name); !why.empty()) r.fail(head.get("name"), "bad case 'name': " + why);
  c.description = r.opt_string(head, "description").value_or("");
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
    r.only(*lit, "[lighting]", {"frequency", "specular", "two_sided", "global_ambient", "attenuation", "cull"});
    s.frequency = r.choice(*lit, "frequency", {"per-vertex", "per-fragment"}, "per-vertex") == "per-vertex"
                      ? ref::Frequency::per_vertex : ref::Frequency::per_fragment;
    s.specular_model = r.choice(*lit, "specular", {"phong", "blinn"}, "phong") == "phong" ? ref::SpecularModel::phong
                                                                                          : ref::SpecularModel::blinn;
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
