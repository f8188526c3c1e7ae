// The scene: the single truth that both the reference and the GL side read.
// Plain data in double precision; world space throughout (MODEL.md "Quantities").
#pragma once

#include <cmath>

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace shadecheck::ref {

using glm::dmat3;
using glm::dmat4;
using glm::dvec3;
using glm::dvec4;

// A triangle list. `normals` and `colors` are per vertex; `colors` may be empty when the base
// colour comes from the material.
struct Mesh {
  std::string name;
  std::vector<dvec3> positions;
  std::vector<dvec3> normals;
  std::vector<dvec4> colors;
  std::vector<std::uint32_t> indices;
};

enum class LightKind { directional, point };

// One light: the rows of the slide's illumination matrix L_i.
struct Light {
  LightKind kind = LightKind::directional;
  dvec3 direction{0.0, 0.0, 1.0};  // unit, from the surface toward the light (directional)
  dvec3 position{0.0};             // world space (point)
  dvec3 ambient{0.0};              // L_ia
  dvec3 diffuse{0.0};              // L_id
  dvec3 specular{0.0};             // L_is
  // The light's own distance coefficients (case key [[light]] attenuation, as LearnOpenGL's
  // constant, linear, quadratic per light); not enabled: the scene's.
  struct Coefficients {
    bool enabled = false;
    double a = 1.0, b = 0.0, c = 0.0;
  } attenuation;
};

enum class SpecularModel { phong, blinn };
enum class Frequency { per_vertex, per_fragment };
enum class CullMode { none, back, front };

// The reflection matrix R_i and the shininess. Where `base_from_vertex` is set, the mesh's
// colour attribute serves as both k_a and k_d (the Lighted Cube's a_Color) and `ka`, `kd` are
// unused.
struct Material {
  bool base_from_vertex = false;
  dvec3 ka{0.0};
  dvec3 kd{0.0};
  dvec3 ks{0.0};
  double shininess = 1.0;  // alpha >= 0
  double alpha = 1.0;      // output alpha where the base colour is not a vertex attribute
};

// Distance term 1/(a + b d + c d^2); `enabled` false means f = 1 for every light.
struct Attenuation {
  bool enabled = false;
  double a = 1.0;
  double b = 0.0;
  double c = 0.0;
};

struct Camera {
  dmat4 view{1.0};
  dmat4 projection{1.0};
  dvec3 eye{0.0};  // world-space centre of projection (for v)
  bool orthographic = false;
  // The viewer (case key `viewer`): local (false), the view vector toward `eye` at every point;
  // at infinity (true), the one direction toward the viewer, as GL's non-local viewer, which
  // view_direction gives.
  bool infinite_viewer = false;
};

// The world-space unit vector toward a viewer at infinity: the camera's backward axis (the third
// row of the view matrix's rotation).
inline dvec3 view_direction(const Camera& c) {
  const dvec3 d(c.view[0][2], c.view[1][2], c.view[2][2]);
  return d / std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
}

struct Scene {
  Mesh mesh;
  dmat4 model{1.0};
  Camera camera;
  std::vector<Light> lights;
  Material material;
  dvec3 global_ambient{0.0};  // I_ga
  Attenuation attenuation;
  SpecularModel specular_model = SpecularModel::phong;
  // The lecture's specular term is zero wherever l.n <= 0 (MODEL.md); a case or an assignment may
  // declare the ungated form of a renderer that does not test it (specular_gate = "none").
  bool specular_gated = true;
  Frequency frequency = Frequency::per_vertex;
  bool two_sided = false;
  CullMode cull = CullMode::none;
  int width = 256;
  int height = 256;
  dvec4 clear_color{0.0, 0.0, 0.0, 1.0};
};

// A light's distance coefficients (a, b, c): its own, else the scene's, else none (1, 0, 0).
inline dvec3 distance_coefficients(const Scene& s, const Light& l) {
  if (l.attenuation.enabled) return {l.attenuation.a, l.attenuation.b, l.attenuation.c};
  if (s.attenuation.enabled) return {s.attenuation.a, s.attenuation.b, s.attenuation.c};
  return {1.0, 0.0, 0.0};
}

// transpose(inverse(upper-left 3x3 of m)): how normals are carried by m.
dmat3 normal_matrix(const dmat4& m);

}  // namespace shadecheck::ref
