// The comparator on synthetic pairs with known faults: a comparator is tested with bad images.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "shadecheck/compare.h"

namespace shadecheck {
namespace {

using ref::Coverage;

// An expected image of a square of colour (0.5, 0.25, 0.75, 1) over a background, with a
// one-pixel partial rim; and the GL image that matches it exactly.
struct Pair {
  ref::Expected ex;
  Image act;
  std::vector<std::uint8_t> covered;
};

Pair square(int w = 32, int h = 32, int x0 = 8, int x1 = 24) {
  Pair p;
  p.ex.width = w;
  p.ex.height = h;
  const std::size_t n = static_cast<std::size_t>(w * h);
  p.ex.value.assign(4 * n, 0.0);
  p.ex.coverage.assign(n, Coverage::none);
  p.ex.undefined.assign(n, 0);
  p.act = Image(w, h);
  p.covered.assign(n, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = p.ex.index(x, y);
      p.ex.value[4 * i + 3] = 1.0;
      p.act.at(x, y)[3] = 1.0f;
      if (x < x0 || x >= x1 || y < x0 || y >= x1) continue;
      const bool rim = x == x0 || x == x1 - 1 || y == x0 || y == x1 - 1;
      p.ex.coverage[i] = rim ? Coverage::partial : Coverage::full;
      const double v[4] = {0.5, 0.25, 0.75, 1.0};
      for (int c = 0; c < 4; ++c) {
        p.ex.value[4 * i + static_cast<std::size_t>(c)] = v[c];
        p.act.at(x, y)[c] = static_cast<float>(v[c]);
      }
      p.covered[i] = 1;
    }
  return p;
}

TEST(Compare, IdenticalImagesPass) {
  const Pair p = square();
  const CompareResult r = compare(p.ex, p.act, p.covered, Target::rgba32f, {1e-5});
  EXPECT_EQ(r.verdict, Verdict::pass);
  EXPECT_EQ(r.full, 14u * 14u);
  EXPECT_EQ(r.partial, 16u * 16u - 14u * 14u);
  EXPECT_EQ(r.max_error, 0.0);
  EXPECT_EQ(r.missing, 0u);
  EXPECT_EQ(r.extra, 0u);
}

// GL's image moved `dx` pixels to the right (what was at x now lands at x + dx).
Pair shifted(const Pair& p, int dx) {
  Pair q = p;
  for (int y = 0; y < p.act.height; ++y)
    for (int x = 0; x < p.act.width; ++x) {
      const int sx = x - dx;
      const bool in = sx >= 0 && sx < p.act.width;
      for (int c = 0; c < 4; ++c) q.act.at(x, y)[c] = in ? p.act.at(sx, y)[c] : (c == 3 ? 1.0f : 0.0f);
      q.covered[p.ex.index(x, y)] = in ? p.covered[p.ex.index(sx, y)] : 0;
    }
  return q;
}

TEST(Compare, EdgeShiftedOnePixelFailsOnCoverage) {
  const Pair p = square();
  // One pixel right: the partial rim absorbs the left edge, the right edge covers background
  const Pair one = shifted(p, 1);
  const CompareResult r = compare(p.ex, one.act, one.covered, Target::rgba32f, {1e-5});
  EXPECT_EQ(r.verdict, Verdict::fail);
  EXPECT_EQ(r.missing, 0u);
  EXPECT_EQ(r.extra, 16u);  // column 24, rows 8..23
  EXPECT_NE(r.reason.find("coverage differs"), std::string::npos) << r.reason;
  // Two pixels: full column 9 is no longer covered
  const Pair two = shifted(p, 2);
  const CompareResult r2 = compare(p.ex, two.act, two.covered, Target::rgba32f, {1e-5});
  EXPECT_EQ(r2.verdict, Verdict::fail);
  EXPECT_EQ(r2.missing, 14u);
  EXPECT_EQ(r2.extra, 32u);
}

TEST(Compare, OneLsbOffPassesAtOneLsbAndFailsAtHalf) {
  Pair p = square();
  // Quantise the expected values the way a UNORM8 target stores them, then move one pixel's
  // green by one LSB.
  for (std::size_t i = 0; i < p.act.rgba.size(); ++i)
    p.act.rgba[i] = std::round(p.act.rgba[i] * 255.0f) / 255.0f;
  p.act.at(12, 13)[1] += 1.0f / 255.0f;
  const CompareResult ok = compare(p.ex, p.act, p.covered, Target::rgba8, {1.5});
  EXPECT_EQ(ok.verdict, Verdict::pass) << ok.reason;
  const CompareResult bad = compare(p.ex, p.act, p.covered, Target::rgba8, {1.0});
  EXPECT_EQ(bad.verdict, Verdict::fail);
  EXPECT_EQ(bad.over_fail, 1u);
  EXPECT_EQ(bad.worst.x, 12);
  EXPECT_EQ(bad.worst.y, 13);
  EXPECT_EQ(bad.worst.channel, 1);
  EXPECT_NEAR(bad.max_error, 1.25, 1e-4);  // 0.25 * 255 = 63.75 is stored as 64; one more: 65
  EXPECT_EQ(bad.unit, "LSB");
  EXPECT_NE(bad.reason.find("@ (12, 13, G)"), std::string::npos) << bad.reason;
}

TEST(Compare, FailPercentAllowsAFewOutliers) {
  Pair p = square();
  p.act.at(10, 10)[0] = 0.9f;
  Tolerance tol{1e-5};
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, tol).verdict, Verdict::fail);
  tol.fail_percent = 1.0;  // 1 of 196 pixels is 0.51%
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, tol).verdict, Verdict::pass);
  tol.hard_fail = 0.3;
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, tol).verdict, Verdict::fail);
}

TEST(Compare, WarnBetweenTheWarnAndFailLevels) {
  Pair p = square();
  p.act.at(10, 10)[0] += 5e-6f;
  Tolerance tol{1e-5};
  tol.warn = 1e-6;
  const CompareResult r = compare(p.ex, p.act, p.covered, Target::rgba32f, tol);
  EXPECT_EQ(r.verdict, Verdict::warn) << r.reason;
}

TEST(Compare, NanOnACoveredPixelFails) {
  Pair p = square();
  p.act.at(15, 16)[2] = std::numeric_limits<float>::quiet_NaN();
  const CompareResult r = compare(p.ex, p.act, p.covered, Target::rgba32f, {1e-5});
  EXPECT_EQ(r.verdict, Verdict::fail);
  EXPECT_EQ(r.nonfinite, 1u);
  EXPECT_EQ(r.worst.x, 15);
  EXPECT_EQ(r.worst.y, 16);
  EXPECT_NE(r.reason.find("NaN"), std::string::npos);
}

TEST(Compare, InfOnAnUndefinedPixelIsNotCompared) {
  Pair p = square();
  p.ex.undefined[p.ex.index(15, 16)] = 1;
  p.act.at(15, 16)[2] = std::numeric_limits<float>::infinity();
  const CompareResult r = compare(p.ex, p.act, p.covered, Target::rgba32f, {1e-5});
  EXPECT_EQ(r.verdict, Verdict::pass) << r.reason;
  EXPECT_EQ(r.undefined, 1u);
}

TEST(Compare, NanOnAPartialPixelIsIgnored) {
  Pair p = square();
  p.act.at(8, 8)[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, {1e-5}).verdict, Verdict::pass);
}

TEST(Compare, AllUndefinedIsUndefinedOnly) {
  Pair p = square();
  p.ex.undefined.assign(p.ex.undefined.size(), 1);
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, {1e-5}).verdict, Verdict::undefined_only);
}

TEST(Compare, Rgba8ComparesAgainstTheClampedValue) {
  Pair p = square();
  const std::size_t i = p.ex.index(12, 12);
  p.ex.value[4 * i] = 1.7;  // HDR: a UNORM target stores 1
  p.act.at(12, 12)[0] = 1.0f;
  for (std::size_t k = 0; k < p.act.rgba.size(); ++k) p.act.rgba[k] = std::round(p.act.rgba[k] * 255.0f) / 255.0f;
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba8, {1.0}).verdict, Verdict::pass);
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, {1e-5}).verdict, Verdict::fail);
}

TEST(Compare, SizeMismatchFails) {
  const Pair p = square();
  const CompareResult r = compare(p.ex, Image(16, 16), p.covered, Target::rgba32f, {1e-5});
  EXPECT_EQ(r.verdict, Verdict::fail);
  EXPECT_NE(r.reason.find("16x16"), std::string::npos);
}

}  // namespace
}  // namespace shadecheck
