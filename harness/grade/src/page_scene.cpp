#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>

#include <GLES2/gl2.h>
#include <fmt/format.h>
#include <glm/gtc/matrix_inverse.hpp>

#include "shadecheck/page_scene.h"

namespace shadecheck {

namespace {

using ref::dmat4;
using ref::dvec3;
using ref::dvec4;

dmat4 mat4_of(const std::vector<double>& v) {
  dmat4 m(1.0);
  if (v.size() == 16)
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = v[static_cast<std::size_t>(c * 4 + r)];
  return m;
}
dvec3 vec3_of(const std::vector<double>& v) {
  return {v.size() > 0 ? v[0] : 0.0, v.size() > 1 ? v[1] : 0.0, v.size() > 2 ? v[2] : 0.0};
}
std::vector<double> doubles(const std::vector<float>& f) { return {f.begin(), f.end()}; }
std::vector<double> doubles(const dmat4& m) {
  std::vector<double> v(16);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) v[static_cast<std::size_t>(c * 4 + r)] = m[c][r];
  return v;
}

// Equal as binary32 arithmetic of the same quantity can make them: relative to the largest entry
bool close(const std::vector<double>& a, const std::vector<double>& b, double rel = 1e-4) {
  if (a.size() != b.size() || a.empty()) return false;
  double scale = 1.0;
  for (const double x : b) scale = std::max(scale, std::abs(x));
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(std::abs(a[i] - b[i]) <= rel * scale)) return false;
  return true;
}

std::string numbers(const std::vector<double>& v, std::size_t most = 4) {
  std::string s = "(";
  for (std::size_t i = 0; i < v.size() && i < most; ++i) s += fmt::format("{}{:.3g}", i ? ", " : "", v[i]);
  if (v.size() > most) s += ", ...";
  return s + ")";
}
std::string matrix_text(const std::vector<double>& v) {
  if (v.size() != 16) return numbers(v);
  std::string s = "[";
  for (int r = 0; r < 4; ++r) {
    s += r ? "; " : "";
    for (int c = 0; c < 4; ++c) s += fmt::format("{}{:.3g}", c ? " " : "", v[static_cast<std::size_t>(c * 4 + r)]);
  }
  return s + "] (rows)";
}

// One vertex attribute's value at vertex i, 4 numbers (missing components 0, 0, 0, 1 as GL's)
std::optional<dvec4> fetch(const PageCapture& cap, const CapturedAttribute& a, std::size_t i) {
  if (!a.enabled) {
    dvec4 v(0.0, 0.0, 0.0, 1.0);
    for (std::size_t k = 0; k < 4 && k < a.current.size(); ++k) v[static_cast<int>(k)] = a.current[k];
    return v;
  }
  const auto it = cap.buffers.find(a.buffer);
  if (it == cap.buffers.end()) return std::nullopt;
  int bytes = 0;
  switch (a.component_type) {
    case GL_FLOAT: case GL_INT: case GL_UNSIGNED_INT: bytes = 4; break;
    case GL_SHORT: case GL_UNSIGNED_SHORT: bytes = 2; break;
    case GL_BYTE: case GL_UNSIGNED_BYTE: bytes = 1; break;
    default: return std::nullopt;
  }
  const std::size_t stride = a.stride > 0 ? static_cast<std::size_t>(a.stride) : static_cast<std::size_t>(a.size * bytes);
  const std::size_t at = static_cast<std::size_t>(a.offset) + i * stride;
  if (a.offset < 0 || a.size < 1 || a.size > 4 || at + static_cast<std::size_t>(a.size * bytes) > it->second.size())
    return std::nullopt;
  dvec4 v(0.0, 0.0, 0.0, 1.0);
  const std::uint8_t* p = it->second.data() + at;
  for (int k = 0; k < a.size; ++k, p += bytes) {
    double x = 0.0;
    switch (a.component_type) {
      case GL_FLOAT: { float f; std::memcpy(&f, p, 4); x = f; break; }
      case GL_INT: { std::int32_t n; std::memcpy(&n, p, 4); x = n; break; }
      case GL_UNSIGNED_INT: { std::uint32_t n; std::memcpy(&n, p, 4); x = n; break; }
      case GL_SHORT: { std::int16_t n; std::memcpy(&n, p, 2); x = a.normalized ? std::max(-1.0, n / 32767.0) : n; break; }
      case GL_UNSIGNED_SHORT: { std::uint16_t n; std::memcpy(&n, p, 2); x = a.normalized ? n / 65535.0 : n; break; }
      case GL_BYTE: { const auto n = static_cast<std::int8_t>(*p); x = a.normalized ? std::max(-1.0, n / 127.0) : n; break; }
      default: x = a.normalized ? *p / 255.0 : *p; break;
    }
    v[k] = x;
  }
  return v;
}

// The draw's vertex indices as a triangle list, or why not
std::optional<std::vector<std::uint32_t>> triangles(const PageCapture& cap, const CapturedDraw& d, std::string& why) {
  std::vector<std::uint32_t> seq;
  if (d.kind == "arrays") {
    // (the page's numbers: a first or count past what a vertex index holds, or more vertices than
    // any scene here has, is no drawing to read)
    constexpr std::int64_t kMaxVertices = std::int64_t{1} << 24;
    if (d.first < 0 || d.count < 0 || d.count > kMaxVertices || d.first > std::int64_t{0xffffffff} - d.count) {
      why = fmt::format("gl.drawArrays draws {} vertices from {}: more than shadecheck reads ({} at most, indices below 2^32)",
                        d.count, d.first, kMaxVertices);
      return std::nullopt;
    }
    for (std::int64_t i = 0; i < d.count; ++i) seq.push_back(static_cast<std::uint32_t>(d.first + i));
  } else {
    const auto it = cap.buffers.find(d.element_buffer);
    if (it == cap.buffers.end()) {
      why = "gl.drawElements with no index buffer bound (ELEMENT_ARRAY_BUFFER)";
      return std::nullopt;
    }
    const int bytes = d.index_type == GL_UNSIGNED_BYTE ? 1 : d.index_type == GL_UNSIGNED_SHORT ? 2 : 4;
    for (std::int64_t i = 0; i < d.count; ++i) {
      const std::size_t at = static_cast<std::size_t>(d.offset) + static_cast<std::size_t>(i) * bytes;
      if (d.offset < 0 || at + bytes > it->second.size()) {
        why = fmt::format("gl.drawElements reads {} indices from offset {}, past the index buffer's {} bytes", d.count,
                          d.offset, it->second.size());
        return std::nullopt;
      }
      std::uint32_t n = 0;
      std::memcpy(&n, it->second.data() + at, static_cast<std::size_t>(bytes));
      seq.push_back(n);
    }
  }
  std::vector<std::uint32_t> tri;
  if (d.mode == GL_TRIANGLES) {
    tri.assign(seq.begin(), seq.begin() + static_cast<std::ptrdiff_t>(seq.size() / 3 * 3));
  } else if (d.mode == GL_TRIANGLE_STRIP) {
    for (std::size_t i = 2; i < seq.size(); ++i) {
      if (i % 2 == 0) tri.insert(tri.end(), {seq[i - 2], seq[i - 1], seq[i]});
      else tri.insert(tri.end(), {seq[i - 1], seq[i - 2], seq[i]});
    }
  } else if (d.mode == GL_TRIANGLE_FAN) {
    for (std::size_t i = 2; i < seq.size(); ++i) tri.insert(tri.end(), {seq[0], seq[i - 1], seq[i]});
  } else {
    why = "the page draws points or lines (mode " + std::to_string(d.mode) + "), not a lit surface";
    return std::nullopt;
  }
  return tri;
}

// The values one attribute takes at the corners of a mesh's triangles, sorted, each once: two
// meshes of the same surface in any order, numbering and triangulation give the same list
// (triangles of no area, which draw nothing, left out: the book's spheres have them at the poles)
std::vector<std::uint32_t> drawn_corners(const ref::Mesh& m) {
  std::vector<std::uint32_t> out;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const dvec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
    if (glm::length(glm::cross(b - a, c - a)) <= 1e-12 * std::max(1.0, glm::dot(b - a, b - a) + glm::dot(c - a, c - a))) continue;
    out.insert(out.end(), {m.indices[t], m.indices[t + 1], m.indices[t + 2]});
  }
  return out;
}
std::vector<dvec4> corners(const ref::Mesh& m, int which) {
  std::vector<dvec4> out;
  for (const std::uint32_t i : drawn_corners(m)) {
    if (which == 0) out.emplace_back(m.positions[i], 1.0);
    else if (which == 1) out.emplace_back(i < m.normals.size() ? dvec4(m.normals[i], 0.0) : dvec4(0.0));
    else out.push_back(i < m.colors.size() ? m.colors[i] : dvec4(0.0));
  }
  const auto key = [](const dvec4& v) {
    return std::array<long long, 4>{std::llround(v.x * 1e4), std::llround(v.y * 1e4), std::llround(v.z * 1e4), std::llround(v.w * 1e4)};
  };
  // Each value once: a quad split along its other diagonal is the same surface
  std::sort(out.begin(), out.end(), [&](const dvec4& a, const dvec4& b) { return key(a) < key(b); });
  out.erase(std::unique(out.begin(), out.end(), [&](const dvec4& a, const dvec4& b) { return key(a) == key(b); }), out.end());
  return out;
}

const char* kAttributeWords[] = {"positions", "normals", "colours"};

}  // namespace

PageScene page_scene(const PageCapture& cap, const Profile& profile, const CaseSpec& c) {
  PageScene ps;
  ps.scene = c.scene;
  if (cap.draws.empty()) {
    ps.not_judged = "the page drew nothing in the frame";
    return ps;
  }
  const CapturedDraw& d = cap.draws.front();
  if (cap.draws.size() > 1)
    ps.notes.push_back(fmt::format("the page made {} draw calls in the frame; the first is judged", cap.draws.size()));
  ps.vertex_source = d.vertex_source;
  ps.fragment_source = d.fragment_source;
  if (d.no_program) {
    ps.not_judged = "the page drew with no program in use (gl.useProgram)";
    return ps;
  }
  if (d.kind != "arrays" && d.kind != "elements") {
    ps.not_judged = "the page draws with " + d.kind + ", which the harness does not judge";
    return ps;
  }
  if (d.framebuffer) {
    ps.not_judged = "the page drew into a framebuffer object, not the canvas";
    return ps;
  }
  ref::Scene& s = ps.scene;
  s.width = cap.canvas.width;
  s.height = cap.canvas.height;
  s.clear_color = dvec4(d.clear_color[0], d.clear_color[1], d.clear_color[2], d.clear_color[3]);
  s.cull = !d.cull_face ? ref::CullMode::none
           : d.cull_mode == GL_FRONT_AND_BACK ? ref::CullMode::none
           : (d.cull_mode == GL_BACK) == (d.front_face != GL_CW) ? ref::CullMode::back
                                                                : ref::CullMode::front;
  if (d.cull_face && d.cull_mode == GL_FRONT_AND_BACK) ps.not_judged = "gl.cullFace(gl.FRONT_AND_BACK) culls every triangle";

  // ---- the scene check: every uniform the profile knows, against the case's value ----
  std::optional<dmat4> mvp, model, view, proj, view_proj, normal4;
  std::optional<dvec3> light_dir, light_pos, light_color, ambient, eye;
  for (const CapturedUniform& u : d.uniforms) {
    // "u_Lights[2]" (an element of a plain array, as the capture names each) is element 2 of the
    // per-light entry "u_Lights"; "lights[2].position" the profile finds itself
    int element = -1;
    const ProfileEntry* e = profile.find(u.name, &element);
    if (!e && u.name.size() > 3 && u.name.back() == ']') {
      const std::size_t open = u.name.rfind('[');
      const ProfileEntry* base = open == std::string::npos ? nullptr : profile.find(u.name.substr(0, open));
      if (base && base->per_light) {
        e = base;
        element = std::atoi(u.name.c_str() + open + 1);
      }
    }
    if (!e || e->attribute) continue;
    switch (e->quantity) {
      case Quantity::mvp_matrix: mvp = mat4_of(u.value); break;
      case Quantity::model_matrix: model = mat4_of(u.value); break;
      case Quantity::view_matrix: view = mat4_of(u.value); break;
      case Quantity::projection_matrix: proj = mat4_of(u.value); break;
      case Quantity::view_projection_matrix: view_proj = mat4_of(u.value); break;
      case Quantity::normal_matrix4: normal4 = mat4_of(u.value); break;
      case Quantity::light_direction: light_dir = vec3_of(u.value); break;
      case Quantity::light_position: light_pos = vec3_of(u.value); break;
      case Quantity::light_color: light_color = vec3_of(u.value); break;
      case Quantity::ambient_light: ambient = vec3_of(u.value); break;
      case Quantity::eye_position: eye = vec3_of(u.value); break;
      default: break;
    }
    const Supplied want = supply_entry(*e, c.scene);
    if (!want.why_not.empty()) {
      ps.findings.push_back(fmt::format("{} is set, but the assignment's scene has no such quantity: {}", u.name, want.why_not));
      continue;
    }
    std::vector<double> w = doubles(want.data);
    if (e->per_light && element >= 0 && !u.value.empty()) {
      // one element of the case's array: past its lights, the dark light a shader's loop adds nothing for
      const std::size_t n = u.value.size(), at = static_cast<std::size_t>(element) * n;
      const Supplied more = at + n > w.size() ? supply_entry(*e, c.scene, static_cast<std::size_t>(element) + 1) : want;
      const std::vector<double> all = doubles(more.data);
      w = at + n <= all.size() ? std::vector<double>(all.begin() + static_cast<std::ptrdiff_t>(at),
                                                      all.begin() + static_cast<std::ptrdiff_t>(at + n))
                               : std::vector<double>{};
    }
    if (close(u.value, w)) continue;
    // Said the way the lecture's mistakes are made
    std::string said;
    if (e->quantity == Quantity::light_direction && u.value.size() >= 3) {
      const dvec3 v = vec3_of(u.value);
      const double len = glm::length(v);
      if (len > 0.0 && std::abs(len - 1.0) > 1e-3 && close({v.x / len, v.y / len, v.z / len}, {w[0], w[1], w[2]}))
        said = fmt::format("{} is {}: not normalised (length {:.3g}); the lecture normalises it: {}", u.name,
                           numbers(u.value), len, numbers(w));
    }
    if (e->quantity == Quantity::normal_matrix4) {
      const Supplied m = supply_uniform(Quantity::model_matrix, c.scene);
      const dmat4 M = mat4_of(doubles(m.data));
      if (close(u.value, doubles(m.data)))
        said = fmt::format("{} equals the model matrix; for a rotation with scaling it must be its inverse transpose "
                           "(setInverseOf(modelMatrix), then transpose())",
                           u.name);
      else if (close(u.value, doubles(glm::inverse(M))))
        said = fmt::format("{} is the inverse of the model matrix, not transposed (transpose() after setInverseOf)", u.name);
    }
    if (e->quantity == Quantity::mvp_matrix) {
      const dmat4 M = mat4_of(doubles(supply_uniform(Quantity::model_matrix, c.scene).data));
      const dmat4 V = mat4_of(doubles(supply_uniform(Quantity::view_matrix, c.scene).data));
      const dmat4 P = mat4_of(doubles(supply_uniform(Quantity::projection_matrix, c.scene).data));
      const std::pair<const char*, dmat4> orders[] = {
          {"model x view x projection", M * V * P}, {"view x projection x model", V * P * M},
          {"projection x model x view", P * M * V}, {"view x model x projection", V * M * P},
          {"model x projection x view", M * P * V}, {"projection x view, without the model matrix", P * V},
          {"projection x model, without the view matrix", P * M}};
      for (const auto& [words, product] : orders)
        if (close(u.value, doubles(product))) {
          said = fmt::format("{} is {}; the product is projection x view x model (setPerspective, then lookAt, then the "
                             "model's transforms)",
                             u.name, words);
          break;
        }
    }
    if (said.empty()) {
      const bool matrix = u.value.size() == 16;
      said = fmt::format("{} ({}) is {}; the assignment's scene has {}", u.name, e->meaning,
                         matrix ? matrix_text(u.value) : numbers(u.value), matrix ? matrix_text(w) : numbers(w));
    }
    ps.findings.push_back(said);
  }

  // ---- the geometry the draw read ----
  std::string why;
  const std::optional<std::vector<std::uint32_t>> tri = triangles(cap, d, why);
  if (!tri) {
    if (ps.not_judged.empty()) ps.not_judged = why;
    return ps;
  }
  const CapturedAttribute *pos = nullptr, *nor = nullptr, *col = nullptr;
  for (const CapturedAttribute& a : d.attributes) {
    const ProfileEntry* e = profile.find(a.name);
    if (!e || !e->attribute) continue;
    if (e->quantity == Quantity::position) pos = &a;
    else if (e->quantity == Quantity::normal) nor = &a;
    else if (e->quantity == Quantity::color) col = &a;
  }
  if (!pos) {
    ps.not_judged = "the program has no position attribute the profile names (a_Position)";
    return ps;
  }
  std::uint32_t top = 0;
  for (const std::uint32_t i : *tri) top = std::max(top, i);
  ref::Mesh mesh;
  mesh.name = "the page's";
  const std::size_t n = tri->empty() ? 0 : static_cast<std::size_t>(top) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<dvec4> p = fetch(cap, *pos, i);
    if (!p) {
      ps.not_judged = fmt::format("{} reads past the end of its buffer at vertex {} (check gl.vertexAttribPointer's size, "
                                  "stride and offset)",
                                  pos->name, i);
      return ps;
    }
    if (std::abs(p->w - 1.0) > 1e-12) ps.not_judged = fmt::format("{} has w = {:g} at vertex {}; the harness takes w = 1", pos->name, p->w, i);
    mesh.positions.emplace_back(*p);
    for (const CapturedAttribute* a : {nor, col}) {
      if (!a) continue;
      const std::optional<dvec4> v = fetch(cap, *a, i);
      if (!v) {
        ps.not_judged = fmt::format("{} reads past the end of its buffer at vertex {} (check gl.vertexAttribPointer's size, "
                                    "stride and offset)",
                                    a->name, i);
        return ps;
      }
      if (a == nor) mesh.normals.emplace_back(*v);
      else mesh.colors.push_back(*v);
    }
  }
  if (!nor) mesh.normals.assign(n, dvec3(0.0, 0.0, 1.0));
  mesh.indices = *tri;
  // The geometry against the case's, attribute by attribute
  const std::size_t page_corners = drawn_corners(mesh).size(), case_corners = drawn_corners(c.scene.mesh).size();
  if (page_corners != case_corners) {
    ps.findings.push_back(fmt::format("the page draws {} triangles (of some area); the assignment's {} has {}", page_corners / 3,
                                      c.scene.mesh.name, case_corners / 3));
  } else {
    for (int which = 0; which < 3; ++which) {
      if (which == 1 && !nor) continue;
      if (which == 2 && (!col || c.scene.mesh.colors.empty())) continue;
      const CapturedAttribute* a = which == 0 ? pos : which == 1 ? nor : col;
      const std::vector<dvec4> got = corners(mesh, which), want = corners(c.scene.mesh, which);
      if (got.size() != want.size()) {
        ps.findings.push_back(fmt::format("{} ({}) take {} different values over the triangles; the assignment's {} has {}; "
                                          "check the data and gl.vertexAttribPointer's size, stride and offset",
                                          a->name, kAttributeWords[which], got.size(), c.scene.mesh.name, want.size()));
        continue;
      }
      std::size_t differ = 0, first = got.size();
      for (std::size_t i = 0; i < got.size(); ++i) {
        const dvec4 g = which == 2 && a->size == 3 ? dvec4(dvec3(got[i]), want[i].w) : got[i];
        if (!close({g.x, g.y, g.z, g.w}, {want[i].x, want[i].y, want[i].z, want[i].w}, 1e-4)) {
          if (first == got.size()) first = i;
          ++differ;
        }
      }
      if (differ > 0)
        ps.findings.push_back(fmt::format(
            "{} ({}) differ from the assignment's {} in {} of their {} values (sorted, the first: {}, the case's {}); "
            "check the data and gl.vertexAttribPointer's size, stride and offset",
            a->name, kAttributeWords[which], c.scene.mesh.name, differ, got.size(),
            numbers({got[first].x, got[first].y, got[first].z}), numbers({want[first].x, want[first].y, want[first].z})));
    }
  }
  ref::Scene page = s;
  page.mesh = std::move(mesh);
  if (!col && c.scene.material.base_from_vertex) {
    // No colour attribute: the base colour is the shader's own (the book's spheres write
    // vec4(1.0) in main()); judged as the case's where that is one colour
    const std::vector<dvec4>& cc = c.scene.mesh.colors;
    const bool one = !cc.empty() && std::all_of(cc.begin(), cc.end(), [&](const dvec4& v) { return v == cc.front(); });
    if (one) page.mesh.colors.assign(page.mesh.positions.size(), cc.front());
    else ps.not_judged = "the page has no colour attribute (a_Color), and the case's colour varies over the mesh";
  }

  // ---- the transforms: the clip matrix as given, the model matrix where the page has one ----
  // Without a model matrix, what carries the normals is the normal matrix's: the model's
  // rotation and scale (the translation only moves positions, which the clip matrix has)
  if (!model && normal4) model = dmat4(glm::inverse(glm::transpose(glm::dmat3(*normal4))));
  page.model = model.value_or(dmat4(1.0));
  dmat4 clip;
  if (mvp) clip = *mvp;
  else if (view_proj) clip = *view_proj * page.model;
  else if (view && proj) clip = *proj * *view * page.model;
  else {
    ps.not_judged = "the program has no matrix the profile names for the vertex position (u_MvpMatrix, u_ViewProjMatrix, ...)";
    return ps;
  }
  page.camera.view = dmat4(1.0);
  page.camera.projection = clip * glm::inverse(page.model);
  if (eye) page.camera.eye = *eye;
  if (normal4 && !close(doubles(dmat4(glm::dmat3(*normal4))), doubles(dmat4(ref::normal_matrix(page.model))), 1e-4))
    ps.notes.push_back("the page's normal matrix is not the inverse transpose of its model matrix; the drawing is judged "
                       "against the normals the model matrix calls for");
  // ---- the light ----
  if (!page.lights.empty() && (light_dir || light_pos || light_color)) {
    ref::Light& l = page.lights.front();
    if (light_pos) {
      l.kind = ref::LightKind::point;
      l.position = *light_pos;
    } else if (light_dir) {
      l.kind = ref::LightKind::directional;
      l.direction = *light_dir;  // as given: a page that does not normalise it gets what it asked for
    }
    if (light_color) l.diffuse = *light_color;
    page.lights.resize(1);
  }
  if (ambient) {
    page.global_ambient = *ambient;
    for (ref::Light& l : page.lights) l.ambient = dvec3(0.0);
  }
  // ---- the state the draw ran under ----
  if (!d.depth_test) ps.findings.push_back("gl.DEPTH_TEST is not enabled: faces behind are drawn over nearer ones "
                                           "(gl.enable(gl.DEPTH_TEST), and clear gl.DEPTH_BUFFER_BIT)");
  if (d.blend) ps.notes.push_back("gl.BLEND is enabled; the drawing is judged as if it were not");
  if (d.viewport[0] != 0 || d.viewport[1] != 0 || d.viewport[2] != cap.canvas.width || d.viewport[3] != cap.canvas.height) {
    ps.findings.push_back(fmt::format("gl.viewport is ({}, {}, {}, {}); the canvas's drawing buffer is {} x {}", d.viewport[0],
                                      d.viewport[1], d.viewport[2], d.viewport[3], cap.canvas.width, cap.canvas.height));
    if (ps.not_judged.empty()) ps.not_judged = "the viewport does not fill the canvas";
  }
  if (!close({d.clear_color[0], d.clear_color[1], d.clear_color[2]}, {c.scene.clear_color.r, c.scene.clear_color.g, c.scene.clear_color.b}, 1e-3))
    ps.findings.push_back(fmt::format("gl.clearColor is {}; the assignment's is {}",
                                      numbers({d.clear_color[0], d.clear_color[1], d.clear_color[2], d.clear_color[3]}),
                                      numbers({c.scene.clear_color.r, c.scene.clear_color.g, c.scene.clear_color.b, c.scene.clear_color.a})));
  ps.scene = std::move(page);
  return ps;
}

}  // namespace shadecheck
