// The bands on SIMD lanes (band_lanes.h) against the scalar path they replace: every library
// case's expected image, at the precision and in the frame the runner judges it in and under
// mediump rules too, is the same bit for bit (value, both bands, coverage, undefined flags), and
// every run of the library (each case's own shaders and its mutants, on each target, drawn by
// OSMesa) gets the same verdict, worst pixel, band use and counts of pixels outside the bands
// against either image, and against the image the runner judges with: the loose band left to be
// computed where a run's image falls outside the tight one (RasterOptions::loose off), which,
// completed everywhere, is the full image bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <tuple>
#include <vector>

#include "shadecheck/backend.h"
#include "shadecheck/case_file.h"
#include "shadecheck/renderer.h"
#include "shadecheck/reference/band_lanes.h"
#include "shadecheck/runner.h"

namespace shadecheck {
namespace {

// The first array and element where two images differ, or empty; `terms`: the per-term images
// too. A background left unwritten (the runner's image) is written first, in copies.
std::string first_difference(ref::Expected a, ref::Expected b, bool terms = true) {
  ref::write_background(a);
  ref::write_background(b);
  const auto doubles = [](const char* name, const auto& x, const auto& y) -> std::string {
    if (x.size() != y.size()) return std::string(name) + ": sizes differ";
    for (std::size_t i = 0; i < x.size(); ++i)
      if (std::memcmp(&x[i], &y[i], sizeof(double)) != 0)  // bit for bit: -0 and 0 differ too
        return std::string(name) + "[" + std::to_string(i) + "]: " + std::to_string(x[i]) + " vs " + std::to_string(y[i]);
    return "";
  };
  for (const auto& [name, x, y] : {std::tuple<const char*, const ref::Plane&, const ref::Plane&>{"value", a.value, b.value},
                                   {"lo", a.lo, b.lo}, {"hi", a.hi, b.hi}, {"loose_lo", a.loose_lo, b.loose_lo},
                                   {"loose_hi", a.loose_hi, b.loose_hi}}) {
    const std::string d = doubles(name, x, y);
    if (!d.empty()) return d;
  }
  for (const auto& [name, x, y] :
       {std::tuple<const char*, const std::vector<double>&, const std::vector<double>&>{"ambient", a.ambient, b.ambient},
        {"diffuse", a.diffuse, b.diffuse}, {"specular", a.specular, b.specular}}) {
    if (!terms) break;
    const std::string d = doubles(name, x, y);
    if (!d.empty()) return d;
  }
  if (a.coverage != b.coverage) return "coverage";
  if (a.undefined != b.undefined) return "undefined";
  return "";
}

// What a run's verdict is made of, every number to the last bit
std::string outcome(const CaseResult& r) {
  const CompareResult& m = r.cmp;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s max %.17g at %d,%d,%d band use %.17g outside %zu/%zu", verdict_name(r.verdict),
                m.max_error, m.worst.x, m.worst.y, m.worst.channel, m.max_band_use, m.over_fail, m.over_warn);
  return buf;
}

// The rasterizer's bands of rows are cut where the triangles' work is shared equally, and the
// resolving threads take chunks of rows as they come: neither may change a bit of the image. One
// thread against two and three, for every library case as the runner computes it, and against
// two with both bands everywhere (the per-vertex and per-fragment paths, the lanes and the loose
// band's arrays).
TEST(RasterThreads, EveryLibraryCaseGetsTheSameImageOnAnyNumberOfThreads) {
  const Suite suite = load_suite({SHADECHECK_SOURCE_DIR "/cases"});
  ASSERT_GE(suite.cases.size(), 100u);
  int off_centre = 0;
  for (const CaseSpec& c : suite.cases) {
    for (const bool lazy : {false, true}) {
      ref::RasterOptions o = reference_options(c, false, false, 0.0, lazy);
      o.threads = 1;
      const ref::Expected one = ref::render(c.scene, o);
      for (const int t : {2, 3}) {
        if (t == 3 && !lazy) continue;
        o.threads = t;
        EXPECT_EQ(first_difference(one, ref::render(c.scene, o)), "") << c.name << ", " << t << " threads"
                                                                      << (lazy ? ", the runner's image" : "");
      }
      if (lazy) continue;
      // (that the cuts are tried away from the middle: cases whose covered pixels lie mostly in
      // one half of the rows)
      std::size_t top = 0, all = 0;
      for (std::size_t i = 0; i < one.coverage.size(); ++i)
        if (one.coverage[i] != ref::Coverage::none) ++all, top += i < one.coverage.size() / 2;
      off_centre += all > 0 && (3 * top < all || 3 * top > 2 * all);
    }
  }
  EXPECT_GE(off_centre, 5);
}

// The walk finds each row's run of pixels inside a triangle's edges from the run's ends
// (raster.cpp: triangle), not by testing every pixel of the triangle's bounding box
// (RasterOptions::whole_boxes): the same image, bit for bit, for every library case as the runner
// computes it and with both bands everywhere
TEST(RasterWalk, TheRowRunsGiveTheWholeBoxesImageOnEveryLibraryCase) {
  const Suite suite = load_suite({SHADECHECK_SOURCE_DIR "/cases"});
  ASSERT_GE(suite.cases.size(), 100u);
  for (const CaseSpec& c : suite.cases) {
    for (const bool lazy : {false, true}) {
      ref::RasterOptions o = reference_options(c, false, false, 0.0, lazy);
      const ref::Expected runs = ref::render(c.scene, o);
      o.whole_boxes = true;
      EXPECT_EQ(first_difference(runs, ref::render(c.scene, o)), "") << c.name << (lazy ? ", the runner's image" : "");
      // Nor do the entries the walk leaves out behind surfaces sure to cover a pixel
      o.whole_boxes = false;
      o.every_entry = true;
      EXPECT_EQ(first_difference(runs, ref::render(c.scene, o)), "") << c.name << (lazy ? ", the runner's image" : "")
                                                                      << ", every entry kept";
    }
  }
}

TEST(BandLanes, EveryLibraryCaseGetsTheScalarPathsImageBitForBit) {
  const Suite suite = load_suite({SHADECHECK_SOURCE_DIR "/cases"});
  ASSERT_GE(suite.cases.size(), 100u);
  std::unique_ptr<Backend> gl = open_backend("osmesa", {});
  Renderer renderer(*gl);
  int per_fragment = 0, undefined_cases = 0, runs = 0, mutant_runs = 0;
  std::size_t left_out = 0, completed = 0, banded = 0;
  for (const CaseSpec& c : suite.cases) {
    const bool pf = ref::derive_effects(c.scene).has(ref::kPerFragment);
    per_fragment += pf;
    for (const bool mediump : {false, true}) {  // (per vertex too: the vertices' lit colours are the lanes')
      ref::Expected lanes = expected_image(c, mediump), scalar = expected_image(c, mediump, true);
      EXPECT_EQ(first_difference(lanes, scalar), "") << c.name << (mediump ? " (mediump)" : "");
      if (mediump) continue;
      undefined_cases += std::count(lanes.undefined.begin(), lanes.undefined.end(), 1) > 0;
      ref::Expected lazy = expected_image(c, false, false, 0.0, true);
      ASSERT_EQ(lazy.loose_known.size(), lazy.coverage.size()) << c.name;
      const std::size_t unknown = static_cast<std::size_t>(std::count(lazy.loose_known.begin(), lazy.loose_known.end(), 0));
      left_out += unknown;
      banded += lanes.count(ref::Coverage::full);
      // Every run of the case, its own shaders' and its mutants', judged against either image
      for (const Target t : c.targets) {
        std::vector<const MutantSpec*> shaders = {nullptr};
        for (const MutantSpec& m : suite.mutants)
          if (m.profile == c.profile &&
              std::any_of(m.case_patterns.begin(), m.case_patterns.end(), [&](const std::string& g) { return glob_match(g, c.name); }))
            shaders.push_back(&m);
        for (const MutantSpec* m : shaders) {
          const CaseResult a = run_case(renderer, c, lanes, m, t, {}, nullptr);
          const CaseResult b = run_case(renderer, c, scalar, m, t, {}, nullptr);
          const CaseResult d = run_case(renderer, c, lazy, m, t, {}, nullptr);
          EXPECT_EQ(outcome(a), outcome(b)) << a.id;
          EXPECT_EQ(outcome(a), outcome(d)) << a.id << " (loose band on demand)";
          ++runs;
          mutant_runs += m != nullptr;
        }
      }
      // What the runs computed of the loose band, and the rest of it: the full image's bits
      completed += unknown - static_cast<std::size_t>(std::count(lazy.loose_known.begin(), lazy.loose_known.end(), 0));
      ref::complete_loose(c.scene, lazy, std::vector<std::uint8_t>(lazy.coverage.size(), 1));
      EXPECT_EQ(first_difference(lanes, lazy, false), "") << c.name << " (loose band completed)";
      EXPECT_TRUE(lazy.ambient.empty() && lazy.diffuse.empty() && lazy.specular.empty()) << c.name;
    }
  }
  // The library exercises the lanes: per-fragment cases, cases with undefined pixels, mutants
  EXPECT_GE(per_fragment, 50);
  EXPECT_GE(undefined_cases, 5);
  EXPECT_GE(mutant_runs, 100);
  EXPECT_GE(runs, 300);
  // The loose band is left out of most banded pixels (those of the passing runs), and computed
  // on demand at some (where the mutants' images fall outside the tight band)
  EXPECT_GE(left_out, banded * 9 / 10);
  EXPECT_GT(completed, 10000u);
  EXPECT_LT(completed, left_out / 2);
  std::printf("loose band: %zu of %zu banded pixels left out, %zu computed on demand by the runs\n", left_out, banded,
              completed);
}

// The lanes are compiled for several targets (on x86-64: the baseline, AVX2, AVX-512) and the
// widest the CPU supports is taken: every other one this CPU runs gives the same image bit for
// bit, for every case of the library (per fragment: the pixels' bands and their vertices'; per
// vertex: the vertices' lit colours), under highp and mediump rules, with both bands everywhere
// (both rules' kernels), and as the runner computes it (the tight band alone, the value on the
// lanes too)
TEST(BandLanes, EveryTargetTheCpuRunsGivesTheSameImageOnEveryLibraryCase) {
  const std::vector<const ref::BandLanes*>& targets = ref::band_lane_targets();
  ASSERT_FALSE(targets.empty());
  EXPECT_EQ(targets.front(), &ref::simd_band_lanes());
  EXPECT_EQ(targets.back(), &ref::baseline_band_lanes());
  for (std::size_t k = 1; k < targets.size(); ++k) EXPECT_GT(targets[k - 1]->lanes, targets[k]->lanes);
  std::string names;
  for (const ref::BandLanes* t : targets) names += std::string(names.empty() ? "" : ", ") + t->target;
  if (targets.size() == 1) GTEST_SKIP() << "this CPU runs one target of the lanes only (" << names << ")";
  const Suite suite = load_suite({SHADECHECK_SOURCE_DIR "/cases"});
  int compared = 0, per_vertex = 0;
  for (const CaseSpec& c : suite.cases) {
    per_vertex += !ref::derive_effects(c.scene).has(ref::kPerFragment);
    for (const bool mediump : {false, true})
      for (const bool runners : {false, true}) {
        ref::RasterOptions o = reference_options(c, mediump, false, 0.0, runners);
        const ref::Expected widest = ref::render(c.scene, o);
        for (std::size_t k = 1; k < targets.size(); ++k) {
          o.band_lanes = targets[k];
          EXPECT_EQ(first_difference(widest, ref::render(c.scene, o)), "")
              << c.name << (mediump ? " (mediump)" : "") << (runners ? " (the runner's)" : "") << ": "
              << targets[k]->target << " against " << targets[0]->target;
          ++compared;
        }
      }
  }
  EXPECT_GE(compared, 400);
  EXPECT_GE(per_vertex, 20);
  std::printf("lanes: %d images compared over the targets %s\n", compared, names.c_str());
}

// The runner's image takes a one-surface pixel's value from the lanes, and whether the pixel is
// full waits for it: a value that is not finite disagrees with itself, which makes the pixel
// partial where the red channel's does (the spread's largest is taken from the red channel
// first: a NaN there is the largest, later ones lose) and leaves it full elsewhere, and a partial
// pixel has no band. A light that overflows double's range in one channel, then in another, at
// every pixel it lights: the lanes' image is the scalar path's bit for bit, and the scene has
// pixels of both kinds.
TEST(BandLanes, ValuesBeyondDoublesRangeGiveTheScalarPathsImageAndClasses) {
  // (the cube's scale gives its vertex normals lengths that differ: a second job per pixel, the
  // raw normal's, which a partial pixel must not take either)
  for (const char* name : {"sphere/phong_directional.toml", "cube/nonuniform_scale_per_fragment.toml"}) {
    const Suite suite = load_suite({std::string(SHADECHECK_SOURCE_DIR "/cases/") + name});
    ASSERT_EQ(suite.cases.size(), 1u);
    const ref::Expected plain = expected_image(suite.cases[0], false, false, 0.0, true);
    for (const int channel : {0, 2}) {
      CaseSpec c = suite.cases[0];
      ASSERT_FALSE(c.scene.lights.empty());
      c.scene.material.base_from_vertex = false;  // (the cases' colour is the vertices')
      c.scene.material.kd = ref::dvec3(0.5);
      c.scene.material.kd[channel] = 1e308;
      c.scene.lights[0].diffuse[channel] = 1e308;
      const ref::Expected lanes = expected_image(c, false, false, 0.0, true),
                          scalar = expected_image(c, false, true, 0.0, true);
      EXPECT_EQ(first_difference(lanes, scalar, false), "") << name << ", overflow in channel " << channel;
      EXPECT_EQ(lanes.loose_known, scalar.loose_known) << name << ", overflow in channel " << channel;
      std::size_t overflowed = 0;
      for (std::size_t i = 0; i < lanes.coverage.size(); ++i)
        overflowed += lanes.coverage[i] != ref::Coverage::none && std::isinf(lanes.value[4 * i + static_cast<std::size_t>(channel)]);
      EXPECT_GT(overflowed, 1000u) << name << ", channel " << channel;
      // Red: those pixels partial (fewer full than the plain scene); blue: still full
      if (channel == 0) EXPECT_LT(lanes.count(ref::Coverage::full) + overflowed / 2, plain.count(ref::Coverage::full)) << name;
      else EXPECT_EQ(lanes.count(ref::Coverage::full), plain.count(ref::Coverage::full)) << name;
    }
  }
}

// The lanes' minimum and maximum are std::min's and std::max's to the last bit, where the
// operands are NaNs, zeros of both signs or infinities too (on x86 each is one MINPD or MAXPD with
// the operands swapped: band_lanes-inl.h), on every target the CPU runs: every ordered pair of
// those values and some ordinary ones, in every lane position. (Fails with the operands in the
// other order: MINPD gives its second operand where either is NaN, or both are zeros.)
TEST(BandLanes, MinimaAndMaximaAreStdMinAndMaxBitForBit) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> values = {0.0, -0.0, nan, -nan, inf, -inf, 1.0, -1.0, 0x1p-1074, 2.5, 1e308};
  std::vector<double> a, b;
  for (const double x : values)
    for (const double y : values) a.push_back(x), b.push_back(y);
  const auto bits = [](double v) {
    std::uint64_t u = 0;
    std::memcpy(&u, &v, sizeof u);
    return u;
  };
  for (const ref::BandLanes* t : ref::band_lane_targets()) {
    ASSERT_NE(t->min_max, nullptr) << t->target;
    for (std::size_t shift = 0; shift < 8; ++shift) {  // (each pair in every lane: the arrays rotated)
      std::vector<double> lo(a.size()), hi(a.size());
      t->min_max(a.data(), b.data(), lo.data(), hi.data(), a.size());
      for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(bits(lo[i]), bits(std::min(a[i], b[i]))) << t->target << ": min(" << a[i] << ", " << b[i] << ")";
        EXPECT_EQ(bits(hi[i]), bits(std::max(a[i], b[i]))) << t->target << ": max(" << a[i] << ", " << b[i] << ")";
      }
      std::rotate(a.begin(), a.begin() + 1, a.end());
      std::rotate(b.begin(), b.begin() + 1, b.end());
    }
  }
}

TEST(BandLanes, TheComparisonSeesASingleBitOfDifference) {
  const Suite suite = load_suite({SHADECHECK_SOURCE_DIR "/cases/sphere/phong_directional.toml"});
  ASSERT_EQ(suite.cases.size(), 1u);
  const ref::Expected a = expected_image(suite.cases[0]);
  ref::Expected b = a;
  EXPECT_EQ(first_difference(a, b), "");
  std::size_t k = 0;
  while (k < b.coverage.size() && b.coverage[k] != ref::Coverage::full) ++k;
  ASSERT_LT(k, b.coverage.size());
  b.loose_hi[4 * k + 1] = std::nextafter(b.loose_hi[4 * k + 1], 2.0);
  EXPECT_EQ(first_difference(a, b).rfind("loose_hi[", 0), 0u);
  b = a;
  b.undefined[k] = 1;
  EXPECT_EQ(first_difference(a, b), "undefined");
}

}  // namespace
}  // namespace shadecheck
