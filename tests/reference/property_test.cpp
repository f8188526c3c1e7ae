// Seeded property tests of the reference near every singularity of the model: the terminator
// (n.l = 0), the specular base (r.v = 0, n.h = 0), l = -v, tiny normals, a light at distance ~0,
// extreme shininess. For each random point: the double kernel is finite and within [0, the sum
// of the light terms]; the 128-bit MPFR oracle and the binary32 kernel lie inside the band;
// double agrees with the oracle; and where no branch of the model is crossed, a small step moves the result a little.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shadecheck/reference/band.h"
#include "shadecheck/reference/model.h"
#include "shadecheck/reference/mpfr_real.h"

namespace shadecheck::ref {
namespace {

using V = Vec3<double>;
V unit(V v) { return v * (1.0 / std::sqrt(dot(v, v))); }
V f32(V v) { return {double(float(v.x)), double(float(v.y)), double(float(v.z))}; }
double f32(double x) { return double(float(x)); }

// A scene point: one light, the material, the view; all inputs binary32 values.
struct Point {
  std::uint32_t mask = 0;
  bool point_light = false;
  V light_dir{0, 0, 1}, light_pos{0, 0, 1};
  V La{0.1}, Ld{0.8}, Ls{1.0}, Iga{0.05};
  V ka{0.3}, kd{0.7}, ks{0.9};
  double alpha = 16.0;
  double a = 1.0, b = 0.0, c = 0.0;
  V p{0.0}, n{0, 0, 1}, eye{0, 0, 5};
};

template <typename T, typename In> Shade<T> eval(const Point& q, In in) {
  const auto v3 = [&](const V& v) { return Vec3<T>(in(v.x), in(v.y), in(v.z)); };
  LightingT<T> L;
  LightT<T> l;
  l.point = q.point_light;
  l.direction = v3(q.light_dir);
  l.position = v3(q.light_pos);
  l.ambient = v3(q.La);
  l.diffuse = v3(q.Ld);
  l.specular = v3(q.Ls);
  L.lights = {l};
  L.global_ambient = v3(q.Iga);
  L.eye = v3(q.eye);
  L.att_a = in(q.a);
  L.att_b = in(q.b);
  L.att_c = in(q.c);
  MaterialT<T> m{v3(q.ka), v3(q.kd), v3(q.ks), in(q.alpha)};
  return kernel_for<T>(q.mask)(L, m, v3(q.p), v3(q.n));
}

Shade<double> value(const Point& q) { return eval<double>(q, [](double x) { return x; }); }
Shade<MpReal> oracle(const Point& q) { return eval<MpReal>(q, [](double x) { return MpReal(x); }); }
Shade<HighpBand> band(const Point& q) { return eval<HighpBand>(q, [](double x) { return HighpBand(x); }); }

// The largest value the model can give: every term at full strength.
double bound(const Point& q, int c) {
  double f = 1.0;
  if (q.point_light && (q.mask & kAttenuation)) {
    const V d = q.light_pos - q.p;
    const double dist = std::sqrt(dot(d, d));
    f = 1.0 / (q.a + q.b * dist + q.c * dist * dist);
  }
  const auto ch = [c](const V& v) { return c == 0 ? v.x : c == 1 ? v.y : v.z; };
  return ch(q.ka) * (ch(q.La) + ch(q.Iga)) + f * (ch(q.kd) * ch(q.Ld) + ch(q.ks) * ch(q.Ls));
}

void check(const Point& q, const char* family, int i) {
  SCOPED_TRACE(::testing::Message() << family << " #" << i);
  const Shade<double> s = value(q);
  const V t = s.total();
  for (int c = 0; c < 3; ++c) {
    const double v = c == 0 ? t.x : c == 1 ? t.y : t.z;
    ASSERT_TRUE(std::isfinite(v));
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, bound(q, c) * (1.0 + 1e-12) + 1e-300);
  }
  if (s.undefined) return;  // the oracle need not agree where the spec leaves the value open
  const Shade<MpReal> o = oracle(q);
  const Shade<HighpBand> b = band(q);
  const double exact[3] = {o.total().x.to_double(), o.total().y.to_double(), o.total().z.to_double()};
  // What a binary32 implementation computes, from the same inputs
  const Vec3<float> fl = eval<float>(q, [](double x) { return static_cast<float>(x); }).total();
  const double single[3] = {fl.x, fl.y, fl.z};
  const HighpBand bb[3] = {b.total().x, b.total().y, b.total().z};
  for (int c = 0; c < 3; ++c) {
    const double v = c == 0 ? t.x : c == 1 ? t.y : t.z;
    if (!b.undefined && !bb[c].undef) {
      EXPECT_TRUE(bb[c].contains(exact[c])) << exact[c] << " not in [" << bb[c].lo << ", " << bb[c].hi << "]";
      EXPECT_TRUE(bb[c].contains(single[c])) << "binary32 " << single[c] << " not in [" << bb[c].lo << ", " << bb[c].hi << "]";
    }
    EXPECT_NEAR(v, exact[c], 1e-9 * (1.0 + std::abs(exact[c])));
  }
}

constexpr std::uint32_t kPhongAll = kAmbient | kGlobalAmbient | kDiffuse | kSpecular | kDirectional;

TEST(Property, NearTheTerminator) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-12.0, -3.0);
  for (int i = 0; i < 2000; ++i) {
    Point q;
    q.mask = kPhongAll | (i % 2 ? std::uint32_t{kBlinn} : 0u);
    q.n = f32(unit(V(u(rng), u(rng), 1.0)));
    // l = cos(t) * tangent + eps * n, eps of either sign down to 1e-12
    const V tangent = unit(V(q.n.z, 0.0, -q.n.x));
    const double eps = (i % 3 ? 1.0 : -1.0) * std::pow(10.0, e(rng));
    q.light_dir = f32(unit(tangent + q.n * eps));
    q.alpha = 1.0 + 100.0 * (u(rng) + 1.0);
    check(q, "terminator", i);
  }
}

TEST(Property, NearTheSpecularBaseZeroAndOppositeVectors) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-10.0, -2.0);
  for (int i = 0; i < 2000; ++i) {
    Point q;
    q.mask = kPhongAll | (i % 2 ? std::uint32_t{kBlinn} : 0u);
    // Light almost straight opposite the view (l = -v, up to 1e-10) on a normal facing away
    const double eps = std::pow(10.0, e(rng));
    q.n = V(0.0, 0.0, -1.0);
    q.light_dir = f32(unit(V(eps * u(rng), eps * u(rng), -1.0)));
    q.p = f32(V(0.1 * u(rng), 0.1 * u(rng), 0.0));
    q.alpha = 0.5 + 50.0 * (u(rng) + 1.0);
    check(q, "opposite", i);
  }
}

TEST(Property, TinyNormalsAndNearLights) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-6.0, -2.0), en(-19.0, -1.0);
  for (int i = 0; i < 2000; ++i) {
    Point q;
    q.mask = kAmbient | kDiffuse | kSpecular | kPoint | kAttenuation;
    q.point_light = true;
    q.n = f32(unit(V(u(rng), u(rng), 1.0)) * std::pow(10.0, en(rng)));  // length 1e-19 .. 0.1
    q.light_pos = f32(q.p + unit(V(u(rng), u(rng), 1.0)) * std::pow(10.0, e(rng)));  // d = 1e-6 .. 1e-2
    q.a = f32(std::pow(10.0, e(rng)));
    q.b = 0.0;
    q.c = 1.0;
    check(q, "near light", i);
  }
}

TEST(Property, ExtremeShininess) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double alphas[] = {0.0, 1e-6, 0.5, 1.0, 1e3, 1e4, 1e6};
  for (int i = 0; i < 2100; ++i) {
    Point q;
    q.mask = kPhongAll | (i % 2 ? std::uint32_t{kBlinn} : 0u);
    q.alpha = alphas[i % 7];
    q.n = f32(unit(V(0.3 * u(rng), 0.3 * u(rng), 1.0)));
    q.light_dir = f32(unit(V(u(rng), u(rng), 1.0)));
    q.p = f32(V(u(rng), u(rng), 0.0));
    check(q, "shininess", i);
  }
}

// Where no branch is crossed (the signs of n.l and of the specular base stay), the model is
// smooth: a step of 1e-7 in the position moves the result by little.
TEST(Property, ContinuousWhereTheModelIs) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    Point q;
    q.mask = kPhongAll | kPoint | kAttenuation | (i % 2 ? std::uint32_t{kBlinn} : 0u);
    q.point_light = true;
    q.light_pos = V(2.0 * u(rng), 2.0 * u(rng), 1.0 + u(rng) + 1.0);
    q.b = 0.1;
    q.c = 0.05;
    q.alpha = 1.0 + 30.0 * (u(rng) + 1.0);
    q.n = unit(V(0.5 * u(rng), 0.5 * u(rng), 1.0));
    q.p = V(u(rng), u(rng), 0.0);
    Point r = q;
    r.p = q.p + V(u(rng), u(rng), u(rng)) * 1e-7;
    const auto signs = [](const Point& x) {
      const V l = unit(x.light_pos - x.p), v = unit(x.eye - x.p), n = unit(x.n);
      const double nl = dot(n, l);
      const double base = (x.mask & kBlinn) ? dot(n, unit(l + v)) : dot(n * (2.0 * nl) - l, v);
      return std::pair(nl > 1e-6 ? 1 : nl < -1e-6 ? -1 : 0, base > 1e-6 ? 1 : base < -1e-6 ? -1 : 0);
    };
    const auto sq = signs(q), sr = signs(r);
    if (sq != sr || sq.first == 0 || sq.second == 0) continue;
    ++checked;
    const V a = value(q).total(), b = value(r).total();
    EXPECT_LT(std::abs(a.x - b.x) + std::abs(a.y - b.y) + std::abs(a.z - b.z), 1e-7 * 1e3 * (1.0 + q.alpha));
  }
  EXPECT_GT(checked, 2000);
}

}  // namespace
}  // namespace shadecheck::ref
