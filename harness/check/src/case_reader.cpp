#include "case_reader.h"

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

namespace detail {
namespace {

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

}  // namespace

ref::Mesh read_mesh(const Reader& r, const toml::table& t) {
  r.only(t, "[mesh]",
         {"kind", "color", "stacks", "slices", "divisions", "major", "minor", "rings", "sides", "file", "normal", "half_size"});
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
    // The Guide's point-lit cubes are 4 units across (vertices at +-2), its other cubes 2
    const double half = r.number(t, "half_size", 1.0);
    if (!(half > 0.0 && half <= 1e6)) r.fail_line(Reader::line_of(t), "a cube's half_size must lie in (0, 1e6]");
    for (ref::dvec3& p : m.positions) p *= half;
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
                         "target", "up", "viewer"});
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
  c.infinite_viewer = r.choice(t, "viewer", {"local", "infinite"}, "local") == "infinite";
  return c;
}

ref::Light read_light(const Reader& r, const toml::table& t) {
  r.only(t, "[[light]]", {"type", "direction", "position", "ambient", "diffuse", "specular", "attenuation"});
  ref::Light l;
  const std::string type = r.choice(t, "type", {"directional", "point"}, "directional");
  if (type == "directional") {
    l.kind = ref::LightKind::directional;
    if (t.get("position")) r.fail(t.get("position"), "a directional light has a 'direction', not a 'position'");
    if (t.get("attenuation")) r.fail(t.get("attenuation"), "a directional light has no distance, so no 'attenuation'");
    const dvec3 d = r.req_vec3(t, "direction", "[[light]]");
    if (glm::length(d) == 0.0) r.fail(t.get("direction"), "'direction' must not be the zero vector");
    l.direction = glm::normalize(d);  // as the book's lightDirection.normalize()
  } else {
    l.kind = ref::LightKind::point;
    if (t.get("direction")) r.fail(t.get("direction"), "a point light has a 'position', not a 'direction'");
    l.position = r.req_vec3(t, "position", "[[light]]");
    // Distance coefficients of its own (LearnOpenGL's constant, linear, quadratic per light)
    if (auto att = r.opt_vec3(t, "attenuation")) {
      if (att->x < 0.0 || att->y < 0.0 || att->z < 0.0)
        r.fail(t.get("attenuation"), "'attenuation' coefficients (a, b, c) must be >= 0");
      if (att->x == 0.0 && att->y == 0.0 && att->z == 0.0)
        r.fail(t.get("attenuation"), "'attenuation' a = b = c = 0 makes 1/(a + b d + c d^2) infinite at every distance");
      l.attenuation = {true, att->x, att->y, att->z};
    }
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

}  // namespace detail

ref::Mesh parse_obj_text(const std::string& text, const std::string& path) {
  tinyobj::ObjReader obj;
  if (!obj.ParseFromString(text, "", detail::obj_config())) {
    std::string msg = obj.Error();
    while (!msg.empty() && msg.back() == '\n') msg.pop_back();
    throw InputError(path, 0, "not a valid OBJ file: " + msg);
  }
  return detail::mesh_of_obj(obj, path, [&](const std::string& msg) { throw InputError(path, 0, msg); });
}

}  // namespace shadecheck
