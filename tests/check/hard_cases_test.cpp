// The reference on the hard cases of cases/hard/ (MODEL.md): every value finite, bands that hold
// the value, undefined exactly where the specification leaves the result open, and the
// behaviour each case is about.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "shadecheck/case_file.h"
#include "shadecheck/reference/raster.h"

namespace shadecheck {
namespace {

const std::string kHard = std::string(SHADECHECK_SOURCE_DIR) + "/cases/hard";

struct Rendered {
  ref::Expected ex;
  std::size_t full = 0, undefined = 0;
};

const std::map<std::string, Rendered>& hard() {
  static const std::map<std::string, Rendered> all = [] {
    std::map<std::string, Rendered> out;
    for (const CaseSpec& c : load_suite({kHard}).cases) {
      ref::RasterOptions o;
      o.precision = c.precision;
      Rendered r{ref::render(c.scene, o)};
      for (std::size_t i = 0; i < r.ex.coverage.size(); ++i) {
        if (r.ex.coverage[i] != ref::Coverage::full) continue;
        ++r.full;
        r.undefined += r.ex.undefined[i];
      }
      out.emplace(c.name, std::move(r));
    }
    return out;
  }();
  return all;
}

template <typename V> double max_of(const V& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

const Rendered& get(const std::string& name) {
  const auto it = hard().find(name);
  if (it == hard().end()) throw std::runtime_error("no hard case " + name);
  return it->second;
}

// Where GLSL leaves nothing open, the value is finite and inside its band; everywhere finite.
TEST(HardCases, EveryValueFiniteAndInsideItsBand) {
  EXPECT_GE(hard().size(), 30u);
  for (const auto& [name, r] : hard()) {
    const ref::Expected& ex = r.ex;
    for (std::size_t i = 0; i < ex.coverage.size(); ++i) {
      for (std::size_t c = 0; c < 4; ++c) {
        const std::size_t k = 4 * i + c;
        ASSERT_TRUE(std::isfinite(ex.value[k]) && std::isfinite(ex.lo[k]) && std::isfinite(ex.hi[k])) << name << " " << i;
        if (ex.coverage[i] != ref::Coverage::full || ex.undefined[i]) continue;
        ASSERT_LE(ex.lo[k], ex.value[k]) << name << " pixel " << i;
        ASSERT_GE(ex.hi[k], ex.value[k]) << name << " pixel " << i;
        ASSERT_LE(ex.loose_lo[k], ex.lo[k]) << name;
      }
    }
    EXPECT_GT(r.full, 100u) << name;
  }
}

TEST(HardCases, UndefinedWhereTheNormalCannotBeNormalised) {
  for (const char* name : {"hard.zero_normal", "hard.tiny_normal", "hard.subnormal_normal"}) {
    const Rendered& r = get(name);
    EXPECT_EQ(r.undefined, r.full) << name;
  }
}

TEST(HardCases, UndefinedWhereBinary32Overflows) {
  const Rendered& r = get("hard.light_at_1e20");  // d^2 = 3e40 > FLT_MAX
  EXPECT_EQ(r.undefined, r.full);
}

TEST(HardCases, BlinnHighlightIsExactlyZeroWithTheLightBehind) {
  const ref::Expected& ex = get("hard.light_behind_blinn").ex;
  for (std::size_t i = 0; i < ex.coverage.size(); ++i) {
    if (ex.coverage[i] != ref::Coverage::full) continue;
    EXPECT_EQ(ex.specular[3 * i], 0.0);
    EXPECT_EQ(ex.diffuse[3 * i], 0.0);  // n.l < 0
    EXPECT_EQ(ex.undefined[i], 0);
  }
}

// One pixel is exactly where the spec leaves the result open; its neighbours are not.
TEST(HardCases, HalfVectorOfOppositeVectorsIsUndefinedAtThatPixelOnly) {
  const Rendered& exact = get("hard.light_opposite_view");
  EXPECT_EQ(exact.undefined, 1u);
  EXPECT_EQ(exact.ex.undefined[exact.ex.index(127, 127)], 1);
  // 179.999 degrees: |l + v| = 1.7e-5 is defined, but no larger than what the interpolated
  // position's uncertainty may do to v, so the band leaves the centre open, and only there
  const Rendered& near = get("hard.light_view_179_999");
  EXPECT_LE(near.undefined, 9u);
  EXPECT_EQ(near.ex.undefined[near.ex.index(100, 127)], 0);
  const Rendered& at = get("hard.light_at_the_surface");  // d = 0 at the centre
  EXPECT_EQ(at.undefined, 1u);
  EXPECT_EQ(at.ex.undefined[at.ex.index(127, 127)], 1);
}

TEST(HardCases, PowOfZeroToTheZeroIsUndefinedAndLargeAlphasStayFinite) {
  EXPECT_GT(get("hard.alpha_0").undefined, 0u);  // r.v <= 0 with n.l > 0
  EXPECT_LT(get("hard.alpha_0").undefined, get("hard.alpha_0").full);
  for (const char* name : {"hard.alpha_0_5", "hard.alpha_1e4"}) EXPECT_EQ(get(name).undefined, 0u) << name;
  // alpha = 1e6: where r.v may exceed 1 by the rounding of its inputs, pow may overflow binary32
  // (2^(1e6 * 1e-4)): open at the few pixels of the highlight's centre, nowhere else
  EXPECT_LE(get("hard.alpha_1e6").undefined, 8u);
  // alpha = 1e6: the highlight is at most a few pixels; its peak is below the light's 1
  const ref::Expected& ex = get("hard.alpha_1e6").ex;
  std::size_t lit = 0;
  for (std::size_t i = 0; i < ex.coverage.size(); ++i)
    if (ex.coverage[i] == ref::Coverage::full && ex.specular[3 * i] > 1e-3) ++lit;
  EXPECT_LE(lit, 4u);
}

TEST(HardCases, AFarPointLightConvergesToTheDirectionalOne) {
  const ref::Expected& p = get("hard.point_light_1e6").ex;
  const ref::Expected& d = get("hard.directional_like_1e6").ex;
  double worst = 0.0;
  for (std::size_t k = 0; k < p.value.size(); ++k) worst = std::max(worst, std::abs(p.value[k] - d.value[k]));
  EXPECT_LT(worst, 2e-6);  // the angle a unit sphere subtends at 1e6
}

TEST(HardCases, SaturationOnlyOnTheUnormTarget) {
  EXPECT_GT(max_of(get("hard.eight_lights_saturate").ex.value), 2.0);
  EXPECT_GT(max_of(get("hard.hdr_specular_100").ex.value), 50.0);
  EXPECT_GT(max_of(get("hard.light_very_near").ex.value), 100.0);  // 1/d^2 grows toward the point under the light
}

TEST(HardCases, PerVertexMissesTheHighlightPerFragmentFindsIt) {
  EXPECT_GT(max_of(get("hard.quad_highlight_per_fragment").ex.specular), 0.9);
  EXPECT_LT(max_of(get("hard.quad_highlight_per_vertex").ex.specular), 0.05);
}

TEST(HardCases, BackFaceLitOnlyWhenTwoSided) {
  EXPECT_EQ(max_of(get("hard.back_face_one_sided").ex.diffuse), 0.0);
  EXPECT_GT(max_of(get("hard.back_face_two_sided").ex.diffuse), 0.3);
}

TEST(HardCases, MediumpBandsAreWiderThanHighp) {
  const ref::Expected& h = get("hard.terminator_sweep").ex;
  const ref::Expected& m = get("hard.mediump.terminator_sweep").ex;
  double wh = 0.0, wm = 0.0;
  for (std::size_t k = 0; k < h.value.size(); ++k) {
    wh += h.hi[k] - h.lo[k];
    wm += m.hi[k] - m.lo[k];
  }
  EXPECT_GT(wm, 50.0 * wh);
  EXPECT_EQ(h.value, m.value);  // the same scene
}

// ESSL's mediump range is (-2^14, 2^14): where 1/d^2 may pass it (d < 2^-7 at the pixels right
// under the light, a little farther with mediump's uncertainty in the positions), the pixel is
// undefined in mediump, not failed; highp defines it
TEST(HardCases, MediumpBeyondItsRangeIsUndefined) {
  const ref::Expected& h = get("hard.light_very_near").ex;
  const ref::Expected& m = get("hard.mediump.light_very_near").ex;
  std::size_t undefined = 0;
  for (int y = 0; y < m.height; ++y) {
    for (int x = 0; x < m.width; ++x) {
      const std::size_t i = m.index(x, y);
      if (m.coverage[i] != ref::Coverage::full || !m.undefined[i]) continue;
      ++undefined;
      EXPECT_LE(std::hypot(x + 0.5 - m.width / 2.0, y + 0.5 - m.height / 2.0), 3.0) << x << ", " << y;
      EXPECT_EQ(h.undefined[i], 0) << x << ", " << y;
    }
  }
  EXPECT_GE(undefined, 1u);
  EXPECT_LE(undefined, 36u);
}

}  // namespace
}  // namespace shadecheck

namespace shadecheck {
namespace {

// The tight band against the first-order bound of the same arithmetic (first_order.h): at most
// the case's limit (4 unless it says why) wider at every full pixel, and never narrower, which
// would mean the band misses an error the rules allow.
TEST(HardCases, TightBandsStayWithinTheirLimitOfTheFirstOrderBound) {
  int measured = 0;
  for (const CaseSpec& c : load_suite({kHard}).cases) {
    if (c.precision != ref::Precision::highp) continue;
    ref::RasterOptions o;
    o.first_order = true;
    const ref::BandRatio r = ref::band_ratio(ref::render(c.scene, o));
    if (r.pixels == 0) continue;  // every pixel undefined, or at a kink (light_at_the_surface)
    ++measured;
    EXPECT_LE(r.max, c.band_ratio_limit) << c.name << " at (" << r.x << ", " << r.y << ", " << r.channel << ")";
    EXPECT_GE(r.min, 0.999) << c.name;
    if (c.band_ratio_limit > 4.0) {
      EXPECT_FALSE(c.band_ratio_why.empty()) << c.name;
    }
  }
  EXPECT_GE(measured, 18);
}

// band_ratio itself: a band ten times the bound reads 10, a pixel at a kink is left out
TEST(HardCases, BandRatioMeasuresWidthsAndLeavesKinksOut) {
  ref::Expected ex;
  ex.width = 2, ex.height = 1;
  ex.coverage = {ref::Coverage::full, ref::Coverage::full};
  ex.undefined = {0, 0};
  ex.value = {0.5, 0.5, 0.5, 1.0, 0.5, 0.5, 0.5, 1.0};
  ex.lo = {0.4, 0.49, 0.49, 1.0, 0.0, 0.0, 0.0, 1.0};
  ex.hi = {0.6, 0.51, 0.51, 1.0, 1.0, 1.0, 1.0, 1.0};
  ex.fo_lo = {0.49, 0.49, 0.49, 1.0, 0.49, 0.49, 0.49, 1.0};
  ex.fo_hi = {0.51, 0.51, 0.51, 1.0, 0.51, 0.51, 0.51, 1.0};
  ex.fo_kink = {0, 1};
  const ref::BandRatio r = ref::band_ratio(ex);
  EXPECT_EQ(r.pixels, 1u);
  EXPECT_EQ(r.kinks, 1u);
  EXPECT_NEAR(r.max, 10.0, 1e-4);  // (0.2 + t) / (0.02 + t), t one binary32 rounding of 0.5
  EXPECT_EQ(r.channel, 0);
  EXPECT_NEAR(r.min, 1.0, 1e-6);
}

}  // namespace
}  // namespace shadecheck
