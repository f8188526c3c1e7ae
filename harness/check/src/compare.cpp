#include "shadecheck/compare.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

const char* tolerance_mode_name(ToleranceMode m) { return m == ToleranceMode::band ? "band" : "threshold"; }

CodeBand quantise_band(double lo, double hi, bool loose) {
  const double l = std::clamp(lo, 0.0, 1.0) * 255.0, h = std::clamp(hi, 0.0, 1.0) * 255.0;
  if (loose) return {std::floor(l) / 255.0, std::ceil(h) / 255.0};
  // Ties may round either way
  return {std::ceil(l - 0.5) / 255.0, std::floor(h + 0.5) / 255.0};
}

namespace {

// The tight band of channel k, as the target stores it, and the stored value of `a`
CodeBand tight_band(const ref::Expected& ex, std::size_t k, double e, bool unorm, bool have_band) {
  if (!have_band) return {e, e};
  return unorm ? quantise_band(ex.lo[k], ex.hi[k], false) : CodeBand{ex.lo[k], ex.hi[k]};
}
double stored(double a, bool unorm) { return unorm ? std::round(a * 255.0) / 255.0 : a; }

}  // namespace

CompareResult compare(const ref::Expected& ex, const Image& act, const std::vector<std::uint8_t>& covered,
                      Target target, const Tolerance& tol, std::vector<std::uint8_t>* need_loose) {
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
  double sum = 0.0, sum_sq = 0.0, sum_sq01 = 0.0, band_sum = 0.0;
  std::size_t samples = 0;
  const bool band_mode = tol.mode == ToleranceMode::band;
  // (the loose band may be left to demand: Expected::loose_known)
  const bool have_band =
      ex.lo.size() == ex.value.size() && (ex.loose_lo.size() == ex.value.size() || !ex.loose_known.empty());
  PixelError worst_fail, worst_warn;  // band mode: farthest outside the loose, the tight band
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
    PixelError pf, pt;  // the channel farthest outside the loose band, the tight band
    const int x = static_cast<int>(i % static_cast<std::size_t>(ex.width));
    const int y = static_cast<int>(i / static_cast<std::size_t>(ex.width));
    for (int c = 0; c < 4; ++c) {
      double e = ex.value[4 * i + static_cast<std::size_t>(c)];
      if (unorm) e = std::clamp(e, 0.0, 1.0);
      const double a = static_cast<double>(act.rgba[4 * i + static_cast<std::size_t>(c)]);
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
      const std::size_t k = 4 * i + static_cast<std::size_t>(c);
      const CodeBand tb = tight_band(ex, k, e, unorm, have_band);
      const double w = (tb.hi - tb.lo) * scale;
      r.max_band_width = std::max(r.max_band_width, w);
      band_sum += w;
      // RGBA8: the stored code, exactly (the image holds code / 255 in binary32)
      const double q = stored(a, unorm);
      const double te = std::isfinite(a) ? std::max({tb.lo - q, q - tb.hi, 0.0}) * scale : HUGE_VAL;
      // The loose band, read only outside the tight one (which it contains): where it was left
      // to be computed on demand, it must have been made (ref::complete_loose), or is asked for
      double le = 0.0;
      if (te > 0.0 && have_band && band_mode && !ref::loose_known(ex, i)) {
        if (!need_loose)
          throw std::logic_error(fmt::format("compare: the loose band at ({}, {}) was not computed", x, y));
        if (need_loose->empty()) need_loose->assign(n, 0);
        (*need_loose)[i] = 1;
        le = te;  // a placeholder: this result is made again
      } else if (te > 0.0 && have_band && band_mode) {
        const CodeBand lb = unorm ? quantise_band(ex.loose_lo[k], ex.loose_hi[k], true)
                                  : CodeBand{ex.loose_lo[k], ex.loose_hi[k]};
        le = std::isfinite(a) ? std::max({lb.lo - q, q - lb.hi, 0.0}) * scale : HUGE_VAL;
      } else if (te > 0.0) {
        le = te;
      }
      if (band_mode && std::isfinite(a)) {
        // A band of one value counts as half a code (RGBA8) or half a binary32 ULP wide
        const double mid = 0.5 * (tb.lo + tb.hi);
        const double least = unorm ? 0.5 : std::ldexp(std::max(std::abs(mid), 0x1p-126), -24);
        r.max_band_use = std::max(r.max_band_use, std::abs(q - mid) * scale / std::max(0.5 * w, least));
      }
      if (err > pw.error) pw = PixelError{x, y, c, e, a, err, tb.lo, tb.hi, 0.0};
      if (le > pf.excess) pf = PixelError{x, y, c, e, a, err, tb.lo, tb.hi, le};
      if (te > pt.excess) pt = PixelError{x, y, c, e, a, err, tb.lo, tb.hi, te};
    }
    if (band_mode) {
      pw.excess = pf.excess > 0.0 ? pf.excess : pt.excess;
      if (pf.excess > 0.0) ++r.over_fail;
      if (pt.excess > 0.0) ++r.over_warn;
      r.max_excess = std::max(r.max_excess, pt.excess);
      if (pf.excess > worst_fail.excess) worst_fail = pf;
      if (pt.excess > worst_warn.excess) worst_warn = pt;
    }
    if (!std::isfinite(pw.error)) ++r.nonfinite;
    if (!band_mode && pw.error > tol.fail) ++r.over_fail;
    if (!band_mode && pw.error > tol.warn) ++r.over_warn;
    r.error_map[i] = static_cast<float>(std::isfinite(pw.error) ? pw.error : 1e30);
    if (pw.error > r.max_error || r.compared == 1) {
      r.max_error = pw.error;
      r.worst = pw;
    }
    per_pixel_worst.push_back(pw);
  }
  if (!band_mode)
    r.max_band_use = tol.fail > 0.0 ? r.max_error / tol.fail : std::numeric_limits<double>::quiet_NaN();
  if (r.compared > 0) r.mean_band_width = band_sum / (4.0 * static_cast<double>(r.compared));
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
  } else if (band_mode) {
    const auto outside = [&](const PixelError& p, const char* which) {
      static const char* ch = "RGBA";
      return fmt::format("@ ({}, {}, {}): actual {:.6g}, band [{:.6g}, {:.6g}], {:.3g} {} beyond the {} band", p.x,
                         p.y, ch[p.channel], p.actual, p.band_lo, p.band_hi, p.excess, r.unit, which);
    };
    if (r.over_fail_percent > tol.fail_percent) {
      r.verdict = Verdict::fail;
      r.worst = worst_fail;
      r.reason = fmt::format("{} of {} pixels ({:.3g}%) lie outside the band GLSL's precision allows{}; farthest {}",
                             r.over_fail, r.compared, r.over_fail_percent,
                             tol.fail_percent > 0.0 ? fmt::format(" (allowed {:.3g}%)", tol.fail_percent) : "",
                             outside(worst_fail, "loose"));
    } else if (r.over_warn > 0) {
      r.verdict = Verdict::warn;
      r.worst = worst_warn;
      r.reason = fmt::format("{} pixel(s) outside the tight band but inside the quality-warning band; farthest {}",
                             r.over_warn, outside(worst_warn, "tight"));
    } else {
      r.verdict = Verdict::pass;
      r.reason = fmt::format("{} pixels inside their bands (widest {:.3g} {}, max error {:.3g} {})", r.compared,
                             r.max_band_width, r.unit, r.max_error, r.unit);
    }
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
