#include "shadecheck/compare.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace shadecheck {

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::pass: return "pass";
    case Verdict::warn: return "warn";
    case Verdict::fail: return "fail";
    case Verdict::undefined_only: return "undefined-only";
    case Verdict::not_applicable: return "not-applicable";
    case Verdict::compile_error: return "compile-error";
    case Verdict::interface_error: return "interface-error";
    case Verdict::case_error: return "case-error";
    case Verdict::crash: return "crash";
    case Verdict::timeout: return "timeout";
  }
  return "?";
}

CompareResult compare(const ref::Expected& ex, const Image& act, const std::vector<std::uint8_t>& covered,
                      Target target, const Tolerance& tol) {
  CompareResult r;
  const bool unorm = target == Target::rgba8;
  const double scale = unorm ? 255.0 : 1.0;
  r.unit = unorm ? "LSB" : "abs";
  if (act.width != ex.width || act.height != ex.height) {
    r.verdict = Verdict::fail;
    r.reason = fmt::format("image size {}x{} differs from the expected {}x{}", act.width, act.height, ex.width, ex.height);
    return r;
  }
  const std::size_t n = static_cast<std::size_t>(ex.width) * static_cast<std::size_t>(ex.height);
  r.error_map.assign(n, 0.0f);
  double sum = 0.0, sum_sq = 0.0, sum_sq01 = 0.0;
  std::size_t samples = 0;
  std::vector<PixelError> per_pixel_worst;
  for (std::size_t i = 0; i < n; ++i) {
    const ref::Coverage cov = ex.coverage[i];
    const bool gl_covered = i < covered.size() && covered[i] != 0;
    if (cov == ref::Coverage::partial) { ++r.partial; continue; }
    if (cov == ref::Coverage::none) {
      ++r.none;
      if (gl_covered) ++r.extra;
      continue;
    }
    ++r.full;
    if (!gl_covered) ++r.missing;
    if (!ex.undefined.empty() && ex.undefined[i]) { ++r.undefined; continue; }
    ++r.compared;
    PixelError pw;
    pw.error = -1.0;
    const int x = static_cast<int>(i % static_cast<std::size_t>(ex.width));
    const int y = static_cast<int>(i / static_cast<std::size_t>(ex.width));
    for (int c = 0; c < 4; ++c) {
      double e = ex.value[4 * i + static_cast<std::size_t>(c)];
      if (unorm) e = std::clamp(e, 0.0, 1.0);
      const double a = act.rgba[4 * i + static_cast<std::size_t>(c)];
      double err;
      if (!std::isfinite(a)) {
        err = std::numeric_limits<double>::infinity();
      } else {
        err = std::abs(a - e) * scale;
        sum += err;
        sum_sq += err * err;
        sum_sq01 += (a - e) * (a - e);
        ++samples;
      }
      if (err > pw.error) pw = PixelError{x, y, c, e, a, err};
    }
    if (!std::isfinite(pw.error)) ++r.nonfinite;
    if (pw.error > tol.fail) ++r.over_fail;
    if (pw.error > tol.warn) ++r.over_warn;
    r.error_map[i] = static_cast<float>(std::isfinite(pw.error) ? pw.error : 1e30);
    if (pw.error > r.max_error || r.compared == 1) {
      r.max_error = pw.error;
      r.worst = pw;
    }
    per_pixel_worst.push_back(pw);
  }
  if (samples > 0) {
    r.mean_error = sum / static_cast<double>(samples);
    r.rms_error = std::sqrt(sum_sq / static_cast<double>(samples));
    const double mse = sum_sq01 / static_cast<double>(samples);
    r.psnr_db = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  }
  const std::size_t keep = std::min<std::size_t>(10, per_pixel_worst.size());
  std::partial_sort(per_pixel_worst.begin(), per_pixel_worst.begin() + static_cast<std::ptrdiff_t>(keep),
                    per_pixel_worst.end(), [](const PixelError& a, const PixelError& b) { return a.error > b.error; });
  r.worst_pixels.assign(per_pixel_worst.begin(), per_pixel_worst.begin() + static_cast<std::ptrdiff_t>(keep));
  r.over_fail_percent = r.compared ? 100.0 * static_cast<double>(r.over_fail) / static_cast<double>(r.compared) : 0.0;

  // The verdict, most serious reason first
  const auto at = [&](const PixelError& p) {
    static const char* ch = "RGBA";
    return fmt::format("@ ({}, {}, {}): expected {:.6g}, actual {:.6g}", p.x, p.y, ch[p.channel], p.expected, p.actual);
  };
  if (r.missing > 0 || r.extra > 0) {
    r.verdict = Verdict::fail;
    r.reason = fmt::format("coverage differs: {} pixel(s) that must be covered are not, {} background pixel(s) are covered",
                           r.missing, r.extra);
  } else if (r.nonfinite > 0) {
    r.verdict = Verdict::fail;
    r.reason = fmt::format("{} pixel(s) hold NaN or Inf where the value is defined", r.nonfinite);
  } else if (r.full > 0 && r.compared == 0) {
    r.verdict = Verdict::undefined_only;
    r.reason = "every covered pixel is one where GLSL leaves the result undefined";
  } else if (r.full == 0) {
    r.verdict = Verdict::fail;
    r.reason = "the expected image has no fully covered pixel to compare";
  } else if (r.max_error > tol.hard_fail) {
    r.verdict = Verdict::fail;
    r.reason = fmt::format("max error {:.4g} {} exceeds the hard limit {:.4g} {} {}", r.max_error, r.unit, tol.hard_fail,
                           r.unit, at(r.worst));
  } else if (r.over_fail_percent > tol.fail_percent) {
    r.verdict = Verdict::fail;
    r.reason = fmt::format("{} of {} pixels ({:.3g}%) exceed {:.4g} {} (allowed {:.3g}%); worst {:.4g} {} {}", r.over_fail,
                           r.compared, r.over_fail_percent, tol.fail, r.unit, tol.fail_percent, r.max_error, r.unit,
                           at(r.worst));
  } else if (r.over_warn > 0) {
    r.verdict = Verdict::warn;
    r.reason = fmt::format("{} pixel(s) exceed the warning level {:.4g} {}; worst {:.4g} {} {}", r.over_warn, tol.warn,
                           r.unit, r.max_error, r.unit, at(r.worst));
  } else {
    r.verdict = Verdict::pass;
    r.reason = fmt::format("{} pixels within {:.4g} {}", r.compared, tol.fail, r.unit);
  }
  return r;
}

}  // namespace shadecheck
