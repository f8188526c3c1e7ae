#include "shadecheck/reference/mistakes.h"

namespace shadecheck::ref {

std::vector<Mistake> all_mistakes() {
  return {Mistake::light_negated,        Mistake::ndotl_unclamped,         Mistake::normal_not_renormalised,
          Mistake::model_matrix_for_normals, Mistake::specular_not_gated,  Mistake::half_vector_unnormalised,
          Mistake::attenuation_on_ambient, Mistake::phong_blinn_swapped,   Mistake::view_reversed,
          Mistake::reflect_sign,         Mistake::per_vertex_lighting,     Mistake::per_fragment_lighting,
          Mistake::no_attenuation,       Mistake::no_specular,             Mistake::no_ambient};
}

const char* mistake_name(Mistake m) {
  switch (m) {
    case Mistake::light_negated: return "light_negated";
    case Mistake::ndotl_unclamped: return "ndotl_unclamped";
    case Mistake::normal_not_renormalised: return "normal_not_renormalised";
    case Mistake::model_matrix_for_normals: return "model_matrix_for_normals";
    case Mistake::specular_not_gated: return "specular_not_gated";
    case Mistake::half_vector_unnormalised: return "half_vector_unnormalised";
    case Mistake::attenuation_on_ambient: return "attenuation_on_ambient";
    case Mistake::phong_blinn_swapped: return "phong_blinn_swapped";
    case Mistake::view_reversed: return "view_reversed";
    case Mistake::reflect_sign: return "reflect_sign";
    case Mistake::per_vertex_lighting: return "per_vertex_lighting";
    case Mistake::per_fragment_lighting: return "per_fragment_lighting";
    case Mistake::no_attenuation: return "no_attenuation";
    case Mistake::no_specular: return "no_specular";
    case Mistake::no_ambient: return "no_ambient";
  }
  return "?";
}

const char* mistake_description(Mistake m) {
  switch (m) {
    case Mistake::light_negated: return "the light direction is negated (l points away from the light)";
    case Mistake::ndotl_unclamped: return "n.l is not clamped at 0 (max(dot(n, l), 0.0) left out)";
    case Mistake::normal_not_renormalised: return "the interpolated normal is not renormalised in the fragment shader";
    case Mistake::model_matrix_for_normals: return "normals are transformed by the model matrix instead of the normal matrix";
    case Mistake::specular_not_gated: return "the specular term is not gated by n.l > 0 (a highlight on the unlit side)";
    case Mistake::half_vector_unnormalised: return "the half vector l + v is not normalised";
    case Mistake::attenuation_on_ambient: return "the distance term is applied to the ambient term too";
    case Mistake::phong_blinn_swapped: return "Phong and Blinn are swapped (the other specular model)";
    case Mistake::view_reversed: return "the view vector is reversed (from the eye to the point)";
    case Mistake::reflect_sign: return "reflect(l, n) is used for reflect(-l, n)";
    case Mistake::per_vertex_lighting: return "lighting is computed per vertex where per fragment is asked";
    case Mistake::per_fragment_lighting: return "lighting is computed per fragment where per vertex is asked";
    case Mistake::no_attenuation: return "the distance term is left out";
    case Mistake::no_specular: return "the specular term is left out";
    case Mistake::no_ambient: return "the ambient term is left out";
  }
  return "?";
}

bool mistake_applies(Mistake m, const Scene& s) {
  const Effects fx = derive_effects(s);
  switch (m) {
    case Mistake::light_negated:
    case Mistake::ndotl_unclamped: return fx.has(kDiffuse) || fx.has(kSpecular);
    case Mistake::normal_not_renormalised: return fx.has(kPerFragment);
    case Mistake::model_matrix_for_normals: return normal_matrix(s.model) != dmat3(s.model);
    case Mistake::specular_not_gated:
    case Mistake::view_reversed:
    case Mistake::phong_blinn_swapped:
    case Mistake::no_specular: return fx.has(kSpecular);
    case Mistake::half_vector_unnormalised: return fx.has(kSpecular) && fx.has(kBlinn);
    case Mistake::reflect_sign: return fx.has(kSpecular) && !fx.has(kBlinn);
    case Mistake::attenuation_on_ambient: return fx.has(kAttenuation) && fx.has(kAmbient);
    case Mistake::per_vertex_lighting: return fx.has(kPerFragment);
    case Mistake::per_fragment_lighting: return !fx.has(kPerFragment);
    case Mistake::no_attenuation: return fx.has(kAttenuation);
    case Mistake::no_ambient: return fx.has(kAmbient) || fx.has(kGlobalAmbient);
  }
  return false;
}

Shade<double> illuminate_with(Mistake mk, std::uint32_t mask, const LightingT<double>& L, const MaterialT<double>& m,
                              const Vec3<double>& p, const Vec3<double>& n_raw) {
  using V = Vec3<double>;
  Shade<double> out;
  out.ambient = out.diffuse = out.specular = V(0.0);
  V n = n_raw, v;
  if (mk != Mistake::normal_not_renormalised && !normalize_checked(n_raw, n)) out.undefined = true;
  if (L.infinite_viewer) v = L.view_dir;
  else if (!normalize_checked(L.eye - p, v)) out.undefined = true;
  if (mk == Mistake::view_reversed) v = -v;
  const bool blinn = (mask & kBlinn) != 0;
  if (mask & kGlobalAmbient) out.ambient = m.ka * L.global_ambient;
  for (const LightT<double>& light : L.lights) {
    V l = light.direction;
    double f = 1.0;
    if (light.point) {
      const V to_light = light.position - p;
      if (!normalize_checked(to_light, l)) out.undefined = true;
      if ((mask & kAttenuation) && mk != Mistake::no_attenuation) {
        const double d = std::sqrt(dot(to_light, to_light));
        f = 1.0 / (L.att_a + L.att_b * d + L.att_c * d * d);
      }
    }
    if (mk == Mistake::light_negated) l = -l;
    if (mask & kAmbient) out.ambient += m.ka * light.ambient * (mk == Mistake::attenuation_on_ambient ? f : 1.0);
    const double ndotl = dot(l, n);
    const double lambert = mk == Mistake::ndotl_unclamped ? ndotl : max0(ndotl);
    if (mask & kDiffuse) out.diffuse += m.kd * light.diffuse * (lambert * f);
    if ((mask & kSpecular) && (ndotl > 0.0 || mk == Mistake::specular_not_gated)) {
      const bool use_blinn = mk == Mistake::phong_blinn_swapped ? !blinn : blinn;
      double base;
      if (use_blinn) {
        V h = l + v;
        if (mk != Mistake::half_vector_unnormalised && !normalize_checked(l + v, h)) out.undefined = true;
        base = max0(dot(n, h));
      } else {
        const V r = mk == Mistake::reflect_sign ? reflect(l, n) : reflect(-l, n);
        base = max0(dot(r, v));
      }
      out.specular += m.ks * light.specular * (pow_checked(base, m.shininess, out.undefined) * f);
    }
  }
  if (mk == Mistake::no_specular) out.specular = V(0.0);
  if (mk == Mistake::no_ambient) out.ambient = V(0.0);
  return out;
}

namespace {
// A plain kernel function per mistake and specular model, so the rasterizer can take it.
template <Mistake M, bool Blinn>
Shade<double> variant_kernel(const LightingT<double>& L, const MaterialT<double>& m, const Vec3<double>& p,
                             const Vec3<double>& n) {
  // Every term: those the scene does not use contribute zeros (a = 1, b = c = 0 without a
  // distance term)
  return illuminate_with(M, kAllEffects | (Blinn ? std::uint32_t{kBlinn} : 0u), L, m, p, n);
}
template <Mistake M> KernelFn<double> variant(bool blinn) {
  return blinn ? &variant_kernel<M, true> : &variant_kernel<M, false>;
}
}  // namespace

Expected render_mistake(const Scene& s, Mistake m) {
  Scene t = s;
  RasterOptions o;
  o.bands = false;
  const bool blinn = s.specular_model == SpecularModel::blinn;
  switch (m) {
    case Mistake::phong_blinn_swapped: t.specular_model = blinn ? SpecularModel::phong : SpecularModel::blinn; break;
    case Mistake::per_vertex_lighting: t.frequency = Frequency::per_vertex; break;
    case Mistake::per_fragment_lighting: t.frequency = Frequency::per_fragment; break;
    case Mistake::no_attenuation: t.attenuation.enabled = false; break;
    case Mistake::no_specular: t.material.ks = dvec3(0.0); break;
    case Mistake::no_ambient:
      t.global_ambient = dvec3(0.0);
      for (Light& l : t.lights) l.ambient = dvec3(0.0);
      break;
    case Mistake::model_matrix_for_normals: o.normals_by_model = true; break;
    case Mistake::light_negated: o.value_kernel = variant<Mistake::light_negated>(blinn); break;
    case Mistake::ndotl_unclamped: o.value_kernel = variant<Mistake::ndotl_unclamped>(blinn); break;
    case Mistake::normal_not_renormalised: o.value_kernel = variant<Mistake::normal_not_renormalised>(blinn); break;
    case Mistake::specular_not_gated: o.value_kernel = variant<Mistake::specular_not_gated>(blinn); break;
    case Mistake::half_vector_unnormalised: o.value_kernel = variant<Mistake::half_vector_unnormalised>(blinn); break;
    case Mistake::attenuation_on_ambient: o.value_kernel = variant<Mistake::attenuation_on_ambient>(blinn); break;
    case Mistake::view_reversed: o.value_kernel = variant<Mistake::view_reversed>(blinn); break;
    case Mistake::reflect_sign: o.value_kernel = variant<Mistake::reflect_sign>(blinn); break;
  }
  return render(t, o);
}

}  // namespace shadecheck::ref
