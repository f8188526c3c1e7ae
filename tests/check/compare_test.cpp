// The comparator on synthetic pairs with known faults: a comparator is tested with bad images.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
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

Tolerance threshold(double fail) {
  Tolerance t;
  t.mode = ToleranceMode::threshold;
  t.fail = fail;
  return t;
}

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

// A square with tight band +-1e-4 and loose band +-1e-3 around the value
Pair banded() {
  Pair p = square();
  p.ex.lo = p.ex.hi = p.ex.loose_lo = p.ex.loose_hi = p.ex.value;
  for (std::size_t i = 0; i < p.ex.coverage.size(); ++i) {
    if (p.ex.coverage[i] != Coverage::full) continue;
    for (std::size_t k = 4 * i; k < 4 * i + 4; ++k) {
      p.ex.lo[k] -= 1e-4, p.ex.hi[k] += 1e-4;
      p.ex.loose_lo[k] -= 1e-3, p.ex.loose_hi[k] += 1e-3;
    }
  }
  return p;
}

// The loose band left to be computed on demand: the comparator finds where it is needed (only
// outside the tight band), and refuses to judge a pixel whose loose band it needs and lacks,
// rather than judge it against the tight band it holds meanwhile
TEST(Compare, TheLooseBandIsReadOnlyOutsideTheTightBandAndNeverGuessed) {
  Pair p = banded();
  Tolerance band;
  const std::size_t inside = p.ex.index(10, 10), warn = p.ex.index(12, 11), out = p.ex.index(14, 12);
  p.act.rgba[4 * inside] += 5e-5f;  // inside the tight band
  p.act.rgba[4 * warn + 1] += 5e-4f;  // outside the tight, inside the loose band
  p.act.rgba[4 * out + 2] -= 5e-3f;  // outside both
  const CompareResult full = compare(p.ex, p.act, p.covered, Target::rgba32f, band);
  EXPECT_EQ(full.verdict, Verdict::fail);
  EXPECT_EQ(full.over_fail, 1u);
  EXPECT_EQ(full.over_warn, 2u);
  // The pixels whose loose band compare asks for when none is known: those outside the tight band
  const auto asked_for = [&](Target t) {
    ref::Expected none = p.ex;
    none.loose_known.assign(none.coverage.size(), 0);
    std::vector<std::uint8_t> need;
    (void)compare(none, p.act, p.covered, t, band, &need);
    need.resize(none.coverage.size(), 0);
    return need;
  };
  const std::vector<std::uint8_t> need = asked_for(Target::rgba32f);
  EXPECT_EQ(std::count(need.begin(), need.end(), 1), 2);
  EXPECT_TRUE(need[warn] && need[out] && !need[inside]);
  // Unknown where the run needs it: refused, naming the pixel
  ref::Expected lazy = p.ex;
  lazy.loose_known.assign(lazy.coverage.size(), 1);
  lazy.loose_known[warn] = 0;
  try {
    (void)compare(lazy, p.act, p.covered, Target::rgba32f, band);
    ADD_FAILURE() << "a needed loose band that is not known was read";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("(12, 11)"), std::string::npos) << e.what();
  }
  // Or, asked to, marked for the caller to compute: that pixel alone
  std::vector<std::uint8_t> marked;
  (void)compare(lazy, p.act, p.covered, Target::rgba32f, band, &marked);
  ASSERT_EQ(marked.size(), lazy.coverage.size());
  EXPECT_EQ(std::count(marked.begin(), marked.end(), 1), 1);
  EXPECT_EQ(marked[warn], 1);
  // Unknown only where the run stays inside the tight band: the same result as the full image,
  // and nothing marked
  lazy.loose_known[warn] = 1;
  for (std::size_t i = 0; i < lazy.coverage.size(); ++i)
    if (!need[i] && lazy.coverage[i] == Coverage::full) {
      lazy.loose_known[i] = 0;
      for (std::size_t k = 4 * i; k < 4 * i + 4; ++k) lazy.loose_lo[k] = lazy.lo[k], lazy.loose_hi[k] = lazy.hi[k];
    }
  marked.clear();
  const CompareResult r = compare(lazy, p.act, p.covered, Target::rgba32f, band, &marked);
  EXPECT_TRUE(marked.empty());
  EXPECT_EQ(r.verdict, full.verdict);
  EXPECT_EQ(r.over_fail, full.over_fail);
  EXPECT_EQ(r.over_warn, full.over_warn);
  EXPECT_EQ(r.max_band_use, full.max_band_use);
  EXPECT_EQ(r.reason, full.reason);
  // RGBA8: the same pixels, by the stored codes
  EXPECT_EQ(asked_for(Target::rgba8)[inside], 0);
  // A threshold tolerance reads no band: nothing refused
  lazy.loose_known.assign(lazy.coverage.size(), 0);
  EXPECT_EQ(compare(lazy, p.act, p.covered, Target::rgba32f, threshold(1e-2)).verdict, Verdict::pass);
}

TEST(Compare, IdenticalImagesPass) {
  const Pair p = square();
  const CompareResult r = compare(p.ex, p.act, p.covered, Target::rgba32f, threshold(1e-5));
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
  const CompareResult r = compare(p.ex, one.act, one.covered, Target::rgba32f, threshold(1e-5));
  EXPECT_EQ(r.verdict, Verdict::fail);
  EXPECT_EQ(r.missing, 0u);
  EXPECT_EQ(r.extra, 16u);  // column 24, rows 8..23
  EXPECT_NE(r.reason.find("coverage differs"), std::string::npos) << r.reason;
  // Two pixels: full column 9 is no longer covered
  const Pair two = shifted(p, 2);
  const CompareResult r2 = compare(p.ex, two.act, two.covered, Target::rgba32f, threshold(1e-5));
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
  const CompareResult ok = compare(p.ex, p.act, p.covered, Target::rgba8, threshold(1.5));
  EXPECT_EQ(ok.verdict, Verdict::pass) << ok.reason;
  const CompareResult bad = compare(p.ex, p.act, p.covered, Target::rgba8, threshold(1.0));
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
  Tolerance tol = threshold(1e-5);
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, tol).verdict, Verdict::fail);
  tol.fail_percent = 1.0;  // 1 of 196 pixels is 0.51%
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, tol).verdict, Verdict::pass);
  tol.hard_fail = 0.3;
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, tol).verdict, Verdict::fail);
}

TEST(Compare, WarnBetweenTheWarnAndFailLevels) {
  Pair p = square();
  p.act.at(10, 10)[0] += 5e-6f;
  Tolerance tol = threshold(1e-5);
  tol.warn = 1e-6;
  const CompareResult r = compare(p.ex, p.act, p.covered, Target::rgba32f, tol);
  EXPECT_EQ(r.verdict, Verdict::warn) << r.reason;
}

TEST(Compare, NanOnACoveredPixelFails) {
  Pair p = square();
  p.act.at(15, 16)[2] = std::numeric_limits<float>::quiet_NaN();
  const CompareResult r = compare(p.ex, p.act, p.covered, Target::rgba32f, threshold(1e-5));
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
  const CompareResult r = compare(p.ex, p.act, p.covered, Target::rgba32f, threshold(1e-5));
  EXPECT_EQ(r.verdict, Verdict::pass) << r.reason;
  EXPECT_EQ(r.undefined, 1u);
}

TEST(Compare, NanOnAPartialPixelIsIgnored) {
  Pair p = square();
  p.act.at(8, 8)[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, threshold(1e-5)).verdict, Verdict::pass);
}

TEST(Compare, AllUndefinedIsUndefinedOnly) {
  Pair p = square();
  p.ex.undefined.assign(p.ex.undefined.size(), 1);
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, threshold(1e-5)).verdict, Verdict::undefined_only);
}

TEST(Compare, Rgba8ComparesAgainstTheClampedValue) {
  Pair p = square();
  const std::size_t i = p.ex.index(12, 12);
  p.ex.value[4 * i] = 1.7;  // HDR: a UNORM target stores 1
  p.act.at(12, 12)[0] = 1.0f;
  for (std::size_t k = 0; k < p.act.rgba.size(); ++k) p.act.rgba[k] = std::round(p.act.rgba[k] * 255.0f) / 255.0f;
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba8, threshold(1.0)).verdict, Verdict::pass);
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, threshold(1e-5)).verdict, Verdict::fail);
}

// The square with a band of +-w (tight) and +-lw (loose) around every value.
Pair banded(double w, double lw) {
  Pair p = square();
  p.ex.lo = p.ex.hi = p.ex.loose_lo = p.ex.loose_hi = p.ex.value;
  for (std::size_t k = 0; k < p.ex.value.size(); ++k) {
    p.ex.lo[k] -= w;
    p.ex.hi[k] += w;
    p.ex.loose_lo[k] -= lw;
    p.ex.loose_hi[k] += lw;
  }
  return p;
}

TEST(CompareBand, InsideTheTightBandPasses) {
  Pair p = banded(1e-6, 8e-6);
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, Tolerance{}).max_band_use, 0.0);  // at the centre
  p.act.at(10, 11)[0] += 0.9e-6f;
  const CompareResult r = compare(p.ex, p.act, p.covered, Target::rgba32f, Tolerance{});
  EXPECT_EQ(r.verdict, Verdict::pass) << r.reason;
  EXPECT_NEAR(r.max_band_width, 2e-6, 1e-12);
  EXPECT_EQ(r.over_warn, 0u);
  // 0.9e-6 of a half-width of 1e-6 (up to the binary32 spacing at 0.5, 6e-8)
  EXPECT_NEAR(r.max_band_use, 0.9, 0.07);
}

TEST(CompareBand, BetweenTheBandsWarnsAndBeyondTheLooseOneFails) {
  Pair p = banded(1e-6, 8e-6);
  p.act.at(10, 11)[0] += 4e-6f;
  const CompareResult w = compare(p.ex, p.act, p.covered, Target::rgba32f, Tolerance{});
  EXPECT_EQ(w.verdict, Verdict::warn) << w.reason;
  EXPECT_EQ(w.over_warn, 1u);
  EXPECT_EQ(w.over_fail, 0u);
  EXPECT_EQ(w.worst.x, 10);
  EXPECT_EQ(w.worst.y, 11);
  EXPECT_NEAR(w.max_band_use, 4.0, 0.07);  // outside the tight band: above 1
  p.act.at(20, 12)[2] -= 2e-5f;
  const CompareResult f = compare(p.ex, p.act, p.covered, Target::rgba32f, Tolerance{});
  EXPECT_EQ(f.verdict, Verdict::fail) << f.reason;
  EXPECT_EQ(f.over_fail, 1u);
  EXPECT_EQ(f.over_warn, 2u);
  EXPECT_EQ(f.worst.x, 20);
  EXPECT_EQ(f.worst.channel, 2);
  EXPECT_NEAR(f.worst.excess, 1.2e-5, 1e-7);
  EXPECT_NE(f.reason.find("@ (20, 12, B)"), std::string::npos) << f.reason;
  // A percentage of pixels may be allowed outside
  Tolerance some;
  some.fail_percent = 1.0;
  EXPECT_EQ(compare(p.ex, p.act, p.covered, Target::rgba32f, some).verdict, Verdict::warn);
}

TEST(CompareBand, Rgba8QuantisesTheBand) {
  // A band of [0.5 - 1e-6, 0.5 + 1e-6] holds 127.5 LSB: rounding gives 127 or 128, either way
  // also in the tight band; 126 and 129 are outside even the loose band.
  EXPECT_DOUBLE_EQ(quantise_band(0.5 - 1e-6, 0.5 + 1e-6, false).lo * 255.0, 127.0);
  EXPECT_DOUBLE_EQ(quantise_band(0.5 - 1e-6, 0.5 + 1e-6, false).hi * 255.0, 128.0);
  // A band inside one code rounds to that code alone; the loose band allows the next one
  const auto codes = [](bool loose) {
    const CodeBand b = quantise_band(100.2 / 255.0, 100.3 / 255.0, loose);
    return std::pair(b.lo * 255.0, b.hi * 255.0);
  };
  EXPECT_EQ(codes(false), std::pair(100.0, 100.0));
  EXPECT_EQ(codes(true), std::pair(100.0, 101.0));
  // HDR values clamp to the top code
  EXPECT_DOUBLE_EQ(quantise_band(1.5, 2.0, false).lo, 1.0);

  Pair p = banded(1e-7, 8e-7);
  for (std::size_t k = 0; k < p.act.rgba.size(); ++k) p.act.rgba[k] = std::round(p.act.rgba[k] * 255.0f) / 255.0f;
  const CompareResult ok = compare(p.ex, p.act, p.covered, Target::rgba8, Tolerance{});
  EXPECT_EQ(ok.verdict, Verdict::pass);
  EXPECT_NEAR(ok.max_band_use, 1.0, 1e-9);  // 0.5 -> code 128, an edge of the band {127, 128}
  p.act.at(12, 12)[0] += 2.0f / 255.0f;  // 0.5 -> 128 + 2 = 130: outside
  const CompareResult r = compare(p.ex, p.act, p.covered, Target::rgba8, Tolerance{});
  EXPECT_EQ(r.verdict, Verdict::fail) << r.reason;
  EXPECT_NEAR(r.worst.excess, 2.0, 1e-4);
  EXPECT_NEAR(r.max_band_use, 5.0, 1e-4);  // 2.5 codes from the centre 127.5, in half-codes
  // 0.25 -> the band is code 64 alone, counted as half a code each way: 66 uses 4 (below the 5
  // of R), 67 uses 6
  p.act.at(12, 12)[1] = 66.0f / 255.0f;
  EXPECT_NEAR(compare(p.ex, p.act, p.covered, Target::rgba8, Tolerance{}).max_band_use, 5.0, 1e-4);
  p.act.at(12, 12)[1] = 67.0f / 255.0f;
  EXPECT_NEAR(compare(p.ex, p.act, p.covered, Target::rgba8, Tolerance{}).max_band_use, 6.0, 1e-4);
}

TEST(Compare, SizeMismatchFails) {
  const Pair p = square();
  const CompareResult r = compare(p.ex, Image(16, 16), p.covered, Target::rgba32f, threshold(1e-5));
  EXPECT_EQ(r.verdict, Verdict::fail);
  EXPECT_NE(r.reason.find("16x16"), std::string::npos);
}

}  // namespace
}  // namespace shadecheck
