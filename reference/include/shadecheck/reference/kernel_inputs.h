// The kernel's inputs taken from a scene, in any scalar: `in` maps each double of the scene to
// it (the identity for the reference's value, the binary32 input for a band, a broadcast for a
// SIMD vector).
#pragma once

#include <algorithm>

#include "shadecheck/reference/model.h"
#include "shadecheck/reference/scene.h"

namespace shadecheck::ref {

template <typename T, typename In>
MaterialT<T> material_for(const Scene& s, const Vec3<T>& color, In in) {
  const auto v3 = [&](const dvec3& v) { return Vec3<T>(in(v.x), in(v.y), in(v.z)); };
  MaterialT<T> m;
  if (s.material.base_from_vertex) {
    m.ka = m.kd = color;
  } else {
    m.ka = v3(s.material.ka);
    m.kd = v3(s.material.kd);
  }
  m.ks = v3(s.material.ks);
  m.shininess = in(s.material.shininess);
  return m;
}

// The same lights in another scalar, each value mapped by `f`.
template <typename U, typename T, typename F>
LightingT<U> convert_lighting(const LightingT<T>& from, F f) {
  const auto v3 = [&](const Vec3<T>& v) { return Vec3<U>(f(v.x), f(v.y), f(v.z)); };
  LightingT<U> L;
  for (const LightT<T>& l : from.lights) {
    LightT<U> t;
    t.point = l.point;
    t.direction = v3(l.direction);
    t.position = v3(l.position);
    t.ambient = v3(l.ambient);
    t.diffuse = v3(l.diffuse);
    t.specular = v3(l.specular);
    t.own_att = l.own_att;
    t.att_a = f(l.att_a);
    t.att_b = f(l.att_b);
    t.att_c = f(l.att_c);
    L.lights.push_back(t);
  }
  L.gated = from.gated;
  L.global_ambient = v3(from.global_ambient);
  L.eye = v3(from.eye);
  L.infinite_viewer = from.infinite_viewer;
  L.view_dir = v3(from.view_dir);
  L.att_a = f(from.att_a);
  L.att_b = f(from.att_b);
  L.att_c = f(from.att_c);
  return L;
}

// The scene's lights in the kernel's scalar. `in` maps a double of the scene to that scalar: the
// identity for the reference's double value, the binary32 value the GL receives for a band.
template <typename T, typename In>
LightingT<T> lighting_for(const Scene& s, In in) {
  LightingT<double> L;
  for (const Light& l : s.lights) {
    LightT<double> t;
    t.point = l.kind == LightKind::point;
    t.direction = {l.direction.x, l.direction.y, l.direction.z};
    t.position = {l.position.x, l.position.y, l.position.z};
    t.ambient = {l.ambient.x, l.ambient.y, l.ambient.z};
    t.diffuse = {l.diffuse.x, l.diffuse.y, l.diffuse.z};
    t.specular = {l.specular.x, l.specular.y, l.specular.z};
    if (l.attenuation.enabled) {
      t.own_att = true;
      t.att_a = l.attenuation.a, t.att_b = l.attenuation.b, t.att_c = l.attenuation.c;
    } else if (s.attenuation.enabled) {  // beside lights of their own: the scene's, per light
      t.att_a = s.attenuation.a, t.att_b = s.attenuation.b, t.att_c = s.attenuation.c;
    }
    t.own_att = t.own_att || std::any_of(s.lights.begin(), s.lights.end(), [](const Light& o) { return o.attenuation.enabled; });
    L.lights.push_back(t);
  }
  L.global_ambient = {s.global_ambient.x, s.global_ambient.y, s.global_ambient.z};
  L.eye = {s.camera.eye.x, s.camera.eye.y, s.camera.eye.z};
  L.infinite_viewer = s.camera.infinite_viewer;
  const dvec3 vd = s.camera.infinite_viewer ? view_direction(s.camera) : dvec3(0.0, 0.0, 1.0);
  L.view_dir = {vd.x, vd.y, vd.z};
  L.att_a = s.attenuation.a;
  L.att_b = s.attenuation.b;
  L.att_c = s.attenuation.c;
  L.gated = s.specular_gated;
  return convert_lighting<T>(L, in);
}

}  // namespace shadecheck::ref
