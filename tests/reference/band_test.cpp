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
