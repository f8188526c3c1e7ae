// The float-mode reference (fast_render.h) against the double reference: the same coverage on
// every full pixel and the same values to binary32 accuracy, on scenes of every frequency.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "scenes.h"
#include "shadecheck/reference/band_lanes.h"
#include "shadecheck/reference/fast_render.h"
#include "shadecheck/reference/mesh.h"
#include "shadecheck/reference/raster.h"

namespace shadecheck::ref {
namespace {

Scene sphere(Frequency f, bool two_sided, int lights) {
  Scene s = testing::lit_sphere(16, 32, dvec4(0.6, 0.3, 0.9, 1.0), 20.0, f, dvec3(0.0, 1.0, 5.0), 0.6, 128);
  s.two_sided = two_sided;
  s.attenuation = {true, 1.0, 0.05, 0.01};
  for (int i = 0; i < lights; ++i) {
    Light l;
    l.kind = i % 2 ? LightKind::directional : LightKind::point;
    l.position = dvec3(2.0 - i, 3.0, 4.0);
    l.direction = glm::normalize(dvec3(1.0, i, 2.0));
    l.diffuse = l.specular = dvec3(0.6);
    l.ambient = dvec3(0.02);
    s.lights.push_back(l);
  }
  s.model = glm::scale(glm::rotate(dmat4(1.0), 0.4, dvec3(0, 0, 1)), dvec3(1.2, 0.8, 1.0));
  return s;
}

void expect_same(const Scene& s) {
  RasterOptions o;
  o.bands = false;
  const Expected ex = render(s, o);
  const FastImage f = render_float(s, 2);
  std::size_t full = 0, missing = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < ex.coverage.size(); ++i) {
    if (ex.coverage[i] == Coverage::none) {
      EXPECT_EQ(f.covered[i], 0) << i;
    }
    if (ex.coverage[i] != Coverage::full || ex.undefined[i]) continue;
    ++full;
    if (!f.covered[i]) ++missing;
    for (std::size_t c = 0; c < 4; ++c) worst = std::max(worst, std::abs(double(f.rgba[4 * i + c]) - ex.value[4 * i + c]));
  }
  EXPECT_GT(full, 3000u);
  EXPECT_EQ(missing, 0u);
  EXPECT_LT(worst, 5e-5);
}

TEST(FastRender, PerFragmentMatchesTheReference) { expect_same(sphere(Frequency::per_fragment, false, 1)); }
TEST(FastRender, PerVertexMatchesTheReference) { expect_same(sphere(Frequency::per_vertex, false, 2)); }
TEST(FastRender, ManyLightsTwoSidedMatchTheReference) { expect_same(sphere(Frequency::per_fragment, true, 8)); }
TEST(FastRender, OneThreadAndManyGiveTheSameImage) {
  const Scene s = sphere(Frequency::per_fragment, false, 3);
  EXPECT_EQ(render_float(s, 1).rgba, render_float(s, 3).rgba);
  EXPECT_GE(fast_simd_lanes(), 1);
}

// The bands on SIMD lanes are the scalar bands bit for bit, on scenes that take every branch of
// the band kernel: both light kinds and both specular models, two-sided lighting, normals of
// differing lengths (both interpolations allowed), zero normals (undefined), a light's own
// distance term, the ungated specular, an infinite viewer, the eye's frame, mediump rules.
// Every target of the lanes this CPU runs (band_lane_targets) is tried.
void expect_lanes_same(const Scene& s, RasterOptions o = {}) {
  const Expected a = render(s, o);
  EXPECT_GE(simd_band_lanes().lanes, 1);
  for (const BandLanes* t : band_lane_targets()) {
    o.band_lanes = t;
    const Expected b = render(s, o);
    ASSERT_EQ(a.lo.size(), b.lo.size());
    std::size_t differ = 0, full = 0;
    for (std::size_t i = 0; i < a.lo.size(); ++i)
      differ += a.lo[i] != b.lo[i] || a.hi[i] != b.hi[i] || a.loose_lo[i] != b.loose_lo[i] || a.loose_hi[i] != b.loose_hi[i];
    for (const Coverage c : a.coverage) full += c == Coverage::full;
    EXPECT_EQ(differ, 0u) << t->target;
    EXPECT_EQ(a.undefined, b.undefined) << t->target;
    EXPECT_GT(full, 1000u);
  }
}

TEST(BandLanes, MixedLightsTwoSidedAndAStretchedModelGiveTheScalarBands) {
  expect_lanes_same(sphere(Frequency::per_fragment, true, 8));
}
TEST(BandLanes, BlinnWithLightsOfTheirOwnDistanceTermsGivesTheScalarBands) {
  Scene s = sphere(Frequency::per_fragment, false, 3);
  s.specular_model = SpecularModel::blinn;
  s.lights[0].attenuation = {true, 1.0, 0.2, 0.05};
  expect_lanes_same(s);
}
TEST(BandLanes, UngatedSpecularAndAnInfiniteViewerGiveTheScalarBands) {
  Scene s = sphere(Frequency::per_fragment, false, 2);
  s.specular_gated = false;
  s.camera.infinite_viewer = true;
  expect_lanes_same(s);
}
TEST(BandLanes, ZeroNormalsMarkTheSamePixelsUndefined) {
  Scene s = sphere(Frequency::per_fragment, false, 2);
  for (std::size_t i = 0; i < s.mesh.normals.size(); i += 3) s.mesh.normals[i] = dvec3(0.0);
  const Expected ex = render(s);
  EXPECT_GT(std::count(ex.undefined.begin(), ex.undefined.end(), 1), 100);
  expect_lanes_same(s);
}
TEST(BandLanes, TheEyesFrameAndMediumpGiveTheScalarBands) {
  const Scene s = sphere(Frequency::per_fragment, true, 3);
  RasterOptions eye;
  eye.eye_space = true;
  expect_lanes_same(s, eye);
  RasterOptions mediump;
  mediump.precision = Precision::mediump;
  expect_lanes_same(s, mediump);
}

}  // namespace
}  // namespace shadecheck::ref
