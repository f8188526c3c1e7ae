// Shader interface profiles (PROFILES.md): how the quantities of the model reach a shader's
// attributes and uniforms. The scene never changes with the profile; only its delivery does.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "shadecheck/reference/scene.h"

namespace shadecheck {

enum class Quantity {
  // attributes
  position, normal, color,
  // webgl-guide (world space)
  mvp_matrix, model_matrix, normal_matrix4, light_color, light_direction, light_position,
  ambient_light, specular_light, shininess, eye_position, attenuation,
  // icg (eye space)
  model_view_matrix, projection_matrix, normal_matrix3_eye, light_position_eye, ambient_product,
  diffuse_product, specular_product,
  // native (world space, any number of lights)
  normal_matrix3, material_ka, material_kd, material_ks, material_alpha, global_ambient, light_count,
  lights_position, lights_ambient, lights_diffuse, lights_specular, view_direction,
  // the Guide's chapter 7 matrices, apart (u_ViewMatrix, u_ProjMatrix, u_ViewProjMatrix)
  view_matrix, view_projection_matrix,
  // a user profile's [pin]: a mode uniform set to the profile's value (ProfileEntry::pin)
  pinned,
  // issue 16: what LearnOpenGL, engines and courses' own conventions add
  normal_matrix4_eye,    // transpose(inverse(view x model)), mat4
  base_color,            // one uniform colour serving as k_a and k_d (LearnOpenGL's objectColor)
  light_position4,       // world space, w = 1 a point light, w = 0 the unit direction toward it
  light_ray_direction,   // world space, the direction the light travels (LearnOpenGL's light.direction)
  light_specular,        // L_s alone (with material_ks beside it)
  light_constant, light_linear, light_quadratic,  // a, b, c of the one light's distance term
  lights_position3,      // per light: a point light's world-space position, vec3
  lights_attenuation,    // per light: (a, b, c)
  lights_constant, lights_linear, lights_quadratic,  // per light: a, b, c apart
  white_texture,         // a sampler2D bound to a 1x1 white texture (texture(...) = 1)
  texcoord,              // attribute: texture coordinates (the white texture makes them immaterial)
};

struct ProfileEntry {
  std::string name;
  Quantity quantity;
  bool attribute = false;
  unsigned gl_type = 0;   // GL_FLOAT_VEC4 etc. as declared by a conforming shader
  int components = 0;     // attributes: how many floats are supplied per vertex
  float w = 1.0f;         // attributes supplied with 4 components: the fourth
  std::string meaning;
  bool per_light = false;  // an array with one element per light (at least as many as the case has)
  std::vector<float> pin = {};  // Quantity::pinned: the value uploaded, whatever the case
};

// How a profile's shaders are to be read where the quantities do not say it themselves
// ([rules] of a profile file).
enum class Space { derived, world, eye };
enum class DefaultContext { derived, gles2, gles3, gl };

struct Profile {
  std::string name;
  std::string description;
  std::vector<ProfileEntry> entries;
  std::vector<std::pair<std::string, std::string>> aliases;  // alias -> canonical name
  Space space = Space::derived;        // derived: eye space where an eye-space quantity is mapped
  DefaultContext context = DefaultContext::derived;  // for shaders without a #version line
  std::string source;                  // the profile file (or "built in: profiles/NAME.toml")

  // The entry a declared name denotes (directly or through an alias); nullptr if unknown.
  // An element of an array of structs ("pointLights[2].position") finds the entry written with
  // empty brackets ("pointLights[].position"); `element` then gets its index.
  [[nodiscard]] const ProfileEntry* find(std::string_view declared, int* element = nullptr) const;
  [[nodiscard]] bool has(Quantity q) const;
  // Up to three known names of the same kind (attribute or uniform) closest to `declared`
  // (edit distance), for interface errors.
  [[nodiscard]] std::vector<std::string> nearest(std::string_view declared, bool attribute) const;
  // Whether the profile hands the shader eye-space inputs (a model-view matrix, an eye-space
  // normal matrix or light): the bands are then built from those, in the eye's frame.
  [[nodiscard]] bool eye_space() const;
};

// "webgl-guide" | "icg" | "learnopengl" (files in profiles/, built into the binary) | "native"
// (the golden shaders'), or a user profile loaded with load_profile_file; nullptr for an unknown
// name.
const Profile* builtin_profile(std::string_view name);
std::vector<std::string> builtin_profile_names();

// A user profile in a TOML file: names -> model quantities (docs/profiles.md), by name
// ("light_direction", "mvp_matrix", ...), each with the type and supply of that quantity unless
// the entry says another ({ quantity = "light_color", type = "vec4" }). Registers the profile
// (so builtin_profile finds it) and returns its name. Throws InputError naming the file and line.
std::string load_profile_file(const std::string& path);
// What a user's --profile names: a profile file (loaded, its registered name returned) or a
// built-in's name; InputError naming it when it is neither.
std::string resolve_profile(const std::string& name_or_file);
// The parse alone, from text already read (`path` names it in errors); registers nothing: what
// load_profile_file does before registering, and what the fuzz target drives.
Profile parse_profile_text(const std::string& text, const std::string& path);
const char* quantity_name(Quantity q);

// The value of a uniform quantity for a scene, as floats (matrices column-major), or the reason
// the case cannot supply it.
struct Supplied {
  std::vector<float> data;
  std::string why_not;  // non-empty: the case cannot supply this quantity
};
Supplied supply_uniform(Quantity q, const ref::Scene& scene);
// The same, shaped for the entry: a vec3 quantity declared vec4 gets w = 1 (a colour's alpha, a
// point's w), a vec4 one declared vec3 loses its fourth; per-light quantities beyond the case's
// lights, up to `elements`, are dark lights (no colour, a = 1, far away) so that a shader that
// loops over a fixed count adds nothing for them.
// `apart` (lights_apart, split_lights): the shader takes one directional light in single-light
// uniforms beside an array of point lights; the single ones get the case's directional light (or
// a dark one), the arrays its point lights.
struct LightsApart {
  ref::Scene points, directional;  // the case's scene with only those lights
};
Supplied supply_entry(const ProfileEntry& e, const ref::Scene& scene, std::size_t elements = 0,
                      const LightsApart* apart = nullptr);
// Whether a shader whose active uniforms are `active` takes its lights apart: a directional light
// in single-light uniforms (light_direction, light_ray_direction) and point lights in per-light
// arrays, as LearnOpenGL's Multiple Lights (dirLight, pointLights[]).
bool lights_apart(const Profile& profile, const std::vector<std::string>& active);
// The scene's lights split so, once per draw (not once per uniform).
LightsApart split_lights(const ref::Scene& scene);
// Floats per element of a quantity as the model gives it (3 for a vec3, 16 for a mat4).
int quantity_components(Quantity q);
// Quantities a profile file can name, and the names of their synonyms ("light_ambient" for
// ambient_light), for messages.
std::vector<std::string> quantity_names();

// Per-vertex data of an attribute quantity, `components` floats per vertex.
std::vector<float> supply_attribute(const ProfileEntry& e, const ref::Scene& scene);

const char* gl_type_name(unsigned gl_type);
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace shadecheck
