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
};

std::vector<Mistake> all_mistakes();
const char* mistake_name(Mistake m);         // "ndotl_unclamped"
const char* mistake_description(Mistake m);  // "n.l not clamped at 0"

// Whether the mistake changes anything in this scene (a Blinn mistake in a Phong scene does not).
bool mistake_applies(Mistake m, const Scene& s);

// The image the mistake would have drawn (value only, no bands).
Expected render_mistake(const Scene& s, Mistake m);

// The kernel with one mistake in it, for mistakes inside the illumination equation.
Shade<double> illuminate_with(Mistake m, std::uint32_t mask, const LightingT<double>& L, const MaterialT<double>& mat,
                              const Vec3<double>& p, const Vec3<double>& n_raw);

}  // namespace shadecheck::ref
