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
  std::string out;
  const auto part = [&](bool has, const char* name, double v) {
    if (!has) return;
    if (!out.empty()) out += ", ";
    out += fmt::format("{} {:.0f}%", name, 100.0 * v);
  };
  part(has_ambient, "ambient", ambient);
  part(has_diffuse, "diffuse", diffuse);
  part(has_specular, "specular", specular);
  return out.empty() ? out : out + " of what the model gives";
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
  r.ambient = coef[0], r.diffuse = coef[1], r.specular = coef[2];
  r.has_ambient = has[0], r.has_diffuse = has[1], r.has_specular = has[2];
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

std::string name_the_mistake(const ref::Scene& scene, const ref::Expected& ex, const Image& act, Target t) {
  const double correct = rms(ex, nullptr, act, t);
  std::vector<std::pair<double, const char*>> fits;
  for (ref::Mistake m : ref::all_mistakes()) {
    if (!ref::mistake_applies(m, scene)) continue;
    const ref::Expected v = ref::render_mistake(scene, m);
    fits.emplace_back(rms(ex, &v, act, t), ref::mistake_description(m));
  }
  std::sort(fits.begin(), fits.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // Far better than the correct model, and close in itself
  if (fits.empty() || !(fits[0].first < 0.25 * correct && fits[0].first < 0.02)) return {};
  std::string out = fits[0].second;
  // Mistakes that draw the same image (reflect(l, n) and a reversed v do) are named together
  for (std::size_t k = 1; k < fits.size() && fits[k].first <= fits[0].first + 1e-6; ++k)
    out += std::string("; or, the same image: ") + fits[k].second;
  return out;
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

}  // namespace shadecheck
