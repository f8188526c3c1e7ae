#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "feedback.h"
#include "shadecheck/grade.h"
#include "shadecheck/reference/mistakes.h"

namespace shadecheck {

std::string Attribution::describe() const {
  if (!has_ambient && !has_diffuse && !has_specular) return {};
  std::string out;
  const auto part = [&](bool has, const char* name, double v) {
    if (!has) return;
    if (!out.empty()) out += ", ";
    out += fmt::format("{} {:.0f}%", name, std::round(100.0 * v) + 0.0);
  };
  part(has_ambient, "ambient", ambient);
  part(has_diffuse, "diffuse", diffuse);
  part(has_specular, "specular", specular);
  if (!meaningful)
    return fmt::format("the image is not a mix of the three terms in sensible amounts (the best mix, {}, leaves RMS {:.2g} "
                       "of the {:.2g} by which it differs from the model)",
                       out, residual_rms, error_rms);
  return out + fmt::format(" of what the model gives (the mix leaves RMS {:.2g})", residual_rms);
}

Attribution attribute_terms(const ref::Expected& ex, const Image& act) {
  // Normal equations of min sum (a A + d D + s S - Y)^2 over full, defined pixels and RGB
  double M[3][3] = {}, b[3] = {};
  Attribution r;
  for (std::size_t i = 0; i < ex.coverage.size(); ++i) {
    if (ex.coverage[i] != ref::Coverage::full || ex.undefined[i]) continue;
    for (std::size_t c = 0; c < 3; ++c) {
      const double x[3] = {ex.ambient[3 * i + c], ex.diffuse[3 * i + c], ex.specular[3 * i + c]};
      const double y = static_cast<double>(act.rgba[4 * i + c]);
      for (int j = 0; j < 3; ++j) {
        b[j] += x[j] * y;
        for (int k = 0; k < 3; ++k) M[j][k] += x[j] * x[k];
      }
    }
  }
  const bool has[3] = {M[0][0] > 1e-9, M[1][1] > 1e-9, M[2][2] > 1e-9};
  // Drop absent terms, solve the rest by Gaussian elimination
  int idx[3], n = 0;
  for (int j = 0; j < 3; ++j)
    if (has[j]) idx[n++] = j;
  double A[3][4] = {};
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < n; ++k) A[j][k] = M[idx[j]][idx[k]];
    A[j][n] = b[idx[j]];
  }
  for (int col = 0; col < n; ++col) {
    int piv = col;
    for (int row = col + 1; row < n; ++row)
      if (std::abs(A[row][col]) > std::abs(A[piv][col])) piv = row;
    std::swap(A[col], A[piv]);
    if (std::abs(A[col][col]) < 1e-12) continue;
    for (int row = 0; row < n; ++row) {
      if (row == col) continue;
      const double f = A[row][col] / A[col][col];
      for (int k = col; k <= n; ++k) A[row][k] -= f * A[col][k];
    }
  }
  double coef[3] = {};
  for (int j = 0; j < n; ++j) coef[idx[j]] = std::abs(A[j][j]) < 1e-12 ? 0.0 : A[j][n] / A[j][j];
  r.ambient = coef[0] == 0.0 ? 0.0 : coef[0], r.diffuse = coef[1] == 0.0 ? 0.0 : coef[1];
  r.specular = coef[2] == 0.0 ? 0.0 : coef[2];
  r.has_ambient = has[0], r.has_diffuse = has[1], r.has_specular = has[2];
  // How much of the image the mix explains
  double res = 0.0, err = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < ex.coverage.size(); ++i) {
    if (ex.coverage[i] != ref::Coverage::full || ex.undefined[i]) continue;
    for (std::size_t c = 0; c < 3; ++c) {
      const double y = static_cast<double>(act.rgba[4 * i + c]);
      if (!std::isfinite(y)) continue;
      const double fit = coef[0] * ex.ambient[3 * i + c] + coef[1] * ex.diffuse[3 * i + c] + coef[2] * ex.specular[3 * i + c];
      res += (y - fit) * (y - fit);
      err += (y - ex.value[4 * i + c]) * (y - ex.value[4 * i + c]);
      ++count;
    }
  }
  r.residual_rms = count ? std::sqrt(res / double(count)) : 0.0;
  r.error_rms = count ? std::sqrt(err / double(count)) : 0.0;
  const auto sane = [](bool present, double v) { return !present || (v >= -0.05 && v <= 3.0); };
  r.meaningful = count > 0 && (r.residual_rms <= 0.25 * r.error_rms || r.residual_rms < 1.0 / 255.0) &&
                 sane(r.has_ambient, r.ambient) && sane(r.has_diffuse, r.diffuse) && sane(r.has_specular, r.specular);
  return r;
}

namespace {

// RMS difference over the pixels both images define (full, not undefined), RGB
double rms(const ref::Expected& ex, const ref::Expected* other, const Image& act, Target t) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ex.coverage.size(); ++i) {
    if (ex.coverage[i] != ref::Coverage::full || ex.undefined[i]) continue;
    if (other && (other->coverage[i] == ref::Coverage::none || other->undefined[i])) continue;
    for (std::size_t c = 0; c < 3; ++c) {
      double e = (other ? other->value : ex.value)[4 * i + c];
      if (t == Target::rgba8) e = std::clamp(e, 0.0, 1.0);
      const double d = double(act.rgba[4 * i + c]) - e;
      sum += d * d;
      ++n;
    }
  }
  return n ? std::sqrt(sum / double(n)) : HUGE_VAL;
}

}  // namespace

NamedMistake name_the_mistake(const ref::Scene& scene, const ref::Expected& ex, const Image& act, Target t,
                              bool eye_space) {
  double correct = rms(ex, nullptr, act, t);
  // A shader may interpolate its normals normalised or not: where their lengths differ, each
  // mistake is drawn both ways and the nearer counts (and the correct model the same)
  const bool both = scene.frequency == ref::Frequency::per_fragment && ref::normal_lengths_differ(scene);
  if (both) {
    ref::RasterOptions o;
    o.bands = false;
    o.raw_normals = true;
    const ref::Expected raw = ref::render(scene, o);
    correct = std::min(correct, rms(ex, &raw, act, t));
  }
  std::vector<std::pair<double, ref::Mistake>> fits;
  for (ref::Mistake m : ref::all_mistakes()) {
    if (!ref::mistake_applies(m, scene, eye_space)) continue;
    double best = HUGE_VAL;
    for (const bool raw : {false, true}) {
      if (raw && !both) continue;
      const ref::Expected v = ref::render_mistake(scene, m, eye_space, raw);
      best = std::min(best, rms(ex, &v, act, t));
    }
    fits.emplace_back(best, m);
  }
  std::stable_sort(fits.begin(), fits.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  NamedMistake out;
  // Far better than the correct model, and close in itself
  if (fits.empty() || !(fits[0].first < 0.25 * correct && fits[0].first < 0.02)) return out;
  out.what = ref::mistake_description(fits[0].second);
  out.fix = ref::mistake_fix(fits[0].second);
  out.mistakes.push_back(fits[0].second);
  // Mistakes that draw the same image (reflect(l, n) and a reversed v do) are named together
  for (std::size_t k = 1; k < fits.size() && fits[k].first <= fits[0].first + 1e-6; ++k) {
    out.what += std::string("; or, the same image: ") + ref::mistake_description(fits[k].second);
    out.mistakes.push_back(fits[k].second);
  }
  return out;
}

std::string where_wrong(const ref::Expected& ex, const Image& act, Target t) {
  std::size_t object = 0, wrong = 0, highlight = 0, lit = 0, unlit = 0;
  int x0 = ex.width, x1 = -1, y0 = ex.height, y1 = -1, wx = -1, wy = -1;
  double worst = -1.0;
  for (int y = 0; y < ex.height; ++y)
    for (int x = 0; x < ex.width; ++x) {
      const std::size_t i = ex.index(x, y);
      if (ex.coverage[i] == ref::Coverage::none) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      if (ex.coverage[i] != ref::Coverage::full || ex.undefined[i]) continue;
      ++object;
      double far = 0.0;
      for (std::size_t c = 0; c < 3; ++c) {
        const double a = static_cast<double>(act.rgba[4 * i + c]);
        double lo = ex.loose_lo[4 * i + c], hi = ex.loose_hi[4 * i + c];
        if (t == Target::rgba8) {
          const CodeBand cb = quantise_band(lo, hi, true);
          lo = cb.lo - 1e-6, hi = cb.hi + 1e-6;
        }
        const double d = !std::isfinite(a) ? HUGE_VAL : a < lo ? lo - a : a > hi ? a - hi : 0.0;
        far = std::max(far, d);
      }
      if (far <= 0.0) continue;
      ++wrong;
      const double spec = ex.specular[3 * i] + ex.specular[3 * i + 1] + ex.specular[3 * i + 2];
      const double diff = ex.diffuse[3 * i] + ex.diffuse[3 * i + 1] + ex.diffuse[3 * i + 2];
      if (spec > 0.02) ++highlight;
      else if (diff > 0.0) ++lit;
      else ++unlit;
      if (far > worst) worst = far, wx = x, wy = y;
    }
  if (wrong == 0) return {};
  const auto pct = [](std::size_t a, std::size_t b) { return b ? 100.0 * double(a) / double(b) : 0.0; };
  std::string parts;
  const auto part = [&](std::size_t n, const char* what) {
    if (n == 0) return;
    parts += fmt::format("{}{} ({:.0f}%)", parts.empty() ? "" : ", ", what, pct(n, wrong));
  };
  part(highlight, "in the highlight");
  part(lit, "on the lit side");
  part(unlit, "on the side facing away from the light");
  // The worst pixel's place on the object, in thirds
  const auto third = [](int v, int lo, int hi, const char* a, const char* b, const char* c) {
    const double f = hi > lo ? double(v - lo) / double(hi - lo) : 0.5;
    return f < 1.0 / 3.0 ? a : f < 2.0 / 3.0 ? b : c;
  };
  std::string place = std::string(third(wy, y0, y1, "top", "middle", "bottom")) + " " + third(wx, x0, x1, "left", "centre", "right");
  if (place == "middle centre") place = "centre";
  return fmt::format("{} of the {} pixels of the object ({:.0f}%), {}; the worst at ({}, {}), {} of the object", wrong, object,
                     pct(wrong, object), parts, wx, wy, place);
}

std::string student_summary(const NamedMistake& nm, const Attribution& at) {
  if (!nm.mistakes.empty()) return "your image looks like a known mistake: " + nm.what;
  std::string out = "your image differs from the expected one by more than GLSL's precision allows";
  if (!at.meaningful) return out;
  std::string terms;
  const auto term = [&](bool has, const char* name, double v) {
    if (!has || std::abs(v - 1.0) <= 0.05) return;
    terms += fmt::format("{}the {} term is {:.0f}% of what it should be", terms.empty() ? "" : "; ", name,
                         std::round(100.0 * v) + 0.0);
  };
  term(at.has_ambient, "ambient", at.ambient);
  term(at.has_diffuse, "diffuse", at.diffuse);
  term(at.has_specular, "specular", at.specular);
  return terms.empty() ? out : out + ": " + terms;
}

std::string student_pass(Verdict v) {
  return v == Verdict::warn ? "correct, though close to the edge of what GLSL's precision allows (a quality warning, full "
                              "points)"
                            : "correct";
}

// "your shader outputs NaN at 1200 of 3000 compared pixels, first at (42, 80): ..." with the
// usual causes for the terms the scene has
std::string nonfinite_reason(const ref::Scene& scene, const ref::Expected& ex, const Image& act, std::size_t count) {
  int fx = -1, fy = -1;
  bool nan = false;
  for (int y = 0; y < ex.height && fx < 0; ++y)
    for (int x = 0; x < ex.width && fx < 0; ++x) {
      const std::size_t i = ex.index(x, y);
      if (ex.coverage[i] != ref::Coverage::full) continue;
      for (int ch = 0; ch < 4; ++ch) {
        const float v = act.rgba[4 * i + static_cast<std::size_t>(ch)];
        if (!std::isfinite(v)) {
          fx = x, fy = y;  // image coordinates, origin top-left, as the comparator reports them
          nan = std::isnan(v);
          break;
        }
      }
    }
  const ref::Effects e = ref::derive_effects(scene);
  std::string cause;
  if (e.has(ref::kSpecular))
    cause = "pow() of a negative number: is r.v (or n.h) clamped at 0 before pow(x, shininess)? ";
  cause += "Also check normalize() of a zero vector and divisions by zero";
  return fmt::format("your shader outputs {} at {} pixel(s){}: {}", nan ? "NaN" : "Inf", count,
                     fx >= 0 ? fmt::format(", first at ({}, {})", fx, fy) : std::string(), cause);
}

void describe_drawing(const ref::Scene& scene, const ref::Expected& ex, const CompareResult& cmp, const Image& actual,
                      Target target, bool eye_space, bool ok, CaseGrade& g) {
  g.max_error = cmp.max_error;
  static const char* ch = "RGBA";
  for (const PixelError& w : cmp.worst_pixels)
    if (w.error > 0.0)
      g.worst.push_back(fmt::format("({}, {}, {}): expected {:.6g}, yours {}", w.x, w.y, ch[w.channel], w.expected,
                                    std::isnan(w.actual)   ? std::string("NaN")
                                    : std::isinf(w.actual) ? std::string(w.actual > 0 ? "Inf" : "-Inf")
                                                           : fmt::format("{:.6g}", w.actual)));
  if (cmp.nonfinite > 0) {
    // NaN or Inf: named as what it is, where it is, and what usually makes it
    g.summary = nonfinite_reason(scene, ex, actual, cmp.nonfinite);
    g.reason = g.summary + " (" + g.reason + ")";
    return;
  }
  const Attribution at = attribute_terms(ex, actual);
  g.attribution = at.describe();
  if (ok) return;
  const NamedMistake nm = name_the_mistake(scene, ex, actual, target, eye_space);
  g.mistake = nm.what;
  g.fix = nm.fix;
  for (ref::Mistake m : nm.mistakes) g.mistake_names.emplace_back(ref::mistake_name(m));
  g.where = where_wrong(ex, actual, target);
  g.summary = student_summary(nm, at);
}

}  // namespace shadecheck
