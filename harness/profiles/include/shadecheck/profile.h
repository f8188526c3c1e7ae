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

struct Profile {
  std::string name;
  std::string description;
  std::vector<ProfileEntry> entries;
  std::vector<std::pair<std::string, std::string>> aliases;  // alias -> canonical name

  // The entry a declared name denotes (directly or through an alias); nullptr if unknown.
  [[nodiscard]] const ProfileEntry* find(std::string_view declared) const;
  // Up to three known names of the same kind (attribute or uniform) closest to `declared`
  // (edit distance), for interface errors.
  [[nodiscard]] std::vector<std::string> nearest(std::string_view declared, bool attribute) const;
  // Whether the profile hands the shader eye-space inputs (a model-view matrix, an eye-space
  // normal matrix or light): the bands are then built from those, in the eye's frame.
  [[nodiscard]] bool eye_space() const;
};

// "webgl-guide" | "icg" | "native", or a user profile loaded with load_profile_file; nullptr for
// an unknown name.
const Profile* builtin_profile(std::string_view name);
std::vector<std::string> builtin_profile_names();

// A user profile in a TOML file: names -> model quantities (docs/profiles.md). The quantities are
// those of the built-in profiles, by name ("light_direction", "mvp_matrix", ...); each new name
// takes the type and the supply of the built-in entry of that quantity. Registers the profile
// (so builtin_profile finds it) and returns its name. Throws InputError naming the file and line.
std::string load_profile_file(const std::string& path);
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

// Per-vertex data of an attribute quantity, `components` floats per vertex.
std::vector<float> supply_attribute(const ProfileEntry& e, const ref::Scene& scene);

const char* gl_type_name(unsigned gl_type);
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace shadecheck
