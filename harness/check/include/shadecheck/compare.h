// The comparator: the expected image of the reference against what GL produced.
// A plain function over images (as dEQP's comparators are), with stated thresholds.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "shadecheck/image.h"
#include "shadecheck/reference/raster.h"

namespace shadecheck {

enum class Verdict {
  pass, warn, fail, undefined_only, not_applicable, compile_error, interface_error, case_error,
  crash, timeout
};
const char* verdict_name(Verdict v);

// How a pixel is judged.
//   band (the default): against the band the reference derived from GLSL's precision rules
//     (reference/band.h): inside the tight band passes, inside the loose (quality-warning) band
//     warns, outside fails. `fail_percent` of the compared pixels may lie outside the loose band.
//   threshold: plain thresholds on |actual - value|, as idiff's -fail/-warn/-failpercent/-hardfail.
// Units: RGBA32F in output units (1.0 = full intensity), RGBA8 in LSB (1/255).
enum class ToleranceMode { band, threshold };
const char* tolerance_mode_name(ToleranceMode m);

struct Tolerance {
  ToleranceMode mode = ToleranceMode::band;
  double fail = 0.0;          // a full pixel with a channel error above this fails...
  double fail_percent = 0.0;  // ...unless at most this percentage of full pixels do
  double warn = std::numeric_limits<double>::infinity();       // above this (and within fail): warn
  double hard_fail = std::numeric_limits<double>::infinity();  // above this, no allowance
};

struct PixelError {
  int x = 0, y = 0;   // image coordinates, origin top-left (as in the written images)
  int channel = 0;    // 0..3 = R, G, B, A
  double expected = 0.0, actual = 0.0;
  double error = 0.0;  // in the target's unit (see `unit`)
  double band_lo = 0.0, band_hi = 0.0;  // the tight band there (RGBA8: quantised, in [0, 1])
  double excess = 0.0;  // how far outside the loose band (fail) or the tight band (warn), in `unit`
};

struct CompareResult {
  Verdict verdict = Verdict::pass;
  std::string reason;   // one line: why this verdict
  std::string unit;     // "abs" (RGBA32F, output units) or "LSB" (RGBA8)
  std::size_t full = 0, partial = 0, none = 0;
  std::size_t compared = 0;   // full and not undefined
  std::size_t undefined = 0;  // full but undefined by the specification: not compared
  double max_error = 0.0;     // over compared pixels, in `unit`
  PixelError worst;
  std::vector<PixelError> worst_pixels;  // up to 10, worst first, at most one per pixel
  double mean_error = 0.0, rms_error = 0.0;
  double psnr_db = std::numeric_limits<double>::infinity();  // over [0, 1] values
  std::size_t over_fail = 0, over_warn = 0;  // threshold mode: over `fail`, over `warn`;
                                             // band mode: outside the loose band, outside the tight one
  double max_band_width = 0.0, mean_band_width = 0.0;  // tight band, in `unit`
  double max_excess = 0.0;  // band mode: farthest outside the tight band, in `unit`
  // How much of its tight band the worst channel uses: |actual - band centre| / half the band's
  // width, so 0 at the centre, 1 at an edge, above 1 outside (a band of one value counts as
  // one RGBA8 code or one binary32 ULP wide). The band margin is 1 - max_band_use. Threshold mode: max_error / fail (NaN where fail
  // is 0). It is what `shadecheck diff` watches for drift besides max_error.
  double max_band_use = 0.0;
  double over_fail_percent = 0.0;
  std::size_t nonfinite = 0;      // NaN or Inf on a compared pixel
  std::size_t missing = 0;        // full pixels GL did not cover
  std::size_t extra = 0;          // background (none) pixels GL covered
  std::vector<float> error_map;   // per pixel: max channel error in `unit` (0 where not compared)
};

// The quantised band of an RGBA8 target for a band [lo, hi] of unclamped values: the codes a
// conforming implementation may store, as values in [0, 1]. Tight: the codes that correct
// rounding to nearest of a value inside the band gives; loose: rounding either way.
struct CodeBand {
  double lo, hi;
};
CodeBand quantise_band(double lo, double hi, bool loose);

// `covered`: 1 where GL produced a fragment. For RGBA8 the expected value is clamped to [0, 1]
// before comparison, as a UNORM framebuffer stores it. A loose band the comparison needs and
// `expected` lacks (Expected::loose_known) is an error (std::logic_error), or, given
// `need_loose`, marked there (per pixel; left empty where none is needed): the result is then
// not to be used until the comparison is made again with those pixels' loose band computed.
CompareResult compare(const ref::Expected& expected, const Image& actual, const std::vector<std::uint8_t>& covered,
                      Target target, const Tolerance& tol, std::vector<std::uint8_t>* need_loose = nullptr);

}  // namespace shadecheck
