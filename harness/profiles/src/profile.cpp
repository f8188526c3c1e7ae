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

namespace builtin_profile_text {  // builtin_profiles.cpp, generated from profiles/ by CMake
extern const char* const kWebglGuide;
extern const char* const kIcg;
extern const char* const kLearnOpenGL;
}  // namespace builtin_profile_text

namespace {
// The parse of a profile file; `against_registry`: refuse a name already registered (not for
// the built-in files, which make the registry)
Profile parse_profile(const std::string& text, const std::string& path, bool against_registry);
}  // namespace

using ref::dmat3;
using ref::dmat4;
using ref::dvec3;
using ref::dvec4;

const ProfileEntry* Profile::find(std::string_view declared, int* element) const {
  std::string_view wanted = declared;
  for (const auto& [alias, canonical] : aliases)
    if (alias == declared) wanted = canonical;
  for (const ProfileEntry& e : entries)
    if (e.name == wanted) return &e;
  // An element of an array of structs: "lights[2].position" is "lights[].position", element 2
  const std::size_t open = wanted.find('['), close = wanted.find(']');
  if (open == std::string_view::npos || close == std::string_view::npos || close <= open + 1) return nullptr;
  int index = 0;
  for (std::size_t i = open + 1; i < close; ++i) {
    if (!std::isdigit(static_cast<unsigned char>(wanted[i])) || index > 100000) return nullptr;
    index = index * 10 + (wanted[i] - '0');
  }
  const std::string pattern = std::string(wanted.substr(0, open + 1)) + std::string(wanted.substr(close));
  for (const ProfileEntry& e : entries)
    if (e.name == pattern && e.per_light) {
      if (element) *element = index;
      return &e;
    }
  return nullptr;
}

bool Profile::has(Quantity q) const {
  return std::any_of(entries.begin(), entries.end(), [&](const ProfileEntry& e) { return e.quantity == q; });
}

bool Profile::eye_space() const {
  if (space != Space::derived) return space == Space::eye;
  return has(Quantity::model_view_matrix) || has(Quantity::normal_matrix3_eye) || has(Quantity::light_position_eye) ||
         has(Quantity::normal_matrix4_eye);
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

// Every quantity a profile can name: its default declaration and supply.
struct QuantityInfo {
  Quantity q;
  const char* name;
  bool attribute;
  unsigned gl_type;
  int components;  // attributes: floats supplied per vertex; uniforms: floats per element
  float w;         // attributes with 4 components: the fourth; vectors declared wider: the padding
  bool per_light;
  const char* meaning;
};
constexpr float kPoint = 1.0f, kDirection = 0.0f;
const QuantityInfo kQuantities[] = {
    {Quantity::position, "position", true, GL_FLOAT_VEC4, 3, 1.0f, false, "object-space position"},
    {Quantity::normal, "normal", true, GL_FLOAT_VEC4, 3, 0.0f, false, "object-space normal"},
    {Quantity::color, "color", true, GL_FLOAT_VEC4, 3, 1.0f, false, "base colour, serving as k_a and k_d"},
    {Quantity::texcoord, "texcoord", true, GL_FLOAT_VEC2, 2, 0.0f, false, "texture coordinates (for the white texture)"},
    {Quantity::mvp_matrix, "mvp_matrix", false, GL_FLOAT_MAT4, 16, 1.0f, false, "projection x view x model"},
    {Quantity::model_matrix, "model_matrix", false, GL_FLOAT_MAT4, 16, 1.0f, false, "model -> world"},
    {Quantity::view_matrix, "view_matrix", false, GL_FLOAT_MAT4, 16, 1.0f, false, "world -> eye (the look-at matrix)"},
    {Quantity::projection_matrix, "projection_matrix", false, GL_FLOAT_MAT4, 16, 1.0f, false, "eye -> clip (the projection)"},
    {Quantity::view_projection_matrix, "view_projection_matrix", false, GL_FLOAT_MAT4, 16, 1.0f, false, "projection x view"},
    {Quantity::model_view_matrix, "model_view_matrix", false, GL_FLOAT_MAT4, 16, 1.0f, false, "view x model"},
    {Quantity::normal_matrix4, "normal_matrix4", false, GL_FLOAT_MAT4, 16, 1.0f, false, "transpose(inverse(model))"},
    {Quantity::normal_matrix3, "normal_matrix3", false, GL_FLOAT_MAT3, 9, 1.0f, false, "transpose(inverse(upper 3x3 of model))"},
    {Quantity::normal_matrix3_eye, "normal_matrix3_eye", false, GL_FLOAT_MAT3, 9, 1.0f, false,
     "transpose(inverse(upper 3x3 of view x model))"},
    {Quantity::normal_matrix4_eye, "normal_matrix4_eye", false, GL_FLOAT_MAT4, 16, 1.0f, false, "transpose(inverse(view x model))"},
    {Quantity::light_color, "light_color", false, GL_FLOAT_VEC3, 3, 1.0f, false, "diffuse light colour L_d"},
    {Quantity::light_direction, "light_direction", false, GL_FLOAT_VEC3, 3, kDirection, false,
     "world-space unit vector toward a directional light"},
    {Quantity::light_ray_direction, "light_ray_direction", false, GL_FLOAT_VEC3, 3, kDirection, false,
     "world-space unit vector the directional light travels along (from the light: l = -it)"},
    {Quantity::light_position, "light_position", false, GL_FLOAT_VEC3, 3, kPoint, false, "world-space position of a point light"},
    {Quantity::light_position4, "light_position4", false, GL_FLOAT_VEC4, 4, 1.0f, false,
     "world space; w = 1 a point light at xyz, w = 0 the unit direction toward a directional light"},
    {Quantity::light_position_eye, "light_position_eye", false, GL_FLOAT_VEC4, 4, 1.0f, false,
     "eye space; w = 0 direction toward a directional light, w = 1 point light"},
    {Quantity::ambient_light, "ambient_light", false, GL_FLOAT_VEC3, 3, 1.0f, false, "ambient light colour (I_ga + L_a)"},
    {Quantity::specular_light, "specular_light", false, GL_FLOAT_VEC3, 3, 1.0f, false, "k_s (.) L_s"},
    {Quantity::light_specular, "light_specular", false, GL_FLOAT_VEC3, 3, 1.0f, false, "specular light colour L_s"},
    {Quantity::shininess, "shininess", false, GL_FLOAT, 1, 1.0f, false, "shininess alpha"},
    {Quantity::eye_position, "eye_position", false, GL_FLOAT_VEC3, 3, kPoint, false, "world-space eye position"},
    {Quantity::view_direction, "view_direction", false, GL_FLOAT_VEC3, 3, kDirection, false,
     "world-space unit vector toward a viewer at infinity (cases with viewer = \"infinite\")"},
    {Quantity::attenuation, "attenuation", false, GL_FLOAT_VEC3, 3, 1.0f, false,
     "(a, b, c) of 1/(a + b d + c d^2); (1, 0, 0) where the case has none"},
    {Quantity::light_constant, "light_constant", false, GL_FLOAT, 1, 1.0f, false, "a of the light's 1/(a + b d + c d^2)"},
    {Quantity::light_linear, "light_linear", false, GL_FLOAT, 1, 1.0f, false, "b of the light's 1/(a + b d + c d^2)"},
    {Quantity::light_quadratic, "light_quadratic", false, GL_FLOAT, 1, 1.0f, false, "c of the light's 1/(a + b d + c d^2)"},
    {Quantity::ambient_product, "ambient_product", false, GL_FLOAT_VEC4, 4, 1.0f, false, "k_a (.) L_a"},
    {Quantity::diffuse_product, "diffuse_product", false, GL_FLOAT_VEC4, 4, 1.0f, false, "k_d (.) L_d"},
    {Quantity::specular_product, "specular_product", false, GL_FLOAT_VEC4, 4, 1.0f, false, "k_s (.) L_s"},
    {Quantity::base_color, "base_color", false, GL_FLOAT_VEC3, 3, 1.0f, false, "the base colour, serving as k_a and k_d"},
    {Quantity::material_ka, "material_ka", false, GL_FLOAT_VEC3, 3, 1.0f, false, "ambient reflection k_a"},
    {Quantity::material_kd, "material_kd", false, GL_FLOAT_VEC3, 3, 1.0f, false, "diffuse reflection k_d"},
    {Quantity::material_ks, "material_ks", false, GL_FLOAT_VEC3, 3, 1.0f, false, "specular reflection k_s"},
    {Quantity::material_alpha, "material_alpha", false, GL_FLOAT, 1, 1.0f, false, "output alpha of the material"},
    {Quantity::global_ambient, "global_ambient", false, GL_FLOAT_VEC3, 3, 1.0f, false, "global ambient I_ga"},
    {Quantity::light_count, "light_count", false, GL_INT, 1, 1.0f, false, "how many lights the case has"},
    {Quantity::lights_position, "lights_position", false, GL_FLOAT_VEC4, 4, 1.0f, true,
     "per light: w = 1 a point light at xyz; w = 0 the unit direction toward it"},
    {Quantity::lights_position3, "lights_position3", false, GL_FLOAT_VEC3, 3, kPoint, true, "per light: a point light's world-space position"},
    {Quantity::lights_ambient, "lights_ambient", false, GL_FLOAT_VEC3, 3, 1.0f, true, "per light: ambient L_a"},
    {Quantity::lights_diffuse, "lights_diffuse", false, GL_FLOAT_VEC3, 3, 1.0f, true, "per light: diffuse L_d"},
    {Quantity::lights_specular, "lights_specular", false, GL_FLOAT_VEC3, 3, 1.0f, true, "per light: specular L_s"},
    {Quantity::lights_attenuation, "lights_attenuation", false, GL_FLOAT_VEC3, 3, 1.0f, true, "per light: (a, b, c) of its distance term"},
    {Quantity::lights_constant, "lights_constant", false, GL_FLOAT, 1, 1.0f, true, "per light: a of 1/(a + b d + c d^2)"},
    {Quantity::lights_linear, "lights_linear", false, GL_FLOAT, 1, 1.0f, true, "per light: b of 1/(a + b d + c d^2)"},
    {Quantity::lights_quadratic, "lights_quadratic", false, GL_FLOAT, 1, 1.0f, true, "per light: c of 1/(a + b d + c d^2)"},
    {Quantity::white_texture, "white_texture", false, GL_SAMPLER_2D, 1, 1.0f, false,
     "a 1x1 white texture: what it modulates keeps the material's colour"},
};
// Other names of the same quantities, as struct-style shaders spell them
const std::pair<const char*, Quantity> kSynonyms[] = {
    {"light_ambient", Quantity::ambient_light},
    {"light_diffuse", Quantity::light_color},
};

const QuantityInfo* info_of(Quantity q) {
  for (const QuantityInfo& i : kQuantities)
    if (i.q == q) return &i;
  return nullptr;
}

ProfileEntry entry_of(const QuantityInfo& i, std::string name) {
  ProfileEntry e;
  e.name = std::move(name);
  e.quantity = i.q;
  e.attribute = i.attribute;
  e.gl_type = i.gl_type;
  e.components = i.attribute ? i.components : 0;
  e.w = i.w;
  e.meaning = i.meaning;
  e.per_light = i.per_light;
  return e;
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
      {"u_LightAttenuation", Quantity::lights_attenuation, false, GL_FLOAT_VEC3, 0, 1.0f,
       "per light: (a, b, c) where the case gives lights distance terms of their own", true},
  };
  p.source = "built in (harness/profiles/src/profile.cpp)";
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

// A light's distance coefficients: its own, the scene's, or none (1, 0, 0)
dvec3 coefficients(const ref::Scene& s, const ref::Light& l) { return ref::distance_coefficients(s, l); }

// The mesh's base colour as one uniform, where it is one colour
Supplied vertex_base(const ref::Scene& s) {
  if (s.mesh.colors.empty()) return no("the case's base colour is missing");
  for (const dvec4& c : s.mesh.colors)
    if (c != s.mesh.colors.front()) return no("the case's base colour varies per vertex; a uniform cannot carry it");
  return ok(floats(dvec3(s.mesh.colors.front())));
}

// The ambient light of a single-light shader: the global one and the light's together.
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
  static std::deque<Profile> all = [] {
    std::deque<Profile> out;
    const std::pair<const char*, const char*> files[] = {{"profiles/webgl-guide.toml", builtin_profile_text::kWebglGuide},
                                                         {"profiles/icg.toml", builtin_profile_text::kIcg},
                                                         {"profiles/learnopengl.toml", builtin_profile_text::kLearnOpenGL}};
    for (const auto& [path, text] : files) {
      out.push_back(parse_profile(text, path, false));
      out.back().source = std::string("built in: ") + path;
    }
    out.push_back(make_native());
    return out;
  }();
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
  if (q == Quantity::pinned) return "pinned";
  const QuantityInfo* i = info_of(q);
  return i ? i->name : "?";
}

int quantity_components(Quantity q) {
  const QuantityInfo* i = info_of(q);
  return i ? i->components : 0;
}

std::vector<std::string> quantity_names() {
  std::vector<std::string> out;
  for (const QuantityInfo& i : kQuantities) out.emplace_back(i.name);
  for (const auto& [n, q] : kSynonyms) out.emplace_back(n);
  return out;
}

std::string resolve_profile(const std::string& name_or_file) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(name_or_file, ec)) return load_profile_file(name_or_file);
  if (!builtin_profile(name_or_file))
    throw InputError(name_or_file, 0, "neither a built-in profile (webgl-guide, icg, learnopengl, native) nor a profile file");
  return name_or_file;
}

std::string load_profile_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, 0, "no such profile file");
  // The same file loaded again (a second check_shader with it): the profile it registered
  const std::string canonical = std::filesystem::weakly_canonical(path, ec).string();
  {
    const std::lock_guard<std::mutex> lock(registry_mutex);
    for (const Profile& p : registry())
      if (!canonical.empty() && p.source == canonical) return p.name;
  }
  if (std::filesystem::file_size(path, ec) > (4u << 20)) throw InputError(path, 0, "a profile file over 4 MiB");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  Profile p = parse_profile(text.str(), path, true);
  p.source = canonical.empty() ? path : canonical;
  const std::lock_guard<std::mutex> lock(registry_mutex);
  registry().push_back(p);
  return p.name;
}

Profile parse_profile_text(const std::string& text, const std::string& path) { return parse_profile(text, path, true); }

namespace {

unsigned gl_type_named(const std::string& t) {
  static const std::pair<const char*, unsigned> types[] = {{"float", GL_FLOAT}, {"vec2", GL_FLOAT_VEC2}, {"vec3", GL_FLOAT_VEC3},
                                                           {"vec4", GL_FLOAT_VEC4}, {"mat3", GL_FLOAT_MAT3}, {"mat4", GL_FLOAT_MAT4},
                                                           {"int", GL_INT}, {"bool", GL_BOOL}, {"sampler2D", GL_SAMPLER_2D}};
  for (const auto& [n, v] : types)
    if (t == n) return v;
  return 0;
}

// A shader name a profile can map: an identifier, struct members after dots ("light.position"),
// and "[]" for the element of an array of structs ("pointLights[].position")
bool valid_shader_name(const std::string& n) {
  if (n.empty() || n.size() > 200) return false;
  const auto id0 = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
  bool start = true;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const char c = n[i];
    if (start) {
      if (!id0(c)) return false;
      start = false;
    } else if (c == '.') {
      start = true;
    } else if (c == '[') {
      if (n.compare(i, 3, "[].") != 0) return false;
      i += 2;
      start = true;
    } else if (!(id0(c) || std::isdigit(static_cast<unsigned char>(c)))) {
      return false;
    }
  }
  return !start;
}

Profile parse_profile(const std::string& text, const std::string& path, bool against_registry) {
  toml::table doc;
  try {
    doc = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, static_cast<int>(e.source().begin.line), "syntax error: " + std::string(e.description()));
  }
  const auto line = [](const toml::node* n) { return n ? static_cast<int>(n->source().begin.line) : 0; };
  for (const auto& [k, v] : doc)
    if (k != "profile" && k != "rules" && k != "names" && k != "pin" && k != "aliases")
      throw InputError(path, line(&v), "unknown table '" + std::string(k.str()) +
                                           "' (a profile file has [profile], [rules], [names], [pin] and [aliases])");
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
  if (against_registry && builtin_profile(p.name))
    throw InputError(path, line(head->get("name")), "profile '" + p.name + "' already exists");
  // [rules]: what the quantities do not say themselves
  if (const toml::node* rn = doc.get("rules")) {
    const toml::table* rules = rn->as_table();
    if (!rules) throw InputError(path, line(rn), "'rules' must be a table (space, context)");
    for (const auto& [k, v] : *rules) {
      const std::string key(k.str());
      const auto val = v.value_exact<std::string>();
      if (key == "space") {
        if (!val || (*val != "world" && *val != "eye"))
          throw InputError(path, line(&v), "'space' must be \"world\" or \"eye\" (where the shader's lights and positions are given)");
        p.space = *val == "eye" ? Space::eye : Space::world;
      } else if (key == "context") {
        if (!val || (*val != "gles2" && *val != "gles3" && *val != "gl"))
          throw InputError(path, line(&v), "'context' must be \"gles2\", \"gles3\" or \"gl\" (for shaders without a #version line)");
        p.context = *val == "gles2" ? DefaultContext::gles2 : *val == "gles3" ? DefaultContext::gles3 : DefaultContext::gl;
      } else {
        throw InputError(path, line(&v), "unknown rule '" + key + "' (known: space, context)");
      }
    }
  }
  std::string known;
  for (const std::string& n : quantity_names()) known += (known.empty() ? "" : ", ") + n;
  for (const auto& [k, v] : *names) {
    const std::string name(k.str());
    if (!valid_shader_name(name))
      throw InputError(path, line(&v), "'" + name + "' is not a GLSL name (an identifier, struct members after '.', "
                                                    "'[]' for an element of an array of structs: \"lights[].position\")");
    const toml::table* opts = v.as_table();
    const std::optional<std::string> q = opts ? (*opts)["quantity"].value_exact<std::string>() : v.value_exact<std::string>();
    if (!q)
      throw InputError(path, line(&v), "'" + name + "' must name a quantity (a string), or be a table such as "
                                                    "{ quantity = \"light_color\", type = \"vec4\" }");
    const QuantityInfo* info = nullptr;
    for (const QuantityInfo& i : kQuantities)
      if (*q == i.name) info = &i;
    for (const auto& [syn, sq] : kSynonyms)
      if (*q == syn) info = info_of(sq);
    if (!info) throw InputError(path, line(&v), "unknown quantity '" + *q + "' (known: " + known + ")");
    ProfileEntry e = entry_of(*info, name);
    const bool struct_array = name.find("[]") != std::string::npos;
    if (struct_array && !e.per_light)
      throw InputError(path, line(&v), "'" + name + "': " + *q + " is one value, not one per light; '[]' names an element of an "
                                                                  "array of lights");
    if (opts) {
      for (const auto& [ok, ov] : *opts) {
        const std::string key(ok.str());
        if (key == "quantity") continue;
        if (key == "type") {
          const auto t = ov.value_exact<std::string>();
          const unsigned gt = t ? gl_type_named(*t) : 0;
          const bool vec = info->gl_type == GL_FLOAT_VEC3 || info->gl_type == GL_FLOAT_VEC4;
          const bool w_means = info->q == Quantity::light_position4 || info->q == Quantity::light_position_eye ||
                               info->q == Quantity::lights_position;
          const bool ok_type = info->attribute ? (gt == GL_FLOAT_VEC2 || gt == GL_FLOAT_VEC3 || gt == GL_FLOAT_VEC4)
                                               : gt == info->gl_type || (vec && !w_means && (gt == GL_FLOAT_VEC3 || gt == GL_FLOAT_VEC4));
          if (!ok_type)
            throw InputError(path, line(&ov), "'" + name + "': " + *q + " cannot be declared " + (t ? *t : std::string("so")) +
                                                  " (it is a " + gl_type_name(info->gl_type) +
                                                  (vec && !w_means ? "; a vec3 or a vec4, its fourth 1 for a colour or a point, 0 for a direction" : "") +
                                                  ")");
          e.gl_type = gt;
        } else if (key == "components" && info->attribute) {
          const auto c = ov.value_exact<std::int64_t>();
          if (!c || *c < 1 || *c > 4) throw InputError(path, line(&ov), "'" + name + "': 'components' must be 1 to 4");
          e.components = static_cast<int>(*c);
        } else if (key == "w" && info->attribute) {
          const auto w = ov.value<double>();
          if (!w || !std::isfinite(*w)) throw InputError(path, line(&ov), "'" + name + "': 'w' must be a number");
          e.w = static_cast<float>(*w);
        } else {
          throw InputError(path, line(&ov), "'" + name + "': unknown key '" + key + "' (quantity, type" +
                                                (info->attribute ? ", components, w" : "") + ")");
        }
      }
    }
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

}  // namespace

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
    case Quantity::normal_matrix4_eye: return ok(floats_mat(glm::transpose(glm::inverse(V * M))));
    case Quantity::base_color: {
      if (s.material.base_from_vertex) return vertex_base(s);
      if (s.material.ka != s.material.kd) return no("the case's k_a and k_d differ; one base colour cannot carry both");
      return ok(floats(s.material.kd));
    }
    case Quantity::light_position4: {
      const ref::Light* l = single_light(s, why);
      if (!l) return no(why);
      return ok(l->kind == ref::LightKind::point ? floats(dvec4(l->position, 1.0)) : floats(dvec4(l->direction, 0.0)));
    }
    case Quantity::light_ray_direction: {
      const ref::Light* l = single_light(s, why);
      if (!l) return no(why);
      if (l->kind != ref::LightKind::directional) return no("the case's light is a point light, not a directional one");
      return ok(floats(-l->direction));
    }
    case Quantity::light_specular: {
      const ref::Light* l = single_light(s, why);
      return l ? ok(floats(l->specular)) : no(why);
    }
    case Quantity::light_constant:
    case Quantity::light_linear:
    case Quantity::light_quadratic: {
      const ref::Light* l = single_light(s, why);
      if (!l) return no(why);
      const dvec3 abc = coefficients(s, *l);
      return ok({static_cast<float>(q == Quantity::light_constant ? abc.x : q == Quantity::light_linear ? abc.y : abc.z)});
    }
    case Quantity::white_texture: return ok({0.0f});  // the texture unit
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
    case Quantity::attenuation: {
      // One distance term for every light: the scene's, or the lights' own where they agree
      std::vector<dvec3> own;
      for (const ref::Light& l : s.lights)
        if (l.kind == ref::LightKind::point) own.push_back(coefficients(s, l));
      for (const dvec3& c : own)
        if (c != own.front()) return no("the case's lights have distance terms of their own, which differ; one uniform cannot carry them");
      if (!own.empty()) return ok(floats(own.front()));
      return ok(floats(coefficients(s, ref::Light{})));
    }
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
    case Quantity::material_ka:
    case Quantity::material_kd:
      if (s.material.base_from_vertex) return vertex_base(s);  // the mesh's colour, where it is one colour
      return ok(floats(q == Quantity::material_ka ? s.material.ka : s.material.kd));
    case Quantity::material_ks: return ok(floats(s.material.ks));
    case Quantity::material_alpha: return ok({static_cast<float>(s.material.alpha)});
    case Quantity::global_ambient: return ok(floats(s.global_ambient));
    case Quantity::light_count: return ok({static_cast<float>(s.lights.size())});
    case Quantity::lights_position:
    case Quantity::lights_position3:
    case Quantity::lights_ambient:
    case Quantity::lights_diffuse:
    case Quantity::lights_specular:
    case Quantity::lights_attenuation:
    case Quantity::lights_constant:
    case Quantity::lights_linear:
    case Quantity::lights_quadratic: {
      std::vector<float> out;
      for (const ref::Light& l : s.lights) {
        std::vector<float> v;
        const dvec3 abc = coefficients(s, l);
        switch (q) {
          case Quantity::lights_position:
            v = l.kind == ref::LightKind::point ? floats(dvec4(l.position, 1.0)) : floats(dvec4(l.direction, 0.0));
            break;
          case Quantity::lights_position3:
            if (l.kind != ref::LightKind::point) return no("the case has a directional light; these positions are of point lights");
            v = floats(l.position);
            break;
          case Quantity::lights_ambient: v = floats(l.ambient); break;
          case Quantity::lights_diffuse: v = floats(l.diffuse); break;
          case Quantity::lights_specular: v = floats(l.specular); break;
          case Quantity::lights_attenuation: v = floats(abc); break;
          case Quantity::lights_constant: v = {static_cast<float>(abc.x)}; break;
          case Quantity::lights_linear: v = {static_cast<float>(abc.y)}; break;
          default: v = {static_cast<float>(abc.z)}; break;
        }
        out.insert(out.end(), v.begin(), v.end());
      }
      return ok(out);
    }
    case Quantity::pinned: return no("a pinned uniform takes the profile's value, not the case's");
    case Quantity::position:
    case Quantity::normal:
    case Quantity::color:
    case Quantity::texcoord: break;
  }
  return no("not a uniform quantity");
}

bool lights_apart(const Profile& profile, const std::vector<std::string>& active) {
  bool array = false, directional = false;
  for (const std::string& name : active)
    if (const ProfileEntry* e = profile.find(name)) {
      array = array || e->per_light;
      directional = directional || e->quantity == Quantity::light_direction || e->quantity == Quantity::light_ray_direction;
    }
  return array && directional;
}

LightsApart split_lights(const ref::Scene& given) {
  LightsApart out;
  for (ref::Scene* v : {&out.points, &out.directional}) {
    *v = given;  // the mesh too: a base colour from the vertices is read from it
    v->lights.clear();
  }
  for (const ref::Light& l : given.lights) (l.kind == ref::LightKind::point ? out.points : out.directional).lights.push_back(l);
  if (out.directional.lights.empty()) out.directional.lights.push_back(ref::Light{});  // dark, toward +z
  return out;
}

Supplied supply_entry(const ProfileEntry& e, const ref::Scene& given, std::size_t elements, const LightsApart* apart) {
  if (e.quantity == Quantity::pinned) return {e.pin, {}};
  // the lights the entry speaks of: the point lights for an array, else the directional one
  const ref::Scene& scene = apart ? (e.per_light ? apart->points : apart->directional) : given;
  Supplied s = supply_uniform(e.quantity, scene);
  if (!s.why_not.empty()) return s;
  const QuantityInfo* info = info_of(e.quantity);
  const int have = info ? info->components : 1;
  // Dark lights past the case's: no colour, a = 1, b = c = 0, far from everything
  if (e.per_light && have > 0) {
    const std::vector<float> dark = [&]() -> std::vector<float> {
      switch (e.quantity) {
        case Quantity::lights_position: return {1e3f, 1e3f, 1e3f, 1.0f};
        case Quantity::lights_position3: return {1e3f, 1e3f, 1e3f};
        case Quantity::lights_attenuation: return {1.0f, 0.0f, 0.0f};
        case Quantity::lights_constant: return {1.0f};
        default: return std::vector<float>(static_cast<std::size_t>(have), 0.0f);
      }
    }();
    while (s.data.size() / static_cast<std::size_t>(have) < elements) s.data.insert(s.data.end(), dark.begin(), dark.end());
  }
  // vec3 <-> vec4: the fourth is 1 for a colour or a point, 0 for a direction; or dropped
  const int want = e.gl_type == GL_FLOAT_VEC4 ? 4 : e.gl_type == GL_FLOAT_VEC3 ? 3 : have;
  if (want != have && (have == 3 || have == 4)) {
    std::vector<float> out;
    for (std::size_t i = 0; i + static_cast<std::size_t>(have) <= s.data.size(); i += static_cast<std::size_t>(have)) {
      for (int c = 0; c < want; ++c) out.push_back(c < have ? s.data[i + static_cast<std::size_t>(c)] : info->w);
    }
    s.data = std::move(out);
  }
  return s;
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
      case Quantity::texcoord: {
        // Any coordinates serve the white texture; these spread over [0, 1] by x and y
        const dvec3& p = m.positions[i];
        put(dvec4(0.5 + 0.5 * std::tanh(p.x), 0.5 + 0.5 * std::tanh(p.y), 0.0, 1.0));
        break;
      }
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
