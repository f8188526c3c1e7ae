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
// The Rules type scales these: `HighpRules` is the specification; `LooseRules` allows twice
// the error of every rounded operation and 2^-20 more on exp2/log2, the quality-warning band
// (dEQP's QualityWarning): a driver outside the specification but inside this one is suspect,
// not wrong.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "shadecheck/reference/model.h"

namespace shadecheck::ref {

struct HighpRules {
  static constexpr double scale = 1.0;          // multiplies every ULP bound below
  static constexpr double relative = 0.0;       // > 0: one "ULP" is this fraction of the magnitude
  static constexpr double add = 1.0, mul = 1.0, div = 2.5, isqrt = 2.0;
  static constexpr double exp2_ulp = 3.0, exp2_ulp_per_x = 2.0;
  static constexpr double log2_ulp = 3.0, log2_abs = 0x1p-21;
  static constexpr double transcendental_rel = 0.0;  // extra relative error on exp2/log2
  static constexpr double range = 3.40282346638528859812e+38;  // beyond it a result is undefined
};
struct LooseRules : HighpRules {
  static constexpr double scale = 2.0;
  static constexpr double transcendental_rel = 0x1p-20;
};
// ESSL mediump: relative 2^-10 for every operation (ESSL 3.20 section 4.7.3), exp2 and log2
// included; an implementation may still compute it in binary32.
struct MediumpRules : HighpRules {
  static constexpr double relative = 0x1p-10;
  static constexpr double transcendental_rel = 0x1p-10;
  static constexpr double range = 0x1p14;  // ESSL's mediump range: a value beyond it is undefined, not wrong
};
struct MediumpLooseRules : MediumpRules {
  static constexpr double scale = 2.0;
  static constexpr double transcendental_rel = 0x1p-9;
};

inline constexpr double kMinNormal32 = 0x1p-126;
inline constexpr double kMaxFloat32 = 3.40282346638528859812e+38;
inline constexpr double kMaxDivisor32 = 0x1p126;

// One binary32 ULP at magnitude m (m >= 0): the spacing of floats in m's binade.
// From m's exponent bits: 2^(floor(log2 m) - 23), what frexp and ldexp give (m = f 2^e with f in
// [0.5, 1): 2^(e - 24)), at a fraction of their cost; they stay for infinity, whose exponent
// frexp leaves unspecified.
inline double ulp32(double m) {
  if (!(m >= kMinNormal32)) return 0x1p-149;
  if (!(m <= 1.79769313486231570815e+308)) {
    int e = 0;
    std::frexp(m, &e);
    return std::ldexp(1.0, e - 24);
  }
  const std::uint64_t exponent = std::bit_cast<std::uint64_t>(m) & 0x7ff0000000000000ULL;
  return std::bit_cast<double>(exponent - (std::uint64_t{23} << 52));
}

// One rounding of rules R at magnitude m: a binary32 ULP, or the relative precision.
template <typename R> double rounding(double m) { return R::relative > 0.0 ? R::relative * m : ulp32(m); }

// The largest relative size of one rounding of rules R (a binary32 ULP is at most 2^-23 of the
// value it is a ULP of).
template <typename R> constexpr double unit_rounding() { return R::scale * (R::relative > 0.0 ? R::relative : 0x1p-23); }

template <typename R>
struct Band {
  double lo = 0.0, hi = 0.0;
  bool undef = false;  // an operation GLSL leaves undefined may have been reached
  // Set on the three components of a vector that is unit up to rounding (the result of normalize,
  // of reflect on such vectors, or a unit input): every value the vector may take has a length in
  // [1 - slack, 1 + slack] and a direction within `radius` radians of the direction of the
  // components' midpoints. slack < 0: nothing known. Only negation keeps it; every other
  // operation builds a new band without it. The dot product of two such vectors is then bounded
  // by the angle between them (unit_dot below), which the components alone cannot express:
  // near alignment a dot product of unit vectors moves with the square of a direction error.
  double slack = -1.0, radius = 0.0;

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
    if (!(mag() <= R::range))  // kept finite: the value no longer matters, the mark does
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
template <typename R> Band<R> operator-(const Band<R>& a) {
  Band<R> r(-a.hi, -a.lo, a.undef);  // an isometry: a unit vector's marks stay true
  r.slack = a.slack;
  r.radius = a.radius;
  return r;
}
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

namespace detail {
inline double norm3(double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); }
// |a x b| and a.b
inline void cross_dot(const double a[3], const double b[3], double& s, double& d) {
  const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  s = norm3(c[0], c[1], c[2]);
  d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline double angle3(const double a[3], const double b[3]) {
  double s = 0.0, d = 0.0;
  cross_dot(a, b, s, d);
  return std::atan2(s, d);
}

// The marks' small angles without the C library (which the kernel called about a dozen times a
// pixel and light, a sixth of its time). A radius only has to be an upper bound, and tan y >= y on
// [0, pi/2): tan(asin x) = x / sqrt((1 - x)(1 + x)) >= asin x, and s / d = tan(atan2(s, d)) >=
// atan2(s, d) where 0 <= s <= d. The factor 1 + 2^-48 covers their own roundings (at most 3.5
// double roundings, relative). Beyond kSmallAngle (x, or s / d; the marks' radii are usually near
// 1e-7) the C library's asin and atan2, so that tan's excess (a third of x^2, relative) stays
// below 4e-7 of the radius.
inline constexpr double kSmallAngle = 0x1p-10;
inline constexpr double kRoundUp = 1.0 + 0x1p-48;
inline double asin_up(double x) {
  if (x >= 0.0 && x <= kSmallAngle) return x / std::sqrt((1.0 - x) * (1.0 + x)) * kRoundUp;
  return std::asin(x);
}
inline double angle_up(const double a[3], const double b[3]) {
  double s = 0.0, d = 0.0;
  cross_dot(a, b, s, d);
  if (d > 0.0 && s <= kSmallAngle * d) return s / d * kRoundUp;
  return std::atan2(s, d);
}

// The range of cos over [theta - rho, theta + rho] within [0, pi], theta the angle between a and
// b, without atan2 and cos: cos theta = a.b / (|a||b|) and sin theta = |a x b| / (|a||b|) are each
// within 2e-15 of their values (the cross product's cancellation included), cos rho lies in
// [1 - rho^2 / 2, 1 - rho^2 / 2 + rho^4 / 24] and sin rho in [0, rho], and cos(theta -+ rho) =
// cos theta cos rho +- sin theta sin rho. The range reaches 1 where theta <= rho is possible (then
// sin theta <= rho and cos theta > 0) and -1 where theta + rho >= pi is (sin theta <= rho, cos
// theta < 0). kCosErr covers the errors of cos theta and sin theta and the roundings after; sin rho
// taken as rho adds at most rho^3 / 6 (2e-10). False where rho > kSmallAngle or |a||b| is far from
// 1: the caller then takes atan2 and cos.
inline constexpr double kCosErr = 1e-14;
inline bool cos_range(const double a[3], const double b[3], double rho, double& lo, double& hi) {
  const double nn = norm3(a[0], a[1], a[2]) * norm3(b[0], b[1], b[2]);
  if (!(rho >= 0.0 && rho <= kSmallAngle && nn >= 1e-100 && nn <= 1e100)) return false;
  double s = 0.0, d = 0.0;
  cross_dot(a, b, s, d);
  const double c = d / nn, sn = s / nn, r2 = rho * rho;
  const double cos_lo = 1.0 - 0.5 * r2, cos_hi = cos_lo + r2 * r2 / 24.0;  // cos rho within
  const bool near = sn <= rho + kCosErr;
  hi = c > 0.0 && near ? 1.0 : std::min(1.0, c * (c >= 0.0 ? cos_hi : cos_lo) + sn * rho + kCosErr);
  lo = c < 0.0 && near ? -1.0 : std::max(-1.0, c * (c >= 0.0 ? cos_lo : cos_hi) - sn * rho - kCosErr);
  return true;
}
template <typename R> void mids(const Vec3<Band<R>>& v, double m[3]) { m[0] = v.x.mid(), m[1] = v.y.mid(), m[2] = v.z.mid(); }
// The angular radius, about the midpoints' direction, of every vector in the components' box
// (pi where the box may hold the zero vector).
template <typename R> double box_radius(const Vec3<Band<R>>& v) {
  double m[3];
  mids(v, m);
  const double h = 0.5 * norm3(v.x.width(), v.y.width(), v.z.width()), c = norm3(m[0], m[1], m[2]);
  return h < c ? asin_up(h / c) : M_PI;
}
template <typename R> bool marked(const Vec3<Band<R>>& v) { return v.x.slack >= 0.0 && v.y.slack >= 0.0 && v.z.slack >= 0.0; }
template <typename R> double slack_of(const Vec3<Band<R>>& v) { return std::max({v.x.slack, v.y.slack, v.z.slack}); }
template <typename R> double radius_of(const Vec3<Band<R>>& v) { return std::max({v.x.radius, v.y.radius, v.z.radius}); }
}  // namespace detail

// Marks v as unit up to `slack`, with a direction radius of at most `radius` (taking the box's own
// radius where that is smaller).
template <typename R> void mark_unit(Vec3<Band<R>>& v, double slack, double radius = M_PI) {
  const double r = std::min({radius, detail::box_radius(v), M_PI});
  for (Band<R>* c : {&v.x, &v.y, &v.z}) c->slack = slack, c->radius = r;
}

// The dot product of two unit vectors from what is known of their lengths and directions:
// |a||b| cos(angle), the angle within the sum of the radii of the angle between the midpoints,
// widened by the dot's own roundings.
template <typename R> Band<R> unit_dot(const Vec3<Band<R>>& a, const Vec3<Band<R>>& b) {
  double ca[3], cb[3];
  detail::mids(a, ca);
  detail::mids(b, cb);
  const double rho = detail::radius_of(a) + detail::radius_of(b);
  double c_lo = 0.0, c_hi = 0.0;
  if (!detail::cos_range(ca, cb, rho, c_lo, c_hi)) {
    const double theta = detail::angle3(ca, cb);
    c_hi = std::cos(std::max(0.0, theta - rho)), c_lo = std::cos(std::min(M_PI, theta + rho));
  }
  const double sa = detail::slack_of(a), sb = detail::slack_of(b);
  const double l_lo = std::max(0.0, (1.0 - sa) * (1.0 - sb)), l_hi = (1.0 + sa) * (1.0 + sb);
  const double p[4] = {l_lo * c_lo, l_lo * c_hi, l_hi * c_lo, l_hi * c_hi};
  // the products' rounding in double (and, where atan2 and cos are taken, theirs), far below a
  // binary32 rounding, is covered by 1e-15
  return Band<R>(*std::min_element(p, p + 4) - 1e-15, *std::max_element(p, p + 4) + 1e-15)
      .widened(2.0 * (2.0 * R::add + R::mul), l_hi);  // a ULP at m is at least m 2^-24
}

template <typename R> Band<R> intersect(const Band<R>& a, const Band<R>& b) {
  return {std::max(a.lo, b.lo), std::min(a.hi, b.hi), a.undef || b.undef};
}

// dot in any summation order: one rounding per addition at the magnitude of sum |a_i b_i|; for
// two unit vectors, also within unit_dot (both hold every value, so their intersection does).
template <typename R> Band<R> dot(const Vec3<Band<R>>& a, const Vec3<Band<R>>& b) {
  const Band<R> t[3] = {a.x * b.x, a.y * b.y, a.z * b.z};
  const double m = t[0].mag() + t[1].mag() + t[2].mag();
  const Band<R> d =
      Band<R>(t[0].lo + t[1].lo + t[2].lo, t[0].hi + t[1].hi + t[2].hi, t[0].undef || t[1].undef || t[2].undef)
          .widened(2.0 * R::add, m);
  if (!detail::marked(a) || !detail::marked(b)) return d;
  const Band<R> u = unit_dot(a, b);
  if (u.lo > d.hi || u.hi < d.lo) return d;  // cannot happen for sound bands; keep the plain one
  return intersect(d, u);
}

template <typename R> bool normalize_checked(const Vec3<Band<R>>& v, Vec3<Band<R>>& out) {
  const Band<R> len2 = dot(v, v);
  if (!(len2.lo >= kMinNormal32)) {
    // The normal may be zero or flushed: undefined. Values still finite, from the nominal vector.
    out = Vec3<Band<R>>(Band<R>(0.0, 0.0, true));
    return false;
  }
  out = v * inversesqrt(len2);
  // The length: dot(v, v) within 3 roundings of |v|^2, inversesqrt within its own, each component's
  // product within one; the direction: that of some v in its box, turned by the products' roundings
  const double u = unit_rounding<R>();
  const double d_prod = R::mul * u, slack = (0.5 * (2.0 * R::add + R::mul) + R::isqrt) * u * 1.01 + d_prod + 1e-12;
  double cv[3], co[3];
  detail::mids(v, cv);
  detail::mids(out, co);
  const double hv = 0.5 * detail::norm3(v.x.width(), v.y.width(), v.z.width()), nv = detail::norm3(cv[0], cv[1], cv[2]);
  const double radius = hv < nv ? detail::asin_up(hv / nv) + 1.01 * d_prod + detail::angle_up(cv, co) + 1e-12 : M_PI;
  mark_unit(out, slack, radius);
  return true;
}

// reflect(I, N) = I - 2 dot(N, I) N, and for unit I and N its marks. For the exact reflection r*
// of the computed I and N, |r*|^2 = |I|^2 + 4 (N.I)^2 (|N|^2 - 1) exactly; the computed r differs
// from r* by twice the dot's rounding (3 roundings at |N||I|) and one rounding of each product and
// difference (at most 2 and 1 of |r|): 9 roundings. Its direction turns from the reflection of the
// midpoints' directions by at most the radius of I plus twice that of N, and by |r - r*| and the
// part of r* that N's length error adds (2 |N.I| (|N|^2 - 1)).
template <typename R> Vec3<Band<R>> reflect(const Vec3<Band<R>>& i, const Vec3<Band<R>>& n) {
  const Band<R> d = dot(n, i);
  Vec3<Band<R>> r = i - n * (Band<R>(2.0) * d);
  if (!detail::marked(i) || !detail::marked(n)) return r;
  const double si = detail::slack_of(i), sn = detail::slack_of(n), u = unit_rounding<R>();
  const double ni = std::min(d.mag(), (1.0 + si) * (1.0 + sn));  // |N.I| at most
  const double n2 = 2.0 * sn + sn * sn;                           // | |N|^2 - 1 | at most
  const double spread = 4.0 * ni * ni * n2;
  const double e = (2.0 * (2.0 * R::add + R::mul) * (1.0 + sn) * (1.0 + si) + 2.0 * R::mul + R::add) * u * (1.0 + sn) * 1.01;
  const double len_lo = std::sqrt(std::max(0.0, (1.0 - si) * (1.0 - si) - spread)) - e;
  const double len_hi = std::sqrt((1.0 + si) * (1.0 + si) + spread) + e;
  if (!(len_lo > 0.5)) return r;
  double ci[3], cn[3], cr[3];
  detail::mids(i, ci);
  detail::mids(n, cn);
  detail::mids(r, cr);
  const double li = detail::norm3(ci[0], ci[1], ci[2]), ln = detail::norm3(cn[0], cn[1], cn[2]);
  if (!(li > 0.0) || !(ln > 0.0)) return r;
  double ui[3], un[3], ex[3];
  for (int k = 0; k < 3; ++k) ui[k] = ci[k] / li, un[k] = cn[k] / ln;
  const double c = ui[0] * un[0] + ui[1] * un[1] + ui[2] * un[2];
  for (int k = 0; k < 3; ++k) ex[k] = ui[k] - 2.0 * c * un[k];
  const double dev = 2.0 * ni * n2 * (1.0 + sn) + e;  // |computed r - reflection of I by N's direction|
  const double radius = detail::radius_of(i) + 2.0 * detail::radius_of(n) + detail::asin_up(std::min(1.0, dev / len_lo)) +
                        detail::angle_up(ex, cr) + 1e-12;
  mark_unit(r, std::max(1.0 - len_lo, len_hi - 1.0), radius);
  return r;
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
