#include "shadecheck/profile.h"

#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <mutex>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "shadecheck/errors.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <glm/gtc/type_ptr.hpp>

#include "shadecheck/reference/effects.h"

namespace shadecheck {

using ref::dmat3;
using ref::dmat4;
using ref::dvec3;
using ref::dvec4;

const ProfileEntry* Profile::find(std::string_view declared) const {
  std::string_view wanted = declared;
  for (const auto& [alias, canonical] : aliases)
    if (alias == declared) wanted = canonical;
  for (const ProfileEntry& e : entries)
    if (e.name == wanted) return &e;
  return nullptr;
}

bool Profile::eye_space() const {
  for (const ProfileEntry& e : entries)
    if (e.quantity == Quantity::model_view_matrix || e.quantity == Quantity::normal_matrix3_eye ||
        e.quantity == Quantity::light_position_eye)
      return true;
  return false;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::vector<std::string> Profile::nearest(std::string_view declared, bool attribute) const {
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const ProfileEntry& e : entries)
    if (e.attribute == attribute) scored.emplace_back(edit_distance(declared, e.name), e.name);
  for (const auto& [alias, canonical] : aliases)
    if (const ProfileEntry* e = find(canonical); e && e->attribute == attribute)
      scored.emplace_back(edit_distance(declared, alias), alias);
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (const auto& [d, n] : scored) {
    if (out.size() == 3) break;
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  }
  return out;
}

namespace {

Profile make_webgl_guide() {
  Profile p;
  p.name = "webgl-guide";
  p.description = "Matsuda & Lea, WebGL Programming Guide, chapter 8 (GLSL ES 1.00, world space)";
  p.entries = {
      {"a_Position", Quantity::position, true, GL_FLOAT_VEC4, 3, 1.0f, "object-space position"},
      {"a_Normal", Quantity::normal, true, GL_FLOAT_VEC4, 3, 1.0f, "object-space normal"},
      {"a_Color", Quantity::color, true, GL_FLOAT_VEC4, 3, 1.0f, "base colour, serving as k_a and k_d"},
      {"u_MvpMatrix", Quantity::mvp_matrix, false, GL_FLOAT_MAT4, 0, 1.0f, "projection x view x model"},
      {"u_ModelMatrix", Quantity::model_matrix, false, GL_FLOAT_MAT4, 0, 1.0f, "model -> world"},
      // chapter 7's matrices, apart: a shader may build its MVP itself
      {"u_ViewMatrix", Quantity::view_matrix, false, GL_FLOAT_MAT4, 0, 1.0f, "world -> eye (the look-at matrix)"},
      {"u_ProjMatrix", Quantity::projection_matrix, false, GL_FLOAT_MAT4, 0, 1.0f, "eye -> clip (the projection)"},
      {"u_ViewProjMatrix", Quantity::view_projection_matrix, false, GL_FLOAT_MAT4, 0, 1.0f, "projection x view"},
      {"u_NormalMatrix", Quantity::normal_matrix4, false, GL_FLOAT_MAT4, 0, 1.0f, "transpose(inverse(model))"},
      {"u_LightColor", Quantity::light_color, false, GL_FLOAT_VEC3, 0, 1.0f, "diffuse light colour L_d"},
      {"u_LightDirection", Quantity::light_direction, false, GL_FLOAT_VEC3, 0, 1.0f,
       "world-space unit vector toward a directional light"},
      {"u_LightPosition", Quantity::light_position, false, GL_FLOAT_VEC3, 0, 1.0f,
       "world-space position of a point light"},
      {"u_AmbientLight", Quantity::ambient_light, false, GL_FLOAT_VEC3, 0, 1.0f, "ambient light colour"},
      {"u_SpecularLight", Quantity::specular_light, false, GL_FLOAT_VEC3, 0, 1.0f, "k_s (.) L_s"},
      {"u_Shininess", Quantity::shininess, false, GL_FLOAT, 0, 1.0f, "shininess alpha"},
      {"u_EyePosition", Quantity::eye_position, false, GL_FLOAT_VEC3, 0, 1.0f, "world-space eye position"},
      {"u_Attenuation", Quantity::attenuation, false, GL_FLOAT_VEC3, 0, 1.0f, "(a, b, c) of 1/(a + b d + c d^2)"},
  };
  p.aliases = {{"u_DiffuseLight", "u_LightColor"}};
  return p;
}

Profile make_icg() {
  Profile p;
  p.name = "icg";
  p.description = "Angel & Shreiner, Interactive Computer Graphics 8th ed. (GLSL ES 3.00, eye space)";
  p.entries = {
      {"aPosition", Quantity::position, true, GL_FLOAT_VEC4, 3, 1.0f, "object-space position"},
      {"aNormal", Quantity::normal, true, GL_FLOAT_VEC4, 4, 0.0f, "object-space normal, w = 0"},
      {"uModelViewMatrix", Quantity::model_view_matrix, false, GL_FLOAT_MAT4, 0, 1.0f, "view x model"},
      {"uProjectionMatrix", Quantity::projection_matrix, false, GL_FLOAT_MAT4, 0, 1.0f, "projection"},
      {"uNormalMatrix", Quantity::normal_matrix3_eye, false, GL_FLOAT_MAT3, 0, 1.0f,
       "transpose(inverse(upper 3x3 of view x model))"},
      {"uLightPosition", Quantity::light_position_eye, false, GL_FLOAT_VEC4, 0, 1.0f,
       "eye space; w = 0 direction toward a directional light, w = 1 point light"},
      {"uAmbientProduct", Quantity::ambient_product, false, GL_FLOAT_VEC4, 0, 1.0f, "k_a (.) L_a"},
      {"uDiffuseProduct", Quantity::diffuse_product, false, GL_FLOAT_VEC4, 0, 1.0f, "k_d (.) L_d"},
      {"uSpecularProduct", Quantity::specular_product, false, GL_FLOAT_VEC4, 0, 1.0f, "k_s (.) L_s"},
      {"uShininess", Quantity::shininess, false, GL_FLOAT, 0, 1.0f, "shininess alpha"},
      {"uAttenuation", Quantity::attenuation, false, GL_FLOAT_VEC3, 0, 1.0f, "(a, b, c)"},
  };
  p.aliases = {{"vPosition", "aPosition"},           {"vNormal", "aNormal"},
               {"ambientProduct", "uAmbientProduct"}, {"diffuseProduct", "uDiffuseProduct"},
               {"specularProduct", "uSpecularProduct"}, {"lightPosition", "uLightPosition"},
               {"shininess", "uShininess"},           {"modelViewMatrix", "uModelViewMatrix"},
               {"projectionMatrix", "uProjectionMatrix"}, {"normalMatrix", "uNormalMatrix"}};
  return p;
}

Profile make_native() {
  Profile p;
  p.name = "native";
  p.description = "shadecheck's own: the whole model in world space, any number of lights (the golden GLSL's)";
  p.entries = {
      {"a_Position", Quantity::position, true, GL_FLOAT_VEC3, 3, 1.0f, "object-space position"},
      {"a_Normal", Quantity::normal, true, GL_FLOAT_VEC3, 3, 0.0f, "object-space normal"},
      {"a_Color", Quantity::color, true, GL_FLOAT_VEC4, 4, 1.0f, "base colour (k_a = k_d) where the case takes it per vertex"},
      {"u_MvpMatrix", Quantity::mvp_matrix, false, GL_FLOAT_MAT4, 0, 1.0f, "projection x view x model"},
      {"u_ModelMatrix", Quantity::model_matrix, false, GL_FLOAT_MAT4, 0, 1.0f, "model -> world"},
      {"u_NormalMatrix", Quantity::normal_matrix3, false, GL_FLOAT_MAT3, 0, 1.0f,
       "transpose(inverse(upper 3x3 of model))"},
      {"u_EyePosition", Quantity::eye_position, false, GL_FLOAT_VEC3, 0, 1.0f, "world-space eye position"},
      {"u_ViewDirection", Quantity::view_direction, false, GL_FLOAT_VEC3, 0, 1.0f,
       "world-space unit vector toward a viewer at infinity (cases with viewer = \"infinite\")"},
      {"u_Ka", Quantity::material_ka, false, GL_FLOAT_VEC3, 0, 1.0f, "ambient reflection k_a"},
      {"u_Kd", Quantity::material_kd, false, GL_FLOAT_VEC3, 0, 1.0f, "diffuse reflection k_d"},
      {"u_Ks", Quantity::material_ks, false, GL_FLOAT_VEC3, 0, 1.0f, "specular reflection k_s"},
      {"u_Shininess", Quantity::shininess, false, GL_FLOAT, 0, 1.0f, "shininess alpha"},
      {"u_Alpha", Quantity::material_alpha, false, GL_FLOAT, 0, 1.0f, "output alpha of the material"},
      {"u_GlobalAmbient", Quantity::global_ambient, false, GL_FLOAT_VEC3, 0, 1.0f, "global ambient I_ga"},
      {"u_Attenuation", Quantity::attenuation, false, GL_FLOAT_VEC3, 0, 1.0f,
       "(a, b, c) of 1/(a + b d + c d^2); (1, 0, 0) where the case has none"},
      {"u_LightCount", Quantity::light_count, false, GL_INT, 0, 1.0f, "how many lights the case has"},
      {"u_LightPosition", Quantity::lights_position, false, GL_FLOAT_VEC4, 0, 1.0f,
       "per light: w = 1 a point light at xyz; w = 0 the unit direction toward it", true},
      {"u_LightAmbient", Quantity::lights_ambient, false, GL_FLOAT_VEC3, 0, 1.0f, "per light: ambient L_a", true},
      {"u_LightDiffuse", Quantity::lights_diffuse, false, GL_FLOAT_VEC3, 0, 1.0f, "per light: diffuse L_d", true},
      {"u_LightSpecular", Quantity::lights_specular, false, GL_FLOAT_VEC3, 0, 1.0f, "per light: specular L_s", true},
  };
  return p;
}

std::vector<float> floats(const dvec3& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}
std::vector<float> floats(const dvec4& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z), static_cast<float>(v.w)};
}
template <typename M> std::vector<float> floats_mat(const M& m) {
  const double* p = glm::value_ptr(m);
  std::vector<float> out;
  for (std::size_t i = 0; i < sizeof(M) / sizeof(double); ++i) out.push_back(static_cast<float>(p[i]));
  return out;
}

Supplied ok(std::vector<float> v) { return {std::move(v), {}}; }
Supplied no(std::string why) { return {{}, std::move(why)}; }

// The one light a single-light quantity refers to.
const ref::Light* single_light(const ref::Scene& s, std::string& why) {
  if (s.lights.size() != 1) {
    why = "the case has " + std::to_string(s.lights.size()) + " lights; this quantity describes exactly one";
    return nullptr;
  }
  return &s.lights[0];
}

// The base colour when it serves as both k_a and k_d: the material's, or the mesh's.
dvec3 ambient_sum(const ref::Scene& s) {
  dvec3 a = s.global_ambient;
  for (const ref::Light& l : s.lights) a += l.ambient;
  return a;
}

}  // namespace

namespace {
// The built-in profiles and the user profiles loaded so far (a process-wide registry: profiles
// are loaded before any case runs and never change after)
std::deque<Profile>& registry() {
  static std::deque<Profile> all = {make_webgl_guide(), make_icg(), make_native()};
  return all;
}
std::mutex registry_mutex;
}  // namespace

const Profile* builtin_profile(std::string_view name) {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  for (const Profile& p : registry())
    if (p.name == name) return &p;
  return nullptr;
}

std::vector<std::string> builtin_profile_names() {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  std::vector<std::string> out;
  for (const Profile& p : registry()) out.push_back(p.name);
  return out;
}

const char* quantity_name(Quantity q) {
  switch (q) {
    case Quantity::position: return "position";
    case Quantity::normal: return "normal";
    case Quantity::color: return "color";
    case Quantity::mvp_matrix: return "mvp_matrix";
    case Quantity::model_matrix: return "model_matrix";
    case Quantity::normal_matrix4: return "normal_matrix4";
    case Quantity::light_color: return "light_color";
    case Quantity::light_direction: return "light_direction";
    case Quantity::light_position: return "light_position";
    case Quantity::ambient_light: return "ambient_light";
    case Quantity::specular_light: return "specular_light";
    case Quantity::shininess: return "shininess";
    case Quantity::eye_position: return "eye_position";
    case Quantity::view_direction: return "view_direction";
    case Quantity::view_matrix: return "view_matrix";
    case Quantity::view_projection_matrix: return "view_projection_matrix";
    case Quantity::pinned: return "pinned";
    case Quantity::attenuation: return "attenuation";
    case Quantity::model_view_matrix: return "model_view_matrix";
    case Quantity::projection_matrix: return "projection_matrix";
    case Quantity::normal_matrix3_eye: return "normal_matrix3_eye";
    case Quantity::light_position_eye: return "light_position_eye";
    case Quantity::ambient_product: return "ambient_product";
    case Quantity::diffuse_product: return "diffuse_product";
    case Quantity::specular_product: return "specular_product";
    case Quantity::normal_matrix3: return "normal_matrix3";
    case Quantity::material_ka: return "material_ka";
    case Quantity::material_kd: return "material_kd";
    case Quantity::material_ks: return "material_ks";
    case Quantity::material_alpha: return "material_alpha";
    case Quantity::global_ambient: return "global_ambient";
    case Quantity::light_count: return "light_count";
    case Quantity::lights_position: return "lights_position";
    case Quantity::lights_ambient: return "lights_ambient";
    case Quantity::lights_diffuse: return "lights_diffuse";
    case Quantity::lights_specular: return "lights_specular";
  }
  return "?";
}

std::string load_profile_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, 0, "no such profile file");
  if (std::filesystem::file_size(path, ec) > (4u << 20)) throw InputError(path, 0, "a profile file over 4 MiB");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  Profile p = parse_profile_text(text.str(), path);
  const std::lock_guard<std::mutex> lock(registry_mutex);
  registry().push_back(p);
  return p.name;
}

Profile parse_profile_text(const std::string& text, const std::string& path) {
  toml::table doc;
  try {
    doc = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, static_cast<int>(e.source().begin.line), "syntax error: " + std::string(e.description()));
  }
  const auto line = [](const toml::node* n) { return n ? static_cast<int>(n->source().begin.line) : 0; };
  const toml::table* head = doc["profile"].as_table();
  const toml::table* names = doc["names"].as_table();
  if (!head || !names) throw InputError(path, 1, "a profile file needs a [profile] table (name, description) and a [names] table");
  Profile p;
  for (const char* key : {"name", "description"})
    if (const toml::node* n = head->get(key); n && !n->is_string())
      throw InputError(path, line(n), std::string("'") + key + "' must be a string");
  p.name = (*head)["name"].value_or(std::string());
  p.description = (*head)["description"].value_or(std::string("user profile from ") + path);
  if (p.name.empty()) throw InputError(path, line(head), "[profile] needs a 'name'");
  if (builtin_profile(p.name)) throw InputError(path, line(head->get("name")), "profile '" + p.name + "' already exists");
  for (const auto& [k, v] : *names) {
    const auto q = v.value<std::string>();
    if (!q) throw InputError(path, line(&v), "'" + std::string(k.str()) + "' must name a quantity (a string)");
    // The built-in entry of that quantity gives the type and how it is supplied
    const ProfileEntry* model = nullptr;
    std::string known;
    std::vector<Quantity> seen;
    for (const char* base : {"webgl-guide", "icg", "native"}) {
      for (const ProfileEntry& e : builtin_profile(base)->entries) {
        if (std::find(seen.begin(), seen.end(), e.quantity) == seen.end()) {
          seen.push_back(e.quantity);
          known += (known.empty() ? "" : ", ") + std::string(quantity_name(e.quantity));
        }
        if (!model && *q == quantity_name(e.quantity)) model = &e;
      }
    }
    if (!model) throw InputError(path, line(&v), "unknown quantity '" + *q + "' (known: " + known + ")");
    ProfileEntry e = *model;
    e.name = std::string(k.str());
    p.entries.push_back(e);
  }
  // Mode uniforms pinned to a value: `lightingType = 1`, `u_lightOn = true`, `tint = [1, 1, 1]`
  if (const toml::node* pn = doc.get("pin")) {
    const toml::table* pins = pn->as_table();
    if (!pins) throw InputError(path, line(pn), "'pin' must be a table of uniform = value");
    for (const auto& [k, v] : *pins) {
      ProfileEntry e;
      e.name = std::string(k.str());
      e.quantity = Quantity::pinned;
      const std::string what = "uniform '" + e.name + "' pinned";
      if (v.is_boolean()) {
        e.gl_type = GL_BOOL;
        e.pin = {*v.value<bool>() ? 1.0f : 0.0f};
      } else if (v.is_integer()) {
        const auto i = *v.value<std::int64_t>();
        if (i < -(1LL << 24) || i > (1LL << 24)) throw InputError(path, line(&v), what + ": an integer must lie in [-2^24, 2^24]");
        e.gl_type = GL_INT;
        e.pin = {static_cast<float>(i)};
      } else if (v.is_floating_point() || v.is_array()) {
        const toml::array* a = v.as_array();
        const std::size_t n = a ? a->size() : 1;
        if (a && (n < 2 || n > 4))
          throw InputError(path, line(&v), what + ": an array must hold 2, 3 or 4 numbers (a vec2, vec3 or vec4)");
        for (std::size_t i = 0; i < n; ++i) {
          const toml::node* x = a ? a->get(i) : &v;
          if (!x || (!x->is_floating_point() && !x->is_integer()))
            throw InputError(path, line(x ? x : &v), what + ": an array must hold numbers");
          const double d = x->value<double>().value_or(0.0);
          if (!std::isfinite(d) || std::abs(d) > 3.4e38) throw InputError(path, line(x), what + ": values must be finite floats");
          e.pin.push_back(static_cast<float>(d));
        }
        static const unsigned types[] = {GL_FLOAT, GL_FLOAT, GL_FLOAT_VEC2, GL_FLOAT_VEC3, GL_FLOAT_VEC4};
        e.gl_type = types[n];
      } else {
        throw InputError(path, line(&v), what + ": the value must be a boolean, an integer, a float or an array of 2-4 numbers");
      }
      e.meaning = "pinned by the profile to " + std::string(e.pin.size() == 1 ? "" : "(");
      for (std::size_t i = 0; i < e.pin.size(); ++i) e.meaning += (i ? ", " : "") + fmt::format("{:g}", e.pin[i]);
      if (e.pin.size() > 1) e.meaning += ")";
      if (std::any_of(p.entries.begin(), p.entries.end(), [&](const ProfileEntry& x) { return x.name == e.name; }))
        throw InputError(path, line(&v), what + ": the name is in [names] as well");
      p.entries.push_back(e);
    }
  }
  if (const toml::node* an = doc.get("aliases")) {
    const toml::table* al = an->as_table();
    if (!al) throw InputError(path, line(an), "'aliases' must be a table of alias = \"name\"");
    for (const auto& [k, v] : *al) {
      const auto target = v.value_exact<std::string>();
      const std::string canonical = target ? *target : std::string();
      if (!target || std::none_of(p.entries.begin(), p.entries.end(), [&](const ProfileEntry& e) { return e.name == canonical; }))
        throw InputError(path, line(&v), "alias '" + std::string(k.str()) + "' must name one of the profile's [names]");
      p.aliases.emplace_back(std::string(k.str()), canonical);
    }
  }
  return p;
}

const char* gl_type_name(unsigned t) {
  switch (t) {
    case GL_FLOAT: return "float";
    case GL_FLOAT_VEC2: return "vec2";
    case GL_FLOAT_VEC3: return "vec3";
    case GL_FLOAT_VEC4: return "vec4";
    case GL_FLOAT_MAT3: return "mat3";
    case GL_FLOAT_MAT4: return "mat4";
    case GL_INT: return "int";
    case GL_BOOL: return "bool";
    case GL_SAMPLER_2D: return "sampler2D";
    default: return "another type";
  }
}

Supplied supply_uniform(Quantity q, const ref::Scene& s) {
  const dmat4& M = s.model;
  const dmat4& V = s.camera.view;
  const dmat4& P = s.camera.projection;
  std::string why;
  switch (q) {
    case Quantity::mvp_matrix: return ok(floats_mat(P * V * M));
    case Quantity::model_matrix: return ok(floats_mat(M));
    case Quantity::normal_matrix4: return ok(floats_mat(glm::transpose(glm::inverse(M))));
    case Quantity::model_view_matrix: return ok(floats_mat(V * M));
    case Quantity::projection_matrix: return ok(floats_mat(P));
    case Quantity::view_matrix: return ok(floats_mat(V));
    case Quantity::view_projection_matrix: return ok(floats_mat(P * V));
    case Quantity::normal_matrix3_eye: return ok(floats_mat(ref::normal_matrix(V * M)));
    case Quantity::light_color: {
      const ref::Light* l = single_light(s, why);
      return l ? ok(floats(l->diffuse)) : no(why);
    }
    case Quantity::light_direction: {
      const ref::Light* l = single_light(s, why);
      if (!l) return no(why);
      if (l->kind != ref::LightKind::directional) return no("the case's light is a point light, not a directional one");
      return ok(floats(l->direction));
    }
    case Quantity::light_position: {
      const ref::Light* l = single_light(s, why);
      if (!l) return no(why);
      if (l->kind != ref::LightKind::point) return no("the case's light is directional; it has no position");
      return ok(floats(l->position));
    }
    case Quantity::light_position_eye: {
      const ref::Light* l = single_light(s, why);
      if (!l) return no(why);
      if (l->kind == ref::LightKind::point) return ok(floats(V * dvec4(l->position, 1.0)));
      return ok(floats(dvec4(glm::normalize(dmat3(V) * l->direction), 0.0)));
    }
    case Quantity::ambient_light: return ok(floats(ambient_sum(s)));
    case Quantity::specular_light: {
      const ref::Light* l = single_light(s, why);
      return l ? ok(floats(s.material.ks * l->specular)) : no(why);
    }
    case Quantity::shininess: return ok({static_cast<float>(s.material.shininess)});
    case Quantity::eye_position: return ok(floats(s.camera.eye));
    case Quantity::view_direction:
      if (!s.camera.infinite_viewer)
        return no("the case's viewer is local (viewer = \"local\"): there is no one view direction; v points to u_EyePosition");
      return ok(floats(ref::view_direction(s.camera)));
    case Quantity::attenuation:
      if (!s.attenuation.enabled) return ok({1.0f, 0.0f, 0.0f});
      return ok(floats(dvec3(s.attenuation.a, s.attenuation.b, s.attenuation.c)));
    case Quantity::ambient_product:
    case Quantity::diffuse_product: {
      const ref::Light* l = single_light(s, why);
      if (!l) return no(why);
      dvec3 k = q == Quantity::ambient_product ? s.material.ka : s.material.kd;
      if (s.material.base_from_vertex) {
        if (s.mesh.colors.empty()) return no("the case's base colour is missing");
        const dvec4 c0 = s.mesh.colors.front();
        for (const dvec4& c : s.mesh.colors)
          if (c != c0) return no("the case's base colour varies per vertex; icg has no colour attribute");
        k = dvec3(c0);
      }
      const dvec3 L = q == Quantity::ambient_product ? ambient_sum(s) : l->diffuse;
      return ok(floats(dvec4(k * L, 1.0)));
    }
    case Quantity::specular_product: {
      const ref::Light* l = single_light(s, why);
      return l ? ok(floats(dvec4(s.material.ks * l->specular, 1.0))) : no(why);
    }
    case Quantity::normal_matrix3: return ok(floats_mat(ref::normal_matrix(M)));
    case Quantity::material_ka: return ok(floats(s.material.ka));
    case Quantity::material_kd: return ok(floats(s.material.kd));
    case Quantity::material_ks: return ok(floats(s.material.ks));
    case Quantity::material_alpha: return ok({static_cast<float>(s.material.alpha)});
    case Quantity::global_ambient: return ok(floats(s.global_ambient));
    case Quantity::light_count: return ok({static_cast<float>(s.lights.size())});
    case Quantity::lights_position:
    case Quantity::lights_ambient:
    case Quantity::lights_diffuse:
    case Quantity::lights_specular: {
      std::vector<float> out;
      for (const ref::Light& l : s.lights) {
        std::vector<float> v;
        if (q == Quantity::lights_position)
          v = l.kind == ref::LightKind::point ? floats(dvec4(l.position, 1.0)) : floats(dvec4(l.direction, 0.0));
        else
          v = floats(q == Quantity::lights_ambient ? l.ambient : q == Quantity::lights_diffuse ? l.diffuse : l.specular);
        out.insert(out.end(), v.begin(), v.end());
      }
      return ok(out);
    }
    case Quantity::pinned: return no("a pinned uniform takes the profile's value, not the case's");
    case Quantity::position:
    case Quantity::normal:
    case Quantity::color: break;
  }
  return no("not a uniform quantity");
}

std::vector<float> supply_attribute(const ProfileEntry& e, const ref::Scene& s) {
  const ref::Mesh& m = s.mesh;
  std::vector<float> out;
  out.reserve(m.positions.size() * static_cast<std::size_t>(e.components));
  const auto put = [&](const dvec4& v) {
    for (int c = 0; c < e.components; ++c) out.push_back(static_cast<float>(v[c]));
  };
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    switch (e.quantity) {
      case Quantity::position: put(dvec4(m.positions[i], 1.0)); break;
      case Quantity::normal: put(dvec4(i < m.normals.size() ? m.normals[i] : dvec3(0.0), e.w)); break;
      case Quantity::color: {
        dvec4 c = i < m.colors.size() ? m.colors[i] : dvec4(s.material.kd, s.material.alpha);
        put(c);
        break;
      }
      default: break;
    }
  }
  return out;
}

}  // namespace shadecheck
