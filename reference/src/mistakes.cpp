#include "shadecheck/reference/mistakes.h"

#include <algorithm>
#include <cmath>

namespace shadecheck::ref {

namespace {
struct Entry {
  Mistake m;
  const char* name;
  const char* what;  // what is wrong
  const char* fix;   // what to change
};
// Every mistake of the catalogue, in the order they are tried and listed
const Entry kCatalogue[] = {
    {Mistake::light_negated, "light_negated", "the light direction is negated (l points away from the light)",
     "l must point from the surface toward the light: light position - surface position (or the light direction as given)"},
    {Mistake::ndotl_unclamped, "ndotl_unclamped", "n.l is not clamped at 0 (max(dot(n, l), 0.0) left out)",
     "clamp the cosine: max(dot(normal, lightDirection), 0.0)"},
    {Mistake::normal_not_renormalised, "normal_not_renormalised",
     "the interpolated normal is not renormalised in the fragment shader",
     "normalize() the normal in the fragment shader: interpolation shortens it"},
    {Mistake::model_matrix_for_normals, "model_matrix_for_normals",
     "normals are transformed by the model matrix instead of the normal matrix",
     "transform normals by the normal matrix, the inverse transpose of the model matrix"},
    {Mistake::specular_not_gated, "specular_not_gated",
     "the specular term is not gated by n.l > 0 (a highlight on the unlit side)",
     "add the specular term only where dot(normal, lightDirection) > 0.0"},
    {Mistake::half_vector_unnormalised, "half_vector_unnormalised", "the half vector l + v is not normalised",
     "normalize(l + v) before the dot product with the normal"},
    {Mistake::attenuation_on_ambient, "attenuation_on_ambient", "the distance term is applied to the ambient term too",
     "leave the ambient term out of the distance term: only diffuse and specular fall off"},
    {Mistake::phong_blinn_swapped, "phong_blinn_swapped", "Phong and Blinn are swapped (the other specular model)",
     "use the specular model the assignment asks for (Phong: reflect(-l, n).v; Blinn-Phong: n.h)"},
    {Mistake::view_reversed, "view_reversed", "the view vector is reversed (from the eye to the point)",
     "v must point from the surface toward the eye: eye position - surface position"},
    {Mistake::reflect_sign, "reflect_sign", "reflect(l, n) is used for reflect(-l, n)",
     "reflect() takes the incident vector, from the light to the surface: reflect(-l, n)"},
    {Mistake::per_vertex_lighting, "per_vertex_lighting", "lighting is computed per vertex where per fragment is asked",
     "compute the lighting in the fragment shader from the interpolated position and normal"},
    {Mistake::per_fragment_lighting, "per_fragment_lighting", "lighting is computed per fragment where per vertex is asked",
     "compute the lighting in the vertex shader and pass the colour on"},
    {Mistake::no_attenuation, "no_attenuation", "the distance term is left out",
     "multiply diffuse and specular by the distance term 1 / (a + b d + c d^2)"},
    {Mistake::no_specular, "no_specular", "the specular term is left out",
     "add the specular term: specular light x k_s x (r.v or n.h)^shininess"},
    {Mistake::no_ambient, "no_ambient", "the ambient term is left out", "add the ambient term: ambient light x base colour"},
    {Mistake::normal_not_transformed, "normal_not_transformed",
     "the normal is not transformed (the object-space normal is used)",
     "transform the normal by the normal matrix before lighting"},
    {Mistake::normal_not_normalised, "normal_not_normalised",
     "the normal is never normalised (not after the normal matrix, not in the fragment shader)",
     "normalize() the normal after the normal matrix, and again after interpolation"},
    {Mistake::normal_as_point, "normal_as_point",
     "the normal is transformed as a point (w = 1), so the model's translation leaks into it",
     "a normal is a direction: transform it with w = 0, by the normal matrix"},
    {Mistake::position_not_transformed, "position_not_transformed",
     "the surface position is not transformed by the model matrix before lighting",
     "light the world-space position: u_ModelMatrix * a_Position (or the model-view matrix in eye space)"},
    {Mistake::light_vector_per_vertex, "light_vector_per_vertex",
     "the light vector is normalised per vertex and interpolated",
     "pass the position to the fragment shader and compute normalize(light - position) there"},
    {Mistake::light_not_normalised, "light_not_normalised", "the light vector (light - position) is not normalised",
     "normalize(lightPosition - position) before the dot products"},
    {Mistake::point_light_as_direction, "point_light_as_direction",
     "the point light's position is used as a direction (the vector from the surface to it is never formed)",
     "the light vector of a point light is normalize(lightPosition - position)"},
    {Mistake::directional_as_point, "directional_as_point",
     "the directional light is treated as a point light (its direction used as a position)",
     "a directional light's vector is the direction itself, the same at every point"},
    {Mistake::half_vector_from_unnormalised, "half_vector_from_unnormalised",
     "the half vector is built from the unnormalised light and view vectors",
     "normalize the light and view vectors first, then normalize(l + v)"},
    {Mistake::half_lambert, "half_lambert", "wrap lighting (0.5 n.l + 0.5, half-Lambert) instead of max(n.l, 0)",
     "the diffuse factor is max(dot(normal, lightDirection), 0.0)"},
    {Mistake::ambient_without_base, "ambient_without_base", "the ambient term leaves out the base colour",
     "multiply the ambient light by the base colour (the vertex colour or k_a)"},
    {Mistake::diffuse_without_base, "diffuse_without_base", "the diffuse term leaves out the base colour",
     "multiply the diffuse term by the base colour (the vertex colour or k_d)"},
    {Mistake::base_colour_ignored, "base_colour_ignored",
     "the base colour is ignored (white in its place) in the ambient and the diffuse term",
     "use the vertex colour (a_Color) or the material's colour, not a constant"},
    {Mistake::specular_tinted, "specular_tinted", "the specular term is multiplied by the base colour",
     "the highlight has the light's specular colour times k_s, not the surface's base colour"},
    {Mistake::linear_distance_term, "linear_distance_term", "the distance term uses d where d^2 is asked",
     "the distance term is 1 / (a + b d + c d * d)"},
};
const Entry& entry(Mistake m) {
  for (const Entry& e : kCatalogue)
    if (e.m == m) return e;
  return kCatalogue[0];
}
}  // namespace

std::vector<Mistake> all_mistakes() {
  std::vector<Mistake> out;
  for (const Entry& e : kCatalogue) out.push_back(e.m);
  return out;
}
const char* mistake_name(Mistake m) { return entry(m).name; }
const char* mistake_description(Mistake m) { return entry(m).what; }
const char* mistake_fix(Mistake m) { return entry(m).fix; }

namespace {
// Whether the base colour (k_a, k_d, or the vertex colours standing for them) differs from white
bool base_not_white(const Scene& s) {
  const dvec3 white(1.0);
  if (!s.material.base_from_vertex) return s.material.ka != white || s.material.kd != white;
  for (const dvec4& c : s.mesh.colors)
    if (dvec3(c) != white) return true;
  return s.mesh.colors.size() < s.mesh.positions.size();
}
bool has_light(const Scene& s, bool point) {
  return std::any_of(s.lights.begin(), s.lights.end(), [&](const Light& l) { return (l.kind == LightKind::point) == point; });
}
bool translated(const dmat4& m) { return m[3][0] != 0.0 || m[3][1] != 0.0 || m[3][2] != 0.0; }
}  // namespace

bool mistake_applies(Mistake m, const Scene& s, bool eye_space) {
  const Effects fx = derive_effects(s);
  const bool lit = fx.has(kDiffuse) || fx.has(kSpecular);
  // What the shader's matrices carry a vertex by: the model matrix, or in eye space the view too
  const dmat4 carry = eye_space ? s.camera.view * s.model : s.model;
  switch (m) {
    case Mistake::light_negated:
    case Mistake::ndotl_unclamped: return lit;
    case Mistake::normal_not_renormalised: return fx.has(kPerFragment);
    case Mistake::model_matrix_for_normals: return lit && normal_matrix(s.model) != dmat3(s.model);
    case Mistake::normal_not_transformed: return lit && normal_matrix(carry) != dmat3(1.0);
    case Mistake::normal_as_point: return lit && translated(carry);
    case Mistake::normal_not_normalised: {
      // interpolation shortens it, or the normal matrix changes lengths
      const dmat3 nm = normal_matrix(s.model);
      const dmat3 g = glm::transpose(nm) * nm;
      double off = 0.0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) off = std::max(off, std::abs(g[i][j] - (i == j ? 1.0 : 0.0)));
      return lit && (fx.has(kPerFragment) || off > 1e-9);
    }
    case Mistake::position_not_transformed: return lit && (fx.has(kPoint) || fx.has(kSpecular)) && carry != dmat4(1.0);
    case Mistake::specular_not_gated: return fx.has(kSpecular) && s.specular_gated;
    case Mistake::view_reversed:
    case Mistake::phong_blinn_swapped:
    case Mistake::no_specular: return fx.has(kSpecular);
    case Mistake::half_vector_unnormalised: return fx.has(kSpecular) && fx.has(kBlinn);
    case Mistake::half_vector_from_unnormalised:
      return fx.has(kSpecular) && fx.has(kBlinn) && (fx.has(kPoint) || !fx.infinite_viewer);
    case Mistake::reflect_sign: return fx.has(kSpecular) && !fx.has(kBlinn);
    case Mistake::attenuation_on_ambient: return fx.has(kAttenuation) && fx.has(kAmbient);
    case Mistake::per_vertex_lighting: return fx.has(kPerFragment);
    case Mistake::per_fragment_lighting: return !fx.has(kPerFragment);
    case Mistake::no_attenuation: return fx.has(kAttenuation);
    case Mistake::linear_distance_term:
      return fx.has(kAttenuation) && (s.attenuation.c != 0.0 || std::any_of(s.lights.begin(), s.lights.end(), [](const Light& l) {
               return l.attenuation.enabled && l.attenuation.c != 0.0;
             }));
    case Mistake::no_ambient: return fx.has(kAmbient) || fx.has(kGlobalAmbient);
    case Mistake::light_vector_per_vertex: return lit && fx.has(kPerFragment) && has_light(s, true);
    case Mistake::light_not_normalised:
    case Mistake::point_light_as_direction: return lit && has_light(s, true);
    case Mistake::directional_as_point: return lit && has_light(s, false);
    case Mistake::half_lambert: return fx.has(kDiffuse);
    case Mistake::ambient_without_base: return (fx.has(kAmbient) || fx.has(kGlobalAmbient)) && base_not_white(s);
    case Mistake::diffuse_without_base:
    case Mistake::base_colour_ignored: return fx.has(kDiffuse) && base_not_white(s);
    case Mistake::specular_tinted: return fx.has(kSpecular) && base_not_white(s);
  }
  return false;
}

bool mistake_possible(Mistake m, const Scene& s) {
  const Effects fx = derive_effects(s);
  const bool lit = fx.has(kDiffuse) || fx.has(kSpecular);
  switch (m) {
    case Mistake::model_matrix_for_normals:
    case Mistake::normal_not_transformed:
    case Mistake::normal_as_point:
    case Mistake::normal_not_normalised: return lit;
    case Mistake::position_not_transformed: return lit && (fx.has(kPoint) || fx.has(kSpecular));
    case Mistake::ambient_without_base: return fx.has(kAmbient) || fx.has(kGlobalAmbient);
    case Mistake::diffuse_without_base:
    case Mistake::base_colour_ignored: return fx.has(kDiffuse);
    case Mistake::specular_tinted: return fx.has(kSpecular);
    case Mistake::linear_distance_term: return fx.has(kAttenuation);
    default: return mistake_applies(m, s);
  }
}

Shade<double> illuminate_with(Mistake mk, std::uint32_t mask, const LightingT<double>& L, const MaterialT<double>& m,
                              const Vec3<double>& p, const Vec3<double>& n_raw, bool eye_space) {
  using V = Vec3<double>;
  Shade<double> out;
  out.ambient = out.diffuse = out.specular = V(0.0);
  V n = n_raw, v;
  if (mk != Mistake::normal_not_renormalised && !normalize_checked(n_raw, n)) out.undefined = true;
  if (L.infinite_viewer) v = L.view_dir;
  else if (!normalize_checked(L.eye - p, v)) out.undefined = true;
  if (mk == Mistake::view_reversed) v = -v;
  const bool blinn = (mask & kBlinn) != 0;
  const V white(1.0);
  const V ka = mk == Mistake::ambient_without_base || mk == Mistake::base_colour_ignored ? white : m.ka;
  const V kd = mk == Mistake::diffuse_without_base || mk == Mistake::base_colour_ignored ? white : m.kd;
  const V ks = mk == Mistake::specular_tinted ? m.ks * m.kd : m.ks;
  if (mask & kGlobalAmbient) out.ambient = ka * L.global_ambient;
  for (const LightT<double>& light : L.lights) {
    V l = light.direction;
    V l_raw = l;  // before normalize(): what a shader that forgets it uses
    double f = 1.0;
    if (light.point) {
      const V to_light = light.position - p;
      l_raw = to_light;
      if (!normalize_checked(to_light, l)) out.undefined = true;
      // the position as the shader holds it, read as a direction: in eye space, from the eye
      if (mk == Mistake::point_light_as_direction &&
          !normalize_checked(eye_space ? light.position - L.eye : light.position, l))
        out.undefined = true;
      if ((mask & kAttenuation) && mk != Mistake::no_attenuation) {
        const double d = std::sqrt(dot(to_light, to_light));
        const double dd = mk == Mistake::linear_distance_term ? 1.0 : d;
        f = light.own_att ? 1.0 / (light.att_a + light.att_b * d + light.att_c * d * dd)
                          : 1.0 / (L.att_a + L.att_b * d + L.att_c * d * dd);
      }
    } else if (mk == Mistake::directional_as_point) {
      // the direction as the shader holds it, read as a position: in eye space, from the eye
      l_raw = (eye_space ? light.direction + L.eye : light.direction) - p;
      if (!normalize_checked(l_raw, l)) out.undefined = true;
    }
    if (mk == Mistake::light_not_normalised) l = l_raw;
    if (mk == Mistake::light_negated) l = -l;
    if (mask & kAmbient) out.ambient += ka * light.ambient * (mk == Mistake::attenuation_on_ambient ? f : 1.0);
    const double ndotl = dot(l, n);
    const double lambert = mk == Mistake::ndotl_unclamped ? ndotl
                           : mk == Mistake::half_lambert  ? 0.5 * ndotl + 0.5
                                                          : max0(ndotl);
    if (mask & kDiffuse) out.diffuse += kd * light.diffuse * (lambert * f);
    if ((mask & kSpecular) && (ndotl > 0.0 || !L.gated || mk == Mistake::specular_not_gated)) {
      const bool use_blinn = mk == Mistake::phong_blinn_swapped ? !blinn : blinn;
      double base;
      if (use_blinn) {
        const V sum = mk == Mistake::half_vector_from_unnormalised
                          ? l_raw + (L.infinite_viewer ? L.view_dir : L.eye - p)
                          : l + v;
        V h = sum;
        if (mk != Mistake::half_vector_unnormalised && !normalize_checked(sum, h)) out.undefined = true;
        base = max0(dot(n, h));
      } else {
        const V r = mk == Mistake::reflect_sign ? reflect(l, n) : reflect(-l, n);
        base = max0(dot(r, v));
      }
      out.specular += ks * light.specular * (pow_checked(base, m.shininess, out.undefined) * f);
    }
  }
  if (mk == Mistake::no_specular) out.specular = V(0.0);
  if (mk == Mistake::no_ambient) out.ambient = V(0.0);
  return out;
}

namespace {
// A plain kernel function per mistake and specular model, so the rasterizer can take it.
template <Mistake M, bool Blinn, bool Eye>
Shade<double> variant_kernel(const LightingT<double>& L, const MaterialT<double>& m, const Vec3<double>& p,
                             const Vec3<double>& n) {
  // Every term: those the scene does not use contribute zeros (a = 1, b = c = 0 without a
  // distance term)
  return illuminate_with(M, kAllEffects | (Blinn ? std::uint32_t{kBlinn} : 0u), L, m, p, n, Eye);
}
template <Mistake M> KernelFn<double> variant(bool blinn, bool eye) {
  if (eye) return blinn ? &variant_kernel<M, true, true> : &variant_kernel<M, false, true>;
  return blinn ? &variant_kernel<M, true, false> : &variant_kernel<M, false, false>;
}
}  // namespace

bool normal_lengths_differ(const Scene& s) {
  const dmat3 nm = normal_matrix(s.model);
  double lo = HUGE_VAL, hi = 0.0;
  for (const dvec3& n : s.mesh.normals) {
    const double len = glm::length(nm * n);
    lo = std::min(lo, len), hi = std::max(hi, len);
  }
  return hi > 0.0 && hi - lo > 1e-6 * hi;
}

Expected render_mistake(const Scene& s, Mistake m, bool eye_space, bool raw_normals) {
  Scene t = s;
  RasterOptions o;
  o.bands = false;
  o.eye_space = eye_space;
  o.raw_normals = raw_normals;
  const bool blinn = s.specular_model == SpecularModel::blinn;
  switch (m) {
    // A scene the correct shader would draw the same way
    case Mistake::phong_blinn_swapped: t.specular_model = blinn ? SpecularModel::phong : SpecularModel::blinn; break;
    case Mistake::per_vertex_lighting: t.frequency = Frequency::per_vertex; break;
    case Mistake::per_fragment_lighting: t.frequency = Frequency::per_fragment; break;
    case Mistake::no_attenuation:
      t.attenuation.enabled = false;
      for (Light& l : t.lights) l.attenuation.enabled = false;
      break;
    case Mistake::no_specular: t.material.ks = dvec3(0.0); break;
    case Mistake::no_ambient:
      t.global_ambient = dvec3(0.0);
      for (Light& l : t.lights) l.ambient = dvec3(0.0);
      break;
    // A wrong vertex stage
    case Mistake::model_matrix_for_normals: o.vertex_mistake = VertexMistake::normals_by_model; break;
    case Mistake::normal_not_transformed: o.vertex_mistake = VertexMistake::normals_untransformed; break;
    case Mistake::normal_as_point: o.vertex_mistake = VertexMistake::normals_as_points; break;
    case Mistake::position_not_transformed: o.vertex_mistake = VertexMistake::positions_untransformed; break;
    case Mistake::light_vector_per_vertex: o.vertex_mistake = VertexMistake::light_vector_per_vertex; break;
    case Mistake::normal_not_normalised:
      o.vertex_mistake = VertexMistake::normals_unnormalised;
      o.value_kernel = variant<Mistake::normal_not_renormalised>(blinn, eye_space);
      break;
    // A wrong illumination equation
#define SHADECHECK_KERNEL_MISTAKE(M) \
  case Mistake::M: o.value_kernel = variant<Mistake::M>(blinn, eye_space); break;
    SHADECHECK_KERNEL_MISTAKE(light_negated)
    SHADECHECK_KERNEL_MISTAKE(ndotl_unclamped)
    SHADECHECK_KERNEL_MISTAKE(normal_not_renormalised)
    SHADECHECK_KERNEL_MISTAKE(specular_not_gated)
    SHADECHECK_KERNEL_MISTAKE(half_vector_unnormalised)
    SHADECHECK_KERNEL_MISTAKE(attenuation_on_ambient)
    SHADECHECK_KERNEL_MISTAKE(view_reversed)
    SHADECHECK_KERNEL_MISTAKE(reflect_sign)
    SHADECHECK_KERNEL_MISTAKE(light_not_normalised)
    SHADECHECK_KERNEL_MISTAKE(point_light_as_direction)
    SHADECHECK_KERNEL_MISTAKE(directional_as_point)
    SHADECHECK_KERNEL_MISTAKE(half_vector_from_unnormalised)
    SHADECHECK_KERNEL_MISTAKE(half_lambert)
    SHADECHECK_KERNEL_MISTAKE(ambient_without_base)
    SHADECHECK_KERNEL_MISTAKE(diffuse_without_base)
    SHADECHECK_KERNEL_MISTAKE(base_colour_ignored)
    SHADECHECK_KERNEL_MISTAKE(specular_tinted)
    SHADECHECK_KERNEL_MISTAKE(linear_distance_term)
#undef SHADECHECK_KERNEL_MISTAKE
  }
  return render(t, o);
}

}  // namespace shadecheck::ref
