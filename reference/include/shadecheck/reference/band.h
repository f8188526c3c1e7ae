// GLSL's precision rules as an interval type.
//
// A Band<Rules> holds every value a conforming binary32 (highp) implementation may produce for an
// expression, given the operations that computed it. Each operation takes the exact interval of
// its mathematical result (endpoints in double, whose own rounding is far below a binary32 ULP)
// and widens it by the error the rules allow (MODEL.md, "Accuracy the spec requires of highp"):
//   + - *        correctly rounded: 0.5 ULP. Taken as 1 ULP, so that a shader that associates a
//                sum or a product differently from the reference (a*b*c as a*(b*c)) stays inside;
//   a / b        2.5 ULP, undefined where |b| may lie outside [2^-126, 2^126];
//   inversesqrt  2 ULP, undefined where x <= 2^-126 is possible;
//   sqrt         inherited from 1 / inversesqrt (2 + 2.5 ULP);
//   exp2         (3 + 2|x|) ULP;  log2: 3 ULP, or 2^-21 absolute on [0.5, 2];
//   pow(x, y)    inherited from exp2(y * log2(x)); undefined for x = 0 with y <= 0;
//   dot          any summation order: the exact sum widened by one rounding per addition at
//                the magnitude of the sum of |terms|;
// and every result may be flushed to zero below 2^-126 (2^-126 absolute).
// The Rules type scales these: `HighpRules` is the specification; `LooseRules` allows eight
// times the error of every rounded operation and 2^-16 on exp2/log2, the quality-warning band
// (dEQP's QualityWarning): a driver outside the specification but inside this one is suspect,
// not wrong.
#pragma once

#include <algorithm>
#include <cmath>

#include "shadecheck/reference/model.h"

namespace shadecheck::ref {

struct HighpRules {
  static constexpr double scale = 1.0;          // multiplies every ULP bound below
  static constexpr double relative = 0.0;       // > 0: one "ULP" is this fraction of the magnitude
  static constexpr double add = 1.0, mul = 1.0, div = 2.5, isqrt = 2.0;
  static constexpr double exp2_ulp = 3.0, exp2_ulp_per_x = 2.0;
  static constexpr double log2_ulp = 3.0, log2_abs = 0x1p-21;
  static constexpr double transcendental_rel = 0.0;  // extra relative error on exp2/log2
};
struct LooseRules : HighpRules {
  static constexpr double scale = 8.0;
  static constexpr double transcendental_rel = 0x1p-16;
};
// ESSL mediump: relative 2^-10 for every operation (ESSL 3.20 section 4.7.3), exp2 and log2
// included; an implementation may still compute it in binary32.
struct MediumpRules : HighpRules {
  static constexpr double relative = 0x1p-10;
  static constexpr double transcendental_rel = 0x1p-10;
};
struct MediumpLooseRules : MediumpRules {
  static constexpr double scale = 4.0;
  static constexpr double transcendental_rel = 0x1p-8;
};

inline constexpr double kMinNormal32 = 0x1p-126;
inline constexpr double kMaxFloat32 = 3.40282346638528859812e+38;
inline constexpr double kMaxDivisor32 = 0x1p126;

// One binary32 ULP at magnitude m (m >= 0): the spacing of floats in m's binade.
inline double ulp32(double m) {
  if (!(m >= kMinNormal32)) return 0x1p-149;
  int e = 0;
  std::frexp(m, &e);  // m = f 2^e, f in [0.5, 1): the float exponent is e - 1
  return std::ldexp(1.0, e - 24);
}

// One rounding of rules R at magnitude m: a binary32 ULP, or the relative precision.
template <typename R> double rounding(double m) { return R::relative > 0.0 ? R::relative * m : ulp32(m); }

template <typename R>
struct Band {
  double lo = 0.0, hi = 0.0;
  bool undef = false;  // an operation GLSL leaves undefined may have been reached

  constexpr Band() = default;
  // A constant or an input that is exactly a binary32 value (a uniform, an attribute).
  constexpr Band(double v) : lo(v), hi(v) {}  // NOLINT: implicit, as a literal converts in GLSL
  constexpr Band(double l, double h, bool u = false) : lo(l), hi(h), undef(u) {}
  // The binary32 value the GL receives for a double input: rounding to nearest (and, under
  // relative rules, a conversion to the lower precision: half a rounding).
  static Band input(double v) {
    const Band b(static_cast<double>(static_cast<float>(v)));
    return R::relative > 0.0 ? b.widened(0.5) : b;
  }

  [[nodiscard]] double mid() const { return 0.5 * (lo + hi); }
  [[nodiscard]] double width() const { return hi - lo; }
  [[nodiscard]] double mag() const { return std::max(std::abs(lo), std::abs(hi)); }
  [[nodiscard]] bool contains(double v) const { return v >= lo && v <= hi; }

  // Widened by `ulps` binary32 ULPs at the band's magnitude (or at `at`), and by a flush to zero.
  // A result that may lie beyond binary32's range is undefined (overflow: Inf need not be
  // produced, and what follows from it is open).
  [[nodiscard]] Band widened(double ulps, double at = -1.0) const {
    const double m = at >= 0.0 ? at : mag();
    const double d = ulps * R::scale * rounding<R>(m) + kMinNormal32;
    if (!(mag() <= kMaxFloat32))  // kept finite: the value no longer matters, the mark does
      return {std::max(lo - d, -kMaxFloat32), std::min(hi + d, kMaxFloat32), true};
    return {lo - d, hi + d, undef};
  }
};

template <typename R> Band<R> hull(const Band<R>& a, const Band<R>& b) {
  return {std::min(a.lo, b.lo), std::max(a.hi, b.hi), a.undef || b.undef};
}

template <typename R> Band<R> operator+(const Band<R>& a, const Band<R>& b) {
  return Band<R>(a.lo + b.lo, a.hi + b.hi, a.undef || b.undef).widened(R::add);
}
template <typename R> Band<R> operator-(const Band<R>& a, const Band<R>& b) {
  return Band<R>(a.lo - b.hi, a.hi - b.lo, a.undef || b.undef).widened(R::add);
}
template <typename R> Band<R> operator-(const Band<R>& a) { return {-a.hi, -a.lo, a.undef}; }
template <typename R> Band<R> operator*(const Band<R>& a, const Band<R>& b) {
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return Band<R>(*std::min_element(p, p + 4), *std::max_element(p, p + 4), a.undef || b.undef).widened(R::mul);
}
template <typename R> Band<R> operator/(const Band<R>& a, const Band<R>& b) {
  // Undefined where the divisor may be outside binary32's normal range (or of either sign)
  const bool tiny = b.lo <= kMinNormal32 && b.hi >= -kMinNormal32;
  if (tiny || b.mag() > kMaxDivisor32) return {0.0, 0.0, true};
  const double q[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
  return Band<R>(*std::min_element(q, q + 4), *std::max_element(q, q + 4), a.undef || b.undef).widened(R::div);
}

template <typename R> Band<R> max0(const Band<R>& a) { return {std::max(a.lo, 0.0), std::max(a.hi, 0.0), a.undef}; }

template <typename R> Band<R> inversesqrt(const Band<R>& x) {
  if (!(x.lo > kMinNormal32)) return {0.0, 0.0, true};
  return Band<R>(1.0 / std::sqrt(x.hi), 1.0 / std::sqrt(x.lo), x.undef).widened(R::isqrt);
}
template <typename R> Band<R> sqrt(const Band<R>& x) {
  if (x.hi < 0.0) return {0.0, 0.0, true};
  return Band<R>(std::sqrt(std::max(x.lo, 0.0)), std::sqrt(x.hi), x.undef || x.lo < 0.0).widened(R::isqrt + R::div);
}

// dot in any summation order: one rounding per addition at the magnitude of sum |a_i b_i|
template <typename R> Band<R> dot(const Vec3<Band<R>>& a, const Vec3<Band<R>>& b) {
  const Band<R> t[3] = {a.x * b.x, a.y * b.y, a.z * b.z};
  const double m = t[0].mag() + t[1].mag() + t[2].mag();
  return Band<R>(t[0].lo + t[1].lo + t[2].lo, t[0].hi + t[1].hi + t[2].hi, t[0].undef || t[1].undef || t[2].undef)
      .widened(2.0 * R::add, m);
}

template <typename R> bool normalize_checked(const Vec3<Band<R>>& v, Vec3<Band<R>>& out) {
  const Band<R> len2 = dot(v, v);
  if (!(len2.lo >= kMinNormal32)) {
    // The normal may be zero or flushed: undefined. Values still finite, from the nominal vector.
    out = Vec3<Band<R>>(Band<R>(0.0, 0.0, true));
    return false;
  }
  out = v * inversesqrt(len2);
  return true;
}

// The specular gate: where l.n may be either side of 0, both the lit value and 0 are allowed.
template <typename R, typename F> Vec3<Band<R>> where_positive(const Band<R>& x, F&& value) {
  if (x.hi <= 0.0) return Vec3<Band<R>>(Band<R>(0.0));
  Vec3<Band<R>> v = value();
  if (x.lo > 0.0) return v;
  const Band<R> zero(0.0);
  return {hull(v.x, zero), hull(v.y, zero), hull(v.z, zero)};
}

namespace detail {
// log2 over [lo, hi] (lo > 0) with GLSL's bound: 3 ULP, or 2^-21 absolute on [0.5, 2]
template <typename R> Band<R> log2_band(double lo, double hi) {
  Band<R> L(std::log2(lo), std::log2(hi));
  const bool near_one = hi >= 0.5 && lo <= 2.0;
  const bool far = lo < 0.5 || hi > 2.0;
  double d = 0.0;
  if (near_one) d = std::max(d, R::log2_abs * R::scale);
  if (far) d = std::max(d, R::log2_ulp * R::scale * rounding<R>(L.mag()));
  d += R::transcendental_rel * std::max(L.mag(), 1.0);
  return {L.lo - d, L.hi + d};
}
template <typename R> Band<R> exp2_band(const Band<R>& t) {
  const double ulps = R::exp2_ulp + R::exp2_ulp_per_x * t.mag();
  Band<R> E(std::exp2(t.lo), std::exp2(t.hi), t.undef);
  E = E.widened(ulps);
  const double rel = R::transcendental_rel * E.hi;
  return {std::max(E.lo - rel, 0.0), E.hi + rel, E.undef};
}
}  // namespace detail

// pow(x, y) as exp2(y * log2(x)) with x >= 0 (the callers clamp) and y a constant of the case.
template <typename R> Band<R> pow_checked(const Band<R>& x, const Band<R>& y, bool& undefined) {
  const bool may_be_zero = x.lo <= 0.0;
  if (may_be_zero && y.lo <= 0.0) undefined = true;  // pow(0, y <= 0)
  if (x.hi <= 0.0) return Band<R>(0.0, y.lo <= 0.0 ? 1.0 : 0.0, x.undef);
  // Below the smallest normal, log2 may see a flushed zero: the lower end is then 0
  const double lo = std::max(x.lo, kMinNormal32);
  const Band<R> t = y * detail::log2_band<R>(lo, x.hi);
  Band<R> out = detail::exp2_band<R>(t);
  if (may_be_zero || x.lo < kMinNormal32) out.lo = y.lo <= 0.0 ? std::min(out.lo, 0.0) : 0.0;
  if (y.lo <= 0.0 && may_be_zero) out.hi = std::max(out.hi, 1.0);
  out.undef = out.undef || x.undef || y.undef;
  return out;
}

template <typename R> bool is_undefined(const Vec3<Band<R>>& v) { return v.x.undef || v.y.undef || v.z.undef; }

using HighpBand = Band<HighpRules>;
using LooseBand = Band<LooseRules>;
using MediumpBand = Band<MediumpRules>;
using MediumpLooseBand = Band<MediumpLooseRules>;

}  // namespace shadecheck::ref
