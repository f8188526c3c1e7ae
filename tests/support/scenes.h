// Scenes the reference tests share: a sphere of one vertex colour, white specular k_s = 1, seen
// from `eye` on the y-up axis towards the origin. Callers add lights, distance terms, a model
// matrix.
#pragma once

#include <glm/gtc/matrix_transform.hpp>

#include "shadecheck/reference/mesh.h"
#include "shadecheck/reference/scene.h"

namespace shadecheck::ref::testing {

inline Scene lit_sphere(int stacks, int slices, dvec4 color, double shininess, Frequency f, dvec3 eye, double fovy,
                        int size) {
  Scene s;
  s.mesh = make_sphere(stacks, slices);
  set_uniform_color(s.mesh, color);
  s.material.base_from_vertex = true;
  s.material.ks = dvec3(1.0);
  s.material.shininess = shininess;
  s.frequency = f;
  s.global_ambient = dvec3(0.1);
  s.camera.eye = eye;
  s.camera.view = glm::lookAt(eye, dvec3(0.0), dvec3(0.0, 1.0, 0.0));
  s.camera.projection = glm::perspective(fovy, 1.0, 1.0, 20.0);
  s.width = s.height = size;
  return s;
}

}  // namespace shadecheck::ref::testing
