// The effect set of a scene: which parts of the model it calls for. Derived once from the
// Scene; the reference's kernel and the golden GLSL are specialised for exactly this set.
#pragma once

#include <cstdint>
#include <string>

#include "shadecheck/reference/scene.h"

namespace shadecheck::ref {

enum Effect : std::uint32_t {
  kAmbient = 1u << 0,        // per-light ambient L_ia
  kGlobalAmbient = 1u << 1,  // I_ga
  kDiffuse = 1u << 2,
  kSpecular = 1u << 3,
  kBlinn = 1u << 4,          // specular as (n.h)^alpha rather than (r.v)^alpha
  kDirectional = 1u << 5,
  kPoint = 1u << 6,
  kAttenuation = 1u << 7,
  kTwoSided = 1u << 8,
  kPerFragment = 1u << 9,
  kVertexColor = 1u << 10,
};
inline constexpr int kEffectCount = 11;

struct Effects {
  std::uint32_t mask = 0;
  int light_count = 0;
  bool infinite_viewer = false;  // the viewer at infinity (a specular scene only): VIEWER_INFINITE
  bool specular_ungated = false;       // specular_gate = "none" (a specular scene only): SPECULAR_UNGATED
  bool per_light_attenuation = false;  // a light with distance coefficients of its own: PER_LIGHT_ATTENUATION

  [[nodiscard]] bool has(Effect e) const { return (mask & e) != 0; }
  // "ambient+diffuse+directional+per-vertex+vertex-color, 1 light"
  [[nodiscard]] std::string describe() const;
};

const char* effect_name(Effect e);
Effects derive_effects(const Scene& scene);

}  // namespace shadecheck::ref
