// The bands on SIMD lanes (band_lanes.h) against the scalar path they replace: every library
// case's expected image, at the precision and in the frame the runner judges it in and under
// mediump rules too, is the same bit for bit (value, both bands, coverage, undefined flags). The
// verdicts, worst pixels and band use of every case's and every mutant's runs are computed from
// that image alone, so they are the same on both paths.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>

#include "shadecheck/case_file.h"
#include "shadecheck/runner.h"

namespace shadecheck {
namespace {

// The first array and element where two images differ, or empty
std::string first_difference(const ref::Expected& a, const ref::Expected& b) {
  const auto doubles = [](const char* name, const std::vector<double>& x, const std::vector<double>& y) -> std::string {
    if (x.size() != y.size()) return std::string(name) + ": sizes differ";
    for (std::size_t i = 0; i < x.size(); ++i)
      if (std::memcmp(&x[i], &y[i], sizeof(double)) != 0)  // bit for bit: -0 and 0 differ too
        return std::string(name) + "[" + std::to_string(i) + "]: " + std::to_string(x[i]) + " vs " + std::to_string(y[i]);
    return "";
  };
  for (const auto& [name, x, y] : {std::tuple<const char*, const std::vector<double>&, const std::vector<double>&>{"value", a.value, b.value},
                                   {"lo", a.lo, b.lo}, {"hi", a.hi, b.hi}, {"loose_lo", a.loose_lo, b.loose_lo},
                                   {"loose_hi", a.loose_hi, b.loose_hi}, {"ambient", a.ambient, b.ambient},
                                   {"diffuse", a.diffuse, b.diffuse}, {"specular", a.specular, b.specular}}) {
    const std::string d = doubles(name, x, y);
    if (!d.empty()) return d;
  }
  if (a.coverage != b.coverage) return "coverage";
  if (a.undefined != b.undefined) return "undefined";
  return "";
}

TEST(BandLanes, EveryLibraryCaseGetsTheScalarPathsImageBitForBit) {
  const Suite suite = load_suite({SHADECHECK_SOURCE_DIR "/cases"});
  ASSERT_GE(suite.cases.size(), 100u);
  int per_fragment = 0, undefined_cases = 0;
  for (const CaseSpec& c : suite.cases) {
    const bool pf = ref::derive_effects(c.scene).has(ref::kPerFragment);
    per_fragment += pf;
    for (const bool mediump : {false, true}) {
      if (mediump && !pf) continue;  // per-vertex bands never reach the lanes
      const ref::Expected lanes = expected_image(c, mediump), scalar = expected_image(c, mediump, true);
      EXPECT_EQ(first_difference(lanes, scalar), "") << c.name << (mediump ? " (mediump)" : "");
      if (!mediump) undefined_cases += std::count(lanes.undefined.begin(), lanes.undefined.end(), 1) > 0;
    }
  }
  // The library exercises the lanes: per-fragment cases, and cases with undefined pixels
  EXPECT_GE(per_fragment, 50);
  EXPECT_GE(undefined_cases, 5);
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
