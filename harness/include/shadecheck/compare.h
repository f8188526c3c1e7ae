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

// Thresholds, as idiff's -fail/-warn/-failpercent/-hardfail. Units: RGBA32F in output units
// (1.0 = full intensity), RGBA8 in LSB (1/255).
struct Tolerance {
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
  std::size_t over_fail = 0, over_warn = 0;
  double over_fail_percent = 0.0;
  std::size_t nonfinite = 0;      // NaN or Inf on a compared pixel
  std::size_t missing = 0;        // full pixels GL did not cover
  std::size_t extra = 0;          // background (none) pixels GL covered
  std::vector<float> error_map;   // per pixel: max channel error in `unit` (0 where not compared)
};

// `covered`: 1 where GL produced a fragment. For RGBA8 the expected value is clamped to [0, 1]
// before comparison, as a UNORM framebuffer stores it.
CompareResult compare(const ref::Expected& expected, const Image& actual, const std::vector<std::uint8_t>& covered,
                      Target target, const Tolerance& tol);

}  // namespace shadecheck
