// The band type against binary32 arithmetic: whatever float computes must lie inside the band,
// and the band must stay narrow. Seeded random inputs, so a failure reproduces.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "scenes.h"
#include "shadecheck/reference/band.h"
#include "shadecheck/reference/kernel_inputs.h"
#include "shadecheck/reference/mesh.h"
#include "shadecheck/reference/raster.h"

#include <glm/gtc/matrix_transform.hpp>

namespace shadecheck::ref {
namespace {

using B = HighpBand;

template <typename T> Vec3<T> v3(float x, float y, float z) { return {T(x), T(y), T(z)}; }

TEST(Band, Ulp32IsTheSpacingOfFloats) {
  EXPECT_EQ(ulp32(1.0), std::ldexp(1.0, -23));
  EXPECT_EQ(ulp32(1.5), std::ldexp(1.0, -23));
  EXPECT_EQ(ulp32(0.75), std::ldexp(1.0, -24));
  EXPECT_EQ(ulp32(1e-40), 0x1p-149);
}

// ulp32 reads the exponent bits; it must give what frexp and ldexp give, over the whole range
TEST(Band, Ulp32FromTheExponentBitsIsFrexpsAnswer) {
  const auto by_frexp = [](double m) {
    if (!(m >= kMinNormal32)) return 0x1p-149;
    int e = 0;
    std::frexp(m, &e);
    return std::ldexp(1.0, e - 24);
  };
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> mant(0.5, 1.0);
  std::uniform_int_distribution<int> ex(-130, 1023);
  for (int i = 0; i < 200000; ++i) {
    const double m = std::ldexp(mant(rng), ex(rng));
    ASSERT_EQ(ulp32(m), by_frexp(m)) << m;
  }
  for (const double m : {0.0, -1.0, kMinNormal32, std::nextafter(kMinNormal32, 0.0), 1.0, std::nextafter(1.0, 0.0), 0x1p127,
                         3.4e38, 1.7976931348623157e308, HUGE_VAL, std::nan("")})
    EXPECT_EQ(ulp32(m), by_frexp(m)) << m;
}

TEST(Band, ArithmeticContainsTheFloatResult) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> d(-10.0f, 10.0f);
  for (int i = 0; i < 20000; ++i) {
    const float a = d(rng), b = d(rng), c = d(rng);
    const B A(a), Bb(b), C(c);
    EXPECT_TRUE((A + Bb).contains(a + b));
    EXPECT_TRUE((A - Bb).contains(a - b));
    EXPECT_TRUE((A * Bb).contains(a * b));
    EXPECT_TRUE((A * Bb + C).contains(std::fma(a, b, c)));  // fused or not
    if (std::abs(b) > 1e-3f) {
      EXPECT_TRUE((A / Bb).contains(a / b));
    }
    const float x = std::abs(a) + 1e-3f;
    EXPECT_TRUE(inversesqrt(B(x)).contains(1.0f / std::sqrt(x)));
    EXPECT_TRUE(sqrt(B(x)).contains(std::sqrt(x)));
    // Widths: a few ULPs of the result
    EXPECT_LE((A * Bb).width(), 4.0 * ulp32(std::abs(static_cast<double>(a) * static_cast<double>(b))) + 1e-37);
  }
}

TEST(Band, PowContainsTheFloatPowAndExp2OfLog2) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> base(0.0f, 1.0f), expo(0.5f, 200.0f);
  for (int i = 0; i < 20000; ++i) {
    const float x = base(rng), y = expo(rng);
    bool undefined = false;
    const B p = pow_checked(B(x), B(y), undefined);
    EXPECT_FALSE(undefined);
    EXPECT_TRUE(p.contains(std::pow(x, y))) << x << "^" << y << " in [" << p.lo << ", " << p.hi << "]";
    EXPECT_TRUE(p.contains(std::exp2(y * std::log2(x)))) << x << "^" << y;
  }
  bool undefined = false;
  pow_checked(B(0.0), B(0.0), undefined);
  EXPECT_TRUE(undefined);  // pow(0, 0) is undefined in GLSL
}

TEST(Band, SpecularGateAllowsBothSidesWhereNdotLMayBeEitherSign) {
  const B straddle(-1e-7, 1e-7);
  const Vec3<B> v = where_positive(straddle, [] { return Vec3<B>(B(0.5)); });
  EXPECT_TRUE(v.x.contains(0.0));
  EXPECT_TRUE(v.x.contains(0.5));
  const Vec3<B> off = where_positive(B(-1e-3, -1e-4), [] { return Vec3<B>(B(0.5)); });
  EXPECT_EQ(off.x.hi, 0.0);
  const Vec3<B> on = where_positive(B(1e-4, 1e-3), [] { return Vec3<B>(B(0.5)); });
  EXPECT_FALSE(on.x.contains(0.0));
}

TEST(Band, NormalizeOfATinyVectorIsUndefined) {
  Vec3<B> out;
  EXPECT_FALSE(normalize_checked(Vec3<B>(B(1e-20)), out));
  EXPECT_TRUE(out.x.undef);
  EXPECT_TRUE(normalize_checked(v3<B>(0.0f, 0.6f, 0.8f), out));
  EXPECT_TRUE(out.z.contains(0.8));
}

// The whole kernel: float evaluation of random points inside the band evaluation, for every
// effect combination of one light of each kind.
TEST(Band, KernelContainsTheFloatKernel) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), c01(0.0f, 1.0f);
  const std::uint32_t masks[] = {
      kDiffuse | kDirectional,
      kAmbient | kGlobalAmbient | kDiffuse | kSpecular | kDirectional,
      kDiffuse | kSpecular | kBlinn | kPoint | kAttenuation,
      kAllEffects,
      kAllEffects | kBlinn,
  };
  for (std::uint32_t mask : masks) {
    for (int i = 0; i < 2000; ++i) {
      const auto rnd3 = [&] { return Vec3<float>(u(rng), u(rng), u(rng)); };
      const auto col3 = [&] { return Vec3<float>(c01(rng), c01(rng), c01(rng)); };
      LightingT<float> Lf;
      LightT<float> dir, pt;
      Vec3<float> d = rnd3();
      const float len = std::sqrt(dot(d, d)) + 1e-3f;
      dir.direction = d * (1.0f / len);
      dir.ambient = col3();
      dir.diffuse = col3();
      dir.specular = col3();
      pt.point = true;
      pt.position = rnd3() * 4.0f + Vec3<float>(0.0f, 0.0f, 3.0f);
      pt.ambient = col3();
      pt.diffuse = col3();
      pt.specular = col3();
      if (mask & kDirectional) Lf.lights.push_back(dir);
      if (mask & kPoint) Lf.lights.push_back(pt);
      Lf.global_ambient = col3();
      Lf.eye = rnd3() * 2.0f + Vec3<float>(0.0f, 0.0f, 6.0f);
      Lf.att_a = 1.0f;
      Lf.att_b = c01(rng);
      Lf.att_c = c01(rng);
      MaterialT<float> mf{col3(), col3(), col3(), 1.0f + 60.0f * c01(rng)};
      const Vec3<float> p = rnd3(), n = rnd3();
      // The same inputs as bands (points)
      const auto b3 = [](const Vec3<float>& x) { return Vec3<B>(B(x.x), B(x.y), B(x.z)); };
      const LightingT<B> Lb = convert_lighting<B>(Lf, [](float x) { return B(x); });
      const MaterialT<B> mb{b3(mf.ka), b3(mf.kd), b3(mf.ks), B(mf.shininess)};
      const Shade<float> sf = kernel_for<float>(mask)(Lf, mf, p, n);
      const Shade<B> sb = kernel_for<B>(mask)(Lb, mb, b3(p), b3(n));
      if (sb.undefined) continue;
      const Vec3<float> tf = sf.total();
      const Vec3<B> tb = sb.total();
      EXPECT_TRUE(tb.x.contains(tf.x) && tb.y.contains(tf.y) && tb.z.contains(tf.z))
          << "mask " << mask << " point " << i << ": " << tf.x << " not in [" << tb.x.lo << ", " << tb.x.hi << "]";
      // Narrow away from the specular gate's branch point (n.l near 0) and the pow's steep side
      bool near_branch = false;
      for (const auto& l : Lf.lights) {
        Vec3<float> ln = l.direction, nn;
        if (l.point) normalize_checked(l.position - p, ln);
        normalize_checked(n, nn);
        near_branch = near_branch || std::abs(dot(ln, nn)) < 0.05f;
      }
      if (!near_branch && !(mask & kSpecular)) {
        EXPECT_LT(tb.x.width(), 1e-5) << "mask " << mask << " point " << i;
      }
    }
  }
}

// On a rendered scene: the tight band holds the reference's value and sits inside the loose one.
TEST(Band, RenderedBandsHoldTheValueAndNest) {
  Scene s = testing::lit_sphere(12, 24, dvec4(0.6, 0.3, 0.9, 1.0), 20.0, Frequency::per_fragment, dvec3(0.0, 0.0, 4.0),
                                0.7, 96);
  Light l;
  l.kind = LightKind::point;
  l.position = dvec3(2.0, 3.0, 4.0);
  l.diffuse = l.specular = dvec3(1.0);
  s.lights = {l};
  const Expected ex = render(s);
  std::size_t full = 0;
  double width_sum = 0.0;
  for (std::size_t i = 0; i < ex.coverage.size(); ++i) {
    if (ex.coverage[i] != Coverage::full || ex.undefined[i]) continue;
    ++full;
    for (std::size_t c = 0; c < 4; ++c) {
      const std::size_t k = 4 * i + c;
      EXPECT_LE(ex.lo[k], ex.value[k]) << i;
      EXPECT_GE(ex.hi[k], ex.value[k]) << i;
      EXPECT_LE(ex.loose_lo[k], ex.lo[k]);
      EXPECT_GE(ex.loose_hi[k], ex.hi[k]);
      width_sum += ex.hi[k] - ex.lo[k];
    }
  }
  EXPECT_GT(full, 3000u);
  // Mostly the interpolation's uncertainty, amplified by the power 20 of the highlight
  EXPECT_LT(width_sum / (4.0 * static_cast<double>(full)), 2e-4);
  // Without bands, the value alone
  RasterOptions off;
  off.bands = false;
  const Expected plain = render(s, off);
  EXPECT_EQ(plain.value, ex.value);
}

}  // namespace
}  // namespace shadecheck::ref

namespace shadecheck::ref {
namespace {

// An adversarial conforming implementation: every operation's exact result moved by up to the
// ULPs HighpRules allows it (+ - *: 1, inversesqrt: 2), in a random direction.
struct Adversary {
  std::mt19937 rng{777};
  double off(double x, double ulps) {
    std::uniform_real_distribution<double> u(-ulps, ulps);
    return x + u(rng) * ulp32(std::abs(x));
  }
  double dot(const double a[3], const double b[3]) {
    double s = off(a[0] * b[0], 1.0);
    s = off(s + off(a[1] * b[1], 1.0), 1.0);
    return off(s + off(a[2] * b[2], 1.0), 1.0);
  }
  void normalize(const double x[3], double out[3]) {
    const double s = off(1.0 / std::sqrt(dot(x, x)), 2.0);
    for (int k = 0; k < 3; ++k) out[k] = off(x[k] * s, 1.0);
  }
  void reflect(const double i[3], const double n[3], double out[3]) {
    const double d = 2.0 * dot(n, i);
    for (int k = 0; k < 3; ++k) out[k] = off(i[k] - off(n[k] * d, 1.0), 1.0);
  }
};

// Unit vectors carry their length and direction (band.h): the dot of two is bounded by the angle
// between them, so near alignment it is second order in their direction errors, and every value
// a conforming implementation computes from inputs in the boxes still lies inside.
// The marks' bounds for small angles (band.h: asin_up, angle_up, cos_range) against the C
// library's functions in long double: each holds the true range, and is at most what its comment
// says wider. Angles are set between two vectors on purpose at the radius, at half and one and a
// half radii, and as far from pi, where the range reaches 1 or -1 or nearly does.
TEST(Band, SmallAngleBoundsHoldTheAnglesAndCosinesTheyReplace) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int ranges = 0, fallbacks = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    // a unit direction a, a unit direction p perpendicular to it, b at angle theta in their plane
    long double a[3], p[3];
    for (int k = 0; k < 3; ++k) a[k] = g(rng), p[k] = g(rng);
    const long double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    for (long double& x : a) x /= la;
    const long double ap = a[0] * p[0] + a[1] * p[1] + a[2] * p[2];
    for (int k = 0; k < 3; ++k) p[k] -= ap * a[k];
    const long double lp = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (long double& x : p) x /= lp;
    const double radii[] = {0.0, 1e-9, 1e-7, 1e-5, 3e-4, 0x1p-10, 2e-3};
    const double rho = radii[trial % 7];
    const double where[] = {0.0, 0.5, 1.0, 1.5, 3.0};
    const int pick = (trial / 7) % 8;
    long double theta = pick < 5 ? where[pick] * rho : pick == 5 ? u(rng) * M_PI : u(rng) * 1e-4;
    if (trial % 2) theta = M_PIl - theta;  // the same near pi
    const double sa = 0.5 + u(rng), sb = 0.5 + u(rng);  // lengths near 1
    double da[3], db[3];
    for (int k = 0; k < 3; ++k) {
      da[k] = static_cast<double>(sa * a[k]);
      db[k] = static_cast<double>(sb * (std::cos(theta) * a[k] + std::sin(theta) * p[k]));
    }
    // the true angle between the two double vectors
    const auto L = [](double v) { return static_cast<long double>(v); };
    const long double cx = L(da[1]) * db[2] - L(da[2]) * db[1];
    const long double cy = L(da[2]) * db[0] - L(da[0]) * db[2];
    const long double cz = L(da[0]) * db[1] - L(da[1]) * db[0];
    const long double dd = L(da[0]) * db[0] + L(da[1]) * db[1] + L(da[2]) * db[2];
    const long double t = std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), dd);
    const long double want_hi = t <= rho ? 1.0L : std::cos(t - rho);
    const long double want_lo = t + rho >= M_PIl ? -1.0L : std::cos(t + rho);
    double lo = 0.0, hi = 0.0;
    if (!detail::cos_range(da, db, rho, lo, hi)) {
      EXPECT_GT(rho, detail::kSmallAngle) << trial;
      ++fallbacks;
    } else {
      ASSERT_GE(hi, want_hi) << "trial " << trial << " theta " << static_cast<double>(t) << " rho " << rho;
      ASSERT_LE(lo, want_lo) << "trial " << trial << " theta " << static_cast<double>(t) << " rho " << rho;
      const double loose = 2e-14 + rho * rho * rho / 6.0;
      EXPECT_LE(hi - want_hi, loose) << trial;
      EXPECT_LE(want_lo - lo, loose) << trial;
      ++ranges;
    }
    // angle_up: at least the angle, and within tan's excess of it where it does not defer to atan2
    const double up = detail::angle_up(da, db);
    // (the cross product's cancellation, as atan2's argument has it too: the radii's 1e-12 covers it)
    EXPECT_GE(L(up), t * (1.0L - 1e-15L) - 1e-15L) << trial;
    if (t < 5e-4) {
      EXPECT_LE(L(up), t * (1.0L + 1e-6L) + 1e-15L) << trial;
    }
    // asin_up: at least asin, and within 4e-7 (relative) of it up to the reach
    const double x = std::ldexp(u(rng), -(trial % 40));
    const double as = detail::asin_up(x);
    const long double want = std::asin(static_cast<long double>(x));
    if (x <= detail::kSmallAngle) {
      EXPECT_GE(static_cast<long double>(as), want) << x;
      EXPECT_LE(static_cast<long double>(as), want * (1.0L + 4e-7L)) << x;
    } else {
      EXPECT_NEAR(static_cast<double>(want), as, 0x1p-52 * as) << x;  // the C library's asin, as before
    }
  }
  EXPECT_GT(ranges, 15000);
  EXPECT_GT(fallbacks, 2000);  // 2e-3 is beyond the reach: atan2 and cos there
}

TEST(Band, DotsOfUnitVectorsHoldEveryConformingResultAndStayTightNearAlignment) {
  Adversary adv;
  std::mt19937 rng(99);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double widths[] = {0.0, 1e-7, 1e-5, 1e-3};
  int checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    double ca[3], cb[3];
    for (int k = 0; k < 3; ++k) ca[k] = g(rng), cb[k] = g(rng);
    if (trial % 3 == 0)  // nearly aligned, where the interval arithmetic used to lose most
      for (int k = 0; k < 3; ++k) cb[k] = ca[k] * 2.0 + 1e-3 * g(rng);
    const double wa = widths[trial % 4], wb = widths[(trial / 4) % 4];
    const auto box = [](const double c[3], double w) {
      const auto b = [&](double x) { return B(double(float(x - w * std::abs(x))), double(float(x + w * std::abs(x)))); };
      return Vec3<B>(b(c[0]), b(c[1]), b(c[2]));
    };
    const Vec3<B> A = box(ca, wa), Bv = box(cb, wb);
    Vec3<B> na, nb;
    if (!normalize_checked(A, na) || !normalize_checked(Bv, nb)) continue;
    const B d = dot(na, nb);
    const Vec3<B> r = reflect(-na, nb);
    const B rv = dot(r, na);
    for (int s = 0; s < 20; ++s) {
      double xa[3], xb[3], ua[3], ub[3], ia[3], rr[3];
      const Vec3<B>* boxes[2] = {&A, &Bv};
      double* xs[2] = {xa, xb};
      for (int v = 0; v < 2; ++v) {
        const B* c[3] = {&boxes[v]->x, &boxes[v]->y, &boxes[v]->z};
        for (int k = 0; k < 3; ++k) xs[v][k] = double(float(c[k]->lo + u(rng) * c[k]->width()));
      }
      adv.normalize(xa, ua);
      adv.normalize(xb, ub);
      EXPECT_TRUE(na.x.contains(ua[0]) && na.y.contains(ua[1]) && na.z.contains(ua[2]));
      const double dd = adv.dot(ua, ub);
      ASSERT_TRUE(d.contains(dd)) << dd << " not in [" << d.lo << ", " << d.hi << "] (trial " << trial << ")";
      for (int k = 0; k < 3; ++k) ia[k] = -ua[k];
      adv.reflect(ia, ub, rr);
      ASSERT_TRUE(r.x.contains(rr[0]) && r.y.contains(rr[1]) && r.z.contains(rr[2]));
      const double dr = adv.dot(rr, ua);
      ASSERT_TRUE(rv.contains(dr)) << dr << " not in [" << rv.lo << ", " << rv.hi << "] (trial " << trial << ")";
      ++checked;
    }
  }
  EXPECT_GT(checked, 40000);
  // Tight: a vector 1e-4 uncertain per component, dotted with itself normalised, is 1 within
  // a few dozen ULPs (the components alone allowed about 1e-4)
  const Vec3<B> a(B(0.3 - 3e-5, 0.3 + 3e-5), B(0.4 - 4e-5, 0.4 + 4e-5), B(1.2 - 1.2e-4, 1.2 + 1.2e-4));
  Vec3<B> n;
  ASSERT_TRUE(normalize_checked(a, n));
  const B self = dot(n, n);
  EXPECT_GT(self.lo, 1.0 - 32 * 0x1p-23);
  EXPECT_LT(self.hi, 1.0 + 32 * 0x1p-23);
  B plain = n.x * n.x + n.y * n.y + n.z * n.z;
  EXPECT_GT(plain.width(), 1e-5);  // what the components alone give
}

}  // namespace
}  // namespace shadecheck::ref
