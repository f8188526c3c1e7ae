// The illumination equation against values computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "shadecheck/reference/model.h"

namespace shadecheck::ref {
namespace {

using V = Vec3<double>;

// The kernel for `mask`, as the rasterizer picks it; light kinds are added from `lights`.
struct Fixture {
  std::uint32_t mask = kAmbient | kGlobalAmbient | kDiffuse | kSpecular;
  MaterialT<double> m;
  std::vector<LightT<double>> lights;
  V global{0.0};
  double a = 1, b = 0, c = 0;
  bool gated = true;
  Shade<double> at(V p, V n, V eye = V(0.0, 0.0, 10.0)) const {
    LightingT<double> L;
    L.gated = gated;
    L.lights = lights;
    L.global_ambient = global;
    L.eye = eye;
    L.att_a = a;
    L.att_b = b;
    L.att_c = c;
    std::uint32_t fx = mask;
    for (const auto& l : lights) fx |= l.point ? kPoint : kDirectional;
    return kernel_for<double>(fx)(L, m, p, n);
  }
};

LightT<double> directional(V dir, V diffuse, V specular = V(0.0), V ambient = V(0.0)) {
  LightT<double> l;
  l.direction = dir;
  l.diffuse = diffuse;
  l.specular = specular;
  l.ambient = ambient;
  return l;
}

// specular_gate = "none" (a renderer's declared variation): the highlight where l.n < 0 stays;
// the lecture's gate removes it
TEST(Model, TheUngatedSpecularKeepsTheHighlightOnTheUnlitSide) {
  Fixture f;
  f.mask = kSpecular;
  f.m.ks = V(1.0);
  f.m.shininess = 1.0;
  // The light just below the surface's horizon, the eye above it on the mirror side
  const V l = V(0.6, 0.0, -0.1) * (1.0 / std::sqrt(0.37));
  f.lights = {directional(l, V(0.0), V(1.0))};
  const V eye(-10.0, 0.0, 1.0);
  EXPECT_EQ(f.at(V(0.0), V(0.0, 0.0, 1.0), eye).specular.x, 0.0);
  f.gated = false;
  const double r_dot_v = [&] {
    const V r = reflect(-l, V(0.0, 0.0, 1.0));
    const V v = eye * (1.0 / std::sqrt(dot(eye, eye)));
    return dot(r, v);
  }();
  ASSERT_GT(r_dot_v, 0.0);
  EXPECT_NEAR(f.at(V(0.0), V(0.0, 0.0, 1.0), eye).specular.x, r_dot_v, 1e-15);
}

// A point light with distance coefficients of its own uses them, not the scene's
TEST(Model, ALightsOwnDistanceTermIsItsOwn) {
  Fixture f;
  f.mask = kDiffuse | kAttenuation;
  f.m.kd = V(1.0);
  LightT<double> own;
  own.point = true;
  own.position = V(0.0, 0.0, 2.0);
  own.diffuse = V(1.0);
  own.own_att = true;
  own.att_a = 1.0, own.att_b = 0.5, own.att_c = 0.25;
  f.lights = {own};
  f.a = 1.0, f.b = 0.0, f.c = 0.0;  // the scene's: none
  EXPECT_NEAR(f.at(V(0.0), V(0.0, 0.0, 1.0)).diffuse.x, 1.0 / (1.0 + 0.5 * 2.0 + 0.25 * 4.0), 1e-15);
  f.lights[0].own_att = false;
  EXPECT_NEAR(f.at(V(0.0), V(0.0, 0.0, 1.0)).diffuse.x, 1.0, 1e-15);
}

TEST(Model, LambertOnTheSeedCubeFrontFace) {
  // Lighted Cube: l = (0.5, 3, 4)/|.|, n = +z, red base, white light: R = 4/sqrt(25.25)
  Fixture f;
  f.m.ka = f.m.kd = V(1.0, 0.0, 0.0);
  const double len = std::sqrt(0.25 + 9.0 + 16.0);
  f.lights = {directional(V(0.5 / len, 3.0 / len, 4.0 / len), V(1.0))};
  const Shade<double> s = f.at(V(0.0), V(0.0, 0.0, 1.0));
  EXPECT_NEAR(s.total().x, 4.0 / len, 1e-15);
  EXPECT_EQ(s.total().y, 0.0);
  EXPECT_FALSE(s.undefined);
}

TEST(Model, DiffuseIsClampedAtZeroOnTheUnlitSide) {
  Fixture f;
  f.m.kd = V(1.0);
  f.global = V(0.2);
  f.m.ka = V(1.0);
  f.lights = {directional(V(0.0, 1.0, 0.0), V(1.0))};
  const Shade<double> s = f.at(V(0.0), V(0.0, -1.0, 0.0));
  EXPECT_EQ(s.diffuse.x, 0.0);
  EXPECT_DOUBLE_EQ(s.total().x, 0.2);  // ambient alone
}

TEST(Model, PhongHighlightAtMirrorDirection) {
  // n = +z, l = (0, 1, 1)/sqrt2, eye along the reflection r = (0, -1, 1)/sqrt2: r.v = 1
  Fixture f;
  f.m.ks = V(1.0);
  f.m.shininess = 20.0;
  f.mask &= ~std::uint32_t{kDiffuse};
  const double h = 1.0 / std::sqrt(2.0);
  f.lights = {directional(V(0.0, h, h), V(0.0), V(1.0))};
  const Shade<double> s = f.at(V(0.0), V(0.0, 0.0, 1.0), V(0.0, -5.0, 5.0));
  EXPECT_NEAR(s.specular.x, 1.0, 1e-12);
  // Off the mirror direction by 30 degrees of view: (cos 30)^20
  const Shade<double> off = f.at(V(0.0), V(0.0, 0.0, 1.0), V(0.0, 0.0, 5.0));
  EXPECT_NEAR(off.specular.x, std::pow(std::cos(M_PI / 4.0), 20.0), 1e-12);
}

TEST(Model, BlinnUsesTheHalfVector) {
  Fixture f;
  f.m.ks = V(1.0);
  f.m.shininess = 8.0;
  f.mask &= ~std::uint32_t{kDiffuse};
  f.mask |= kBlinn;
  f.lights = {directional(V(0.0, 0.0, 1.0), V(0.0), V(1.0))};
  // v = (1, 0, 1)/sqrt2, l = +z: h at 22.5 degrees from n
  const Shade<double> s = f.at(V(0.0), V(0.0, 0.0, 1.0), V(5.0, 0.0, 5.0));
  EXPECT_NEAR(s.specular.x, std::pow(std::cos(M_PI / 8.0), 8.0), 1e-12);
}

TEST(Model, NoHighlightWhereTheLightIsBehind) {
  Fixture f;
  f.m.ks = V(1.0);
  f.m.shininess = 1.0;
  f.mask |= kBlinn;
  // l slightly below the surface, v above: n.h > 0 but n.l < 0, so s = 0
  f.lights = {directional(V(0.0, 0.9999, -0.0141), V(0.0), V(1.0))};
  const Shade<double> s = f.at(V(0.0), V(0.0, 0.0, 1.0), V(0.0, 0.0, 5.0));
  EXPECT_EQ(s.specular.x, 0.0);
}

TEST(Model, DistanceTermScalesDiffuseAndSpecularNotAmbient) {
  Fixture f;
  f.m.ka = f.m.kd = V(1.0);
  f.mask |= kAttenuation;
  f.a = 1.0;
  f.b = 0.5;
  f.c = 0.25;
  LightT<double> l;
  l.point = true;
  l.position = V(0.0, 0.0, 2.0);
  l.diffuse = V(1.0);
  l.ambient = V(0.1);
  f.lights = {l};
  const Shade<double> s = f.at(V(0.0), V(0.0, 0.0, 1.0));
  EXPECT_DOUBLE_EQ(s.diffuse.x, 1.0 / (1.0 + 0.5 * 2.0 + 0.25 * 4.0));
  EXPECT_DOUBLE_EQ(s.ambient.x, 0.1);
}

TEST(Model, ZeroNormalIsUndefinedButFinite) {
  Fixture f;
  f.m.kd = V(1.0);
  f.lights = {directional(V(0.0, 0.0, 1.0), V(1.0))};
  const Shade<double> s = f.at(V(0.0), V(0.0));
  EXPECT_TRUE(s.undefined);
  EXPECT_TRUE(std::isfinite(s.total().x));
}

TEST(Model, PowOfZeroToTheZeroIsUndefined) {
  Fixture f;
  f.m.ks = V(1.0);
  f.m.shininess = 0.0;
  f.mask &= ~std::uint32_t{kDiffuse};
  const double h = 1.0 / std::sqrt(2.0);
  f.lights = {directional(V(0.0, h, h), V(0.0), V(1.0))};
  // r = (0, -h, h); v = (0, h, -h)... choose v exactly opposite r: r.v = -1 -> max(.,0) = 0
  const Shade<double> s = f.at(V(0.0), V(0.0, 0.0, 1.0), V(0.0, 5.0, -5.0));
  EXPECT_TRUE(s.undefined);
}

TEST(Model, GenericOverFloat) {
  MaterialT<float> m;
  m.kd = Vec3<float>(1.0f);
  LightingT<float> L;
  L.lights.resize(1);
  L.lights[0].direction = Vec3<float>(0.0f, 0.6f, 0.8f);
  L.lights[0].diffuse = Vec3<float>(1.0f);
  L.eye = Vec3<float>(0.0f, 0.0f, 5.0f);
  const Shade<float> s = illuminate<kDiffuse | kDirectional>(L, m, Vec3<float>(0.0f), Vec3<float>(0.0f, 0.0f, 2.0f));
  EXPECT_FLOAT_EQ(s.diffuse.x, 0.8f);
}

}  // namespace
}  // namespace shadecheck::ref
