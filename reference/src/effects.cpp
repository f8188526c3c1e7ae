#include "shadecheck/reference/effects.h"

#include <glm/gtc/matrix_inverse.hpp>

namespace shadecheck::ref {

dmat3 normal_matrix(const dmat4& m) { return glm::inverseTranspose(dmat3(m)); }

const char* effect_name(Effect e) {
  switch (e) {
    case kAmbient: return "ambient";
    case kGlobalAmbient: return "global-ambient";
    case kDiffuse: return "diffuse";
    case kSpecular: return "specular";
    case kBlinn: return "blinn";
    case kDirectional: return "directional";
    case kPoint: return "point";
    case kAttenuation: return "attenuation";
    case kTwoSided: return "two-sided";
    case kPerFragment: return "per-fragment";
    case kVertexColor: return "vertex-color";
  }
  return "?";
}

std::string Effects::describe() const {
  std::string out;
  for (int i = 0; i < kEffectCount; ++i) {
    const auto e = static_cast<Effect>(1u << i);
    if (!has(e)) continue;
    if (!out.empty()) out += '+';
    out += effect_name(e);
  }
  if (!has(kPerFragment)) out += out.empty() ? "per-vertex" : "+per-vertex";
  out += ", " + std::to_string(light_count) + (light_count == 1 ? " light" : " lights");
  if (infinite_viewer) out += ", viewer at infinity";
  if (specular_ungated) out += ", specular not gated by n.l";
  if (per_light_attenuation) out += ", distance terms per light";
  return out;
}

namespace {
bool nonzero(const dvec3& v) { return v.x != 0.0 || v.y != 0.0 || v.z != 0.0; }
}  // namespace

Effects derive_effects(const Scene& scene) {
  Effects fx;
  fx.light_count = static_cast<int>(scene.lights.size());
  const bool vertex_color = scene.material.base_from_vertex;
  const bool ks = nonzero(scene.material.ks);
  for (const Light& l : scene.lights) {
    if (nonzero(l.ambient)) fx.mask |= kAmbient;
    if (nonzero(l.diffuse)) fx.mask |= kDiffuse;
    if (nonzero(l.specular) && ks) fx.mask |= kSpecular;
    fx.mask |= l.kind == LightKind::point ? kPoint : kDirectional;
  }
  if (nonzero(scene.global_ambient)) fx.mask |= kGlobalAmbient;
  if ((fx.mask & kSpecular) && scene.specular_model == SpecularModel::blinn) fx.mask |= kBlinn;
  bool own = false;
  for (const Light& l : scene.lights) own = own || (l.kind == LightKind::point && l.attenuation.enabled);
  if ((fx.mask & kPoint) && (scene.attenuation.enabled || own)) fx.mask |= kAttenuation;
  fx.per_light_attenuation = own;
  if (scene.two_sided) fx.mask |= kTwoSided;
  if (scene.frequency == Frequency::per_fragment) fx.mask |= kPerFragment;
  if (vertex_color) fx.mask |= kVertexColor;
  fx.infinite_viewer = scene.camera.infinite_viewer && (fx.mask & kSpecular);
  fx.specular_ungated = !scene.specular_gated && (fx.mask & kSpecular);
  return fx;
}

}  // namespace shadecheck::ref
