// The catalogue of typical mistakes: each a variant of the reference, so that a student's image
// can be matched against what each mistake would have drawn (docs/grading.md).
#pragma once

#include <string>
#include <vector>

#include "shadecheck/reference/model.h"
#include "shadecheck/reference/raster.h"

namespace shadecheck::ref {

enum class Mistake {
  light_negated,             // l points away from the light
  ndotl_unclamped,           // max(n.l, 0) left out
  normal_not_renormalised,   // the interpolated normal used as it is
  model_matrix_for_normals,  // normals carried by the model matrix, not its inverse transpose
  specular_not_gated,        // a highlight where n.l <= 0
  half_vector_unnormalised,  // Blinn's l + v not normalised
  attenuation_on_ambient,    // the distance term scales the ambient term too
  phong_blinn_swapped,       // the other specular model
  view_reversed,             // v from the eye to the point
  reflect_sign,              // reflect(l, n) for reflect(-l, n)
  per_vertex_lighting,       // lit per vertex where per fragment is asked
  per_fragment_lighting,     // lit per fragment where per vertex is asked
  no_attenuation,            // the distance term left out
  no_specular,               // the specular term left out
  no_ambient,                // ambient (global and per light) left out
  normal_not_transformed,    // the object-space normal used as it is
  normal_not_normalised,     // the transformed normal never normalised (vertex or fragment)
  normal_as_point,           // (M vec4(n, 1)).xyz: the translation leaks into the normal
  position_not_transformed,  // the object-space position used for l and v
  light_vector_per_vertex,   // l = normalize(light - p) in the vertex shader, interpolated
  light_not_normalised,      // l = light - p used without normalize()
  point_light_as_direction,  // a point light's position used as a direction (w = 1 ignored)
  directional_as_point,      // a directional light's vector used as a position (w = 0 ignored)
  half_vector_from_unnormalised,  // h = normalize(L + E) of the unnormalised L and E
  half_lambert,              // 0.5 n.l + 0.5 (wrap lighting) for max(n.l, 0)
  ambient_without_base,      // the ambient term without the base colour
  diffuse_without_base,      // the diffuse term without the base colour
  base_colour_ignored,       // white for the base colour in both terms
  specular_tinted,           // the specular term multiplied by the base colour
  linear_distance_term,      // d where the distance term asks d^2
};

std::vector<Mistake> all_mistakes();
const char* mistake_name(Mistake m);         // "ndotl_unclamped"
const char* mistake_description(Mistake m);  // "n.l is not clamped at 0 (...)"
// What to change, in the shader's words: "clamp it: max(dot(normal, lightDirection), 0.0)"
const char* mistake_fix(Mistake m);

// Whether the mistake changes anything in this scene (a Blinn mistake in a Phong scene does not).
// `eye_space`: the shader works in eye space (profile icg), where the view matrix is part of
// what an untransformed normal or position misses.
bool mistake_applies(Mistake m, const Scene& s, bool eye_space = false);

// Whether a shader written for this scene's features (its terms, light kinds, frequency) could
// make the mistake, whatever the scene's numbers: a model-matrix mistake is possible in any lit
// scene, though it changes nothing where the model matrix is the identity. What an assignment
// author is warned about when no case shows it.
bool mistake_possible(Mistake m, const Scene& s);

// The image the mistake would have drawn (value only, no bands).
// `raw_normals`: the normals interpolated as they come from the normal matrix (RasterOptions).
Expected render_mistake(const Scene& s, Mistake m, bool eye_space = false, bool raw_normals = false);

// Whether the transformed normals differ in length (a non-uniform scale, or a mesh whose normals
// are not unit): then a shader's normal interpolation, normalised per vertex or not, shows.
bool normal_lengths_differ(const Scene& s);

// The kernel with one mistake in it, for mistakes inside the illumination equation.
Shade<double> illuminate_with(Mistake m, std::uint32_t mask, const LightingT<double>& L, const MaterialT<double>& mat,
                              const Vec3<double>& p, const Vec3<double>& n_raw, bool eye_space = false);

}  // namespace shadecheck::ref
