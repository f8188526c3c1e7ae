// The bands' kernel on Highway vectors of doubles (band_lanes.h), compiled once per x86 target
// (band_lanes_ssse3.cpp, band_lanes_avx2.cpp, band_lanes_avx3.cpp; each names its entry in
// SHADECHECK_LANES_ENTRY and is compiled with its target's flags, which Highway reads as the static
// target). Everything here but that entry has internal linkage: the kernel's templates are
// instantiated over types of this file's unnamed namespace, so no inline function compiled for a
// wider target can stand in for another file's copy at link time (the build checks this:
// lanes_objects.cmake).
//
// Every function below is its band.h namesake lane by lane: the same double operations in the
// same order, std::min(a, b) as (b < a ? b : a) and std::max(a, b) as (a < b ? b : a)
// (min_element and max_element keep the first of equals), and the transcendental functions (log2,
// exp2; atan2, asin and cos in the lanes beyond the reach of band.h's bounds for small angles)
// called from the same C library per lane, so that a lane's band is the scalar band bit for bit,
// on every target (IEEE additions, multiplications, divisions and square roots are correctly
// rounded at any width, and -ffp-contract=off keeps them from fusing).
//
// Control flow that band.h takes per value becomes a choice per lane: an undefined normalize
// or division gives the lanes that failed band.h's answer, and the kernel's "undefined" flag,
// a bool for one pixel, is kept per lane in a thread-local mask (`g_flags`), raised only in the
// lanes a branch of the kernel actually runs (where_positive's gate).
#ifndef SHADECHECK_LANES_ENTRY
#error "band_lanes-inl.h is included by a band_lanes_<target>.cpp that names its entry"
#endif

#include "shadecheck/reference/band_lanes.h"
#include "lanes_targets.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <hwy/highway.h>

#include "shadecheck/reference/kernel_inputs.h"
#include "shadecheck/reference/model.h"

namespace shadecheck::ref {

namespace {

namespace hn = hwy::HWY_NAMESPACE;
using DD = hn::ScalableTag<double>;
using DU = hn::RebindToUnsigned<DD>;
using DI = hn::RebindToSigned<DD>;
using VD = hn::Vec<DD>;
using MD = hn::Mask<DD>;
constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);

#define SC_INLINE inline __attribute__((always_inline))

SC_INLINE VD S(double x) { return hn::Set(DD(), x); }
// std::min(a, b) and std::max(a, b): (b < a ? b : a) and (a < b ? b : a), NaNs and signed zeros
// included. x86's MINPD (x, y) is exactly (x < y ? x : y) and MAXPD (x, y) is (x > y ? x : y), so
// there one instruction with the operands swapped is each (a compare and a blend elsewhere)
#if HWY_ARCH_X86
SC_INLINE VD smin(VD a, VD b) { return hn::Min(b, a); }
SC_INLINE VD smax(VD a, VD b) { return hn::Max(b, a); }
#else
SC_INLINE VD smin(VD a, VD b) { return hn::IfThenElse(hn::Lt(b, a), b, a); }
SC_INLINE VD smax(VD a, VD b) { return hn::IfThenElse(hn::Lt(a, b), b, a); }
#endif
SC_INLINE MD none() { return hn::Lt(S(0.0), S(0.0)); }
SC_INLINE MD all() { return hn::Eq(S(0.0), S(0.0)); }

// The kernel's "undefined" per lane, and the lanes the current branch runs in
struct LaneFlags {
  MD undef = none();
  MD active = all();
};
thread_local LaneFlags g_flags;
void flag_undefined(MD lanes) { g_flags.undef = hn::Or(g_flags.undef, hn::And(lanes, g_flags.active)); }

// f applied per lane through the C library (bit-identical to the scalar path)
template <typename F> VD per_lane(VD x, F f) {
  const DD d;
  alignas(64) double a[kMaxLanes];
  hn::Store(x, d, a);
  for (std::size_t i = 0; i < hn::Lanes(d); ++i) a[i] = f(a[i]);
  return hn::Load(d, a);
}
template <typename F> VD per_lane2(VD x, VD y, F f) {
  const DD d;
  alignas(64) double a[kMaxLanes], b[kMaxLanes];
  hn::Store(x, d, a);
  hn::Store(y, d, b);
  for (std::size_t i = 0; i < hn::Lanes(d); ++i) a[i] = f(a[i], b[i]);
  return hn::Load(d, a);
}

// ulp32 (band.h) per lane, from the exponent bits; 2^-24 for infinity (glibc's frexp gives an
// exponent of 0 there), 2^-149 below the normal range and for NaN
SC_INLINE VD ulp32v(VD m) {
  const DD d;
  const DU du;
  const auto bits = hn::And(hn::BitCast(du, m), hn::Set(du, 0x7ff0000000000000ULL));
  VD u = hn::BitCast(d, hn::Sub(bits, hn::Set(du, std::uint64_t{23} << 52)));
  u = hn::IfThenElse(hn::Le(m, S(1.79769313486231570815e+308)), u, S(0x1p-24));
  return hn::IfThenElse(hn::Ge(m, S(kMinNormal32)), u, S(0x1p-149));
}
template <typename R> SC_INLINE VD rounding_v(VD m) {
  if constexpr (R::relative > 0.0) return hn::Mul(S(R::relative), m);
  else return ulp32v(m);
}

template <typename R>
struct VBand {
  VD lo = S(0.0), hi = S(0.0);
  MD undef = none();
  VD slack = S(-1.0), radius = S(0.0);

  VBand() = default;
  VBand(double v) : lo(S(v)), hi(S(v)) {}  // NOLINT: implicit, as Band's
  VBand(VD l, VD h, MD u) : lo(l), hi(h), undef(u) {}
  explicit VBand(const Band<R>& b)
      : lo(S(b.lo)), hi(S(b.hi)), undef(b.undef ? all() : none()), slack(S(b.slack)), radius(S(b.radius)) {}

  [[nodiscard]] VD mid() const { return hn::Mul(S(0.5), hn::Add(lo, hi)); }
  [[nodiscard]] VD width() const { return hn::Sub(hi, lo); }
  [[nodiscard]] VD mag() const { return smax(hn::Abs(lo), hn::Abs(hi)); }

  // Band::widened(ulps, at) with `at` >= 0 taken, else mag(); ulps per lane
  [[nodiscard]] SC_INLINE VBand widened_v(VD ulps, VD at) const {
    const VD m = hn::IfThenElse(hn::Ge(at, S(0.0)), at, mag());
    const VD d = hn::Add(hn::Mul(hn::Mul(ulps, S(R::scale)), rounding_v<R>(m)), S(kMinNormal32));
    const MD over = hn::Not(hn::Le(mag(), S(R::range)));
    VD l = hn::Sub(lo, d), h = hn::Add(hi, d);
    l = hn::IfThenElse(over, smax(l, S(-kMaxFloat32)), l);
    h = hn::IfThenElse(over, smin(h, S(kMaxFloat32)), h);
    return {l, h, hn::Or(undef, over)};
  }
  [[nodiscard]] SC_INLINE VBand widened(double ulps) const { return widened_v(S(ulps), S(-1.0)); }
  [[nodiscard]] SC_INLINE VBand widened(double ulps, VD at) const { return widened_v(S(ulps), at); }
};

template <typename R> SC_INLINE VBand<R> select(MD m, const VBand<R>& a, const VBand<R>& b) {
  VBand<R> r(hn::IfThenElse(m, a.lo, b.lo), hn::IfThenElse(m, a.hi, b.hi),
             hn::Or(hn::And(m, a.undef), hn::AndNot(m, b.undef)));
  r.slack = hn::IfThenElse(m, a.slack, b.slack);
  r.radius = hn::IfThenElse(m, a.radius, b.radius);
  return r;
}

template <typename R> SC_INLINE VBand<R> hull(const VBand<R>& a, const VBand<R>& b) {
  return {smin(a.lo, b.lo), smax(a.hi, b.hi), hn::Or(a.undef, b.undef)};
}
template <typename R> SC_INLINE VBand<R> intersect(const VBand<R>& a, const VBand<R>& b) {
  return {smax(a.lo, b.lo), smin(a.hi, b.hi), hn::Or(a.undef, b.undef)};
}

template <typename R> SC_INLINE VBand<R> operator+(const VBand<R>& a, const VBand<R>& b) {
  return VBand<R>(hn::Add(a.lo, b.lo), hn::Add(a.hi, b.hi), hn::Or(a.undef, b.undef)).widened(R::add);
}
template <typename R> SC_INLINE VBand<R> operator-(const VBand<R>& a, const VBand<R>& b) {
  return VBand<R>(hn::Sub(a.lo, b.hi), hn::Sub(a.hi, b.lo), hn::Or(a.undef, b.undef)).widened(R::add);
}
template <typename R> SC_INLINE VBand<R> operator-(const VBand<R>& a) {
  VBand<R> r(hn::Neg(a.hi), hn::Neg(a.lo), a.undef);
  r.slack = a.slack;
  r.radius = a.radius;
  return r;
}
template <typename R> SC_INLINE VBand<R> operator*(const VBand<R>& a, const VBand<R>& b) {
  const VD p0 = hn::Mul(a.lo, b.lo), p1 = hn::Mul(a.lo, b.hi), p2 = hn::Mul(a.hi, b.lo), p3 = hn::Mul(a.hi, b.hi);
  return VBand<R>(smin(smin(smin(p0, p1), p2), p3), smax(smax(smax(p0, p1), p2), p3), hn::Or(a.undef, b.undef))
      .widened(R::mul);
}
template <typename R> SC_INLINE VBand<R> operator/(const VBand<R>& a, const VBand<R>& b) {
  const MD tiny = hn::And(hn::Le(b.lo, S(kMinNormal32)), hn::Ge(b.hi, S(-kMinNormal32)));
  const MD bad = hn::Or(tiny, hn::Gt(b.mag(), S(kMaxDivisor32)));
  const VD q0 = hn::Div(a.lo, b.lo), q1 = hn::Div(a.lo, b.hi), q2 = hn::Div(a.hi, b.lo), q3 = hn::Div(a.hi, b.hi);
  const VBand<R> q = VBand<R>(smin(smin(smin(q0, q1), q2), q3), smax(smax(smax(q0, q1), q2), q3),
                              hn::Or(a.undef, b.undef))
                         .widened(R::div);
  return select(bad, VBand<R>(S(0.0), S(0.0), all()), q);
}

template <typename R> SC_INLINE VBand<R> max0(const VBand<R>& a) { return {smax(a.lo, S(0.0)), smax(a.hi, S(0.0)), a.undef}; }

template <typename R> SC_INLINE VBand<R> inversesqrt(const VBand<R>& x) {
  const MD bad = hn::Not(hn::Gt(x.lo, S(kMinNormal32)));
  const VBand<R> r = VBand<R>(hn::Div(S(1.0), hn::Sqrt(x.hi)), hn::Div(S(1.0), hn::Sqrt(x.lo)), x.undef).widened(R::isqrt);
  return select(bad, VBand<R>(S(0.0), S(0.0), all()), r);
}
template <typename R> SC_INLINE VBand<R> sqrt(const VBand<R>& x) {
  const MD bad = hn::Lt(x.hi, S(0.0));
  const VBand<R> r = VBand<R>(hn::Sqrt(smax(x.lo, S(0.0))), hn::Sqrt(x.hi), hn::Or(x.undef, hn::Lt(x.lo, S(0.0))))
                         .widened(R::isqrt + R::div);
  return select(bad, VBand<R>(S(0.0), S(0.0), all()), r);
}

template <typename R> using V3 = Vec3<VBand<R>>;

SC_INLINE VD norm3(VD x, VD y, VD z) { return hn::Sqrt(hn::Add(hn::Add(hn::Mul(x, x), hn::Mul(y, y)), hn::Mul(z, z))); }
SC_INLINE void cross_dot(const VD a[3], const VD b[3], VD& s, VD& d) {
  const VD c0 = hn::Sub(hn::Mul(a[1], b[2]), hn::Mul(a[2], b[1]));
  const VD c1 = hn::Sub(hn::Mul(a[2], b[0]), hn::Mul(a[0], b[2]));
  const VD c2 = hn::Sub(hn::Mul(a[0], b[1]), hn::Mul(a[1], b[0]));
  s = norm3(c0, c1, c2);
  d = hn::Add(hn::Add(hn::Mul(a[0], b[0]), hn::Mul(a[1], b[1])), hn::Mul(a[2], b[2]));
}
VD atan2_v(VD s, VD d) { return per_lane2(s, d, [](double y, double x) { return std::atan2(y, x); }); }
VD angle3(const VD a[3], const VD b[3]) {
  VD s, d;
  cross_dot(a, b, s, d);
  return atan2_v(s, d);
}
VD asin_v(VD x) { return per_lane(x, [](double v) { return std::asin(v); }); }
// band.h's asin_up, angle_up and cos_range: the C library only in the lanes beyond their reach
SC_INLINE VD asin_up(VD x) {
  const VD one = S(1.0);
  const MD fast = hn::And(hn::Ge(x, S(0.0)), hn::Le(x, S(detail::kSmallAngle)));
  const VD t = hn::Mul(hn::Div(x, hn::Sqrt(hn::Mul(hn::Sub(one, x), hn::Add(one, x)))), S(detail::kRoundUp));
  if (hn::AllTrue(DD(), fast)) return t;
  return hn::IfThenElse(fast, t, asin_v(x));
}
SC_INLINE VD angle_up(const VD a[3], const VD b[3]) {
  VD s, d;
  cross_dot(a, b, s, d);
  const MD fast = hn::And(hn::Gt(d, S(0.0)), hn::Le(s, hn::Mul(S(detail::kSmallAngle), d)));
  const VD t = hn::Mul(hn::Div(s, d), S(detail::kRoundUp));
  if (hn::AllTrue(DD(), fast)) return t;
  return hn::IfThenElse(fast, t, atan2_v(s, d));
}
SC_INLINE MD cos_range(const VD a[3], const VD b[3], VD rho, VD& lo, VD& hi) {
  const VD nn = hn::Mul(norm3(a[0], a[1], a[2]), norm3(b[0], b[1], b[2]));
  const MD ok = hn::And(hn::And(hn::Ge(rho, S(0.0)), hn::Le(rho, S(detail::kSmallAngle))),
                        hn::And(hn::Ge(nn, S(1e-100)), hn::Le(nn, S(1e100))));
  VD s, d;
  cross_dot(a, b, s, d);
  const VD c = hn::Div(d, nn), sn = hn::Div(s, nn), r2 = hn::Mul(rho, rho);
  const VD cos_lo = hn::Sub(S(1.0), hn::Mul(S(0.5), r2)), cos_hi = hn::Add(cos_lo, hn::Div(hn::Mul(r2, r2), S(24.0)));
  const MD near = hn::Le(sn, hn::Add(rho, S(detail::kCosErr)));
  const MD pos = hn::Ge(c, S(0.0));
  const VD turn = hn::Mul(sn, rho);
  hi = hn::IfThenElse(hn::And(hn::Gt(c, S(0.0)), near), S(1.0),
                      smin(S(1.0), hn::Add(hn::Add(hn::Mul(c, hn::IfThenElse(pos, cos_hi, cos_lo)), turn), S(detail::kCosErr))));
  lo = hn::IfThenElse(hn::And(hn::Lt(c, S(0.0)), near), S(-1.0),
                      smax(S(-1.0), hn::Sub(hn::Sub(hn::Mul(c, hn::IfThenElse(pos, cos_lo, cos_hi)), turn), S(detail::kCosErr))));
  return ok;
}
template <typename R> void mids(const V3<R>& v, VD m[3]) { m[0] = v.x.mid(), m[1] = v.y.mid(), m[2] = v.z.mid(); }
template <typename R> VD box_radius(const V3<R>& v) {
  VD m[3];
  mids(v, m);
  const VD h = hn::Mul(S(0.5), norm3(v.x.width(), v.y.width(), v.z.width())), c = norm3(m[0], m[1], m[2]);
  return hn::IfThenElse(hn::Lt(h, c), asin_up(hn::Div(h, c)), S(M_PI));
}
template <typename R> MD marked(const V3<R>& v) {
  return hn::And(hn::And(hn::Ge(v.x.slack, S(0.0)), hn::Ge(v.y.slack, S(0.0))), hn::Ge(v.z.slack, S(0.0)));
}
template <typename R> VD slack_of(const V3<R>& v) { return smax(smax(v.x.slack, v.y.slack), v.z.slack); }
template <typename R> VD radius_of(const V3<R>& v) { return smax(smax(v.x.radius, v.y.radius), v.z.radius); }

template <typename R> void mark_unit(V3<R>& v, VD slack, VD radius) {
  const VD r = smin(smin(radius, box_radius(v)), S(M_PI));
  for (VBand<R>* c : {&v.x, &v.y, &v.z}) c->slack = slack, c->radius = r;
}

template <typename R> VBand<R> unit_dot(const V3<R>& a, const V3<R>& b) {
  VD ca[3], cb[3];
  mids(a, ca);
  mids(b, cb);
  const VD rho = hn::Add(radius_of(a), radius_of(b));
  VD c_lo, c_hi;
  const MD fast = cos_range(ca, cb, rho, c_lo, c_hi);
  if (!hn::AllTrue(DD(), fast)) {
    const VD theta = angle3(ca, cb);
    const auto cos_v = [](VD x) { return per_lane(x, [](double v) { return std::cos(v); }); };
    c_hi = hn::IfThenElse(fast, c_hi, cos_v(smax(S(0.0), hn::Sub(theta, rho))));
    c_lo = hn::IfThenElse(fast, c_lo, cos_v(smin(S(M_PI), hn::Add(theta, rho))));
  }
  const VD sa = slack_of(a), sb = slack_of(b);
  const VD l_lo = smax(S(0.0), hn::Mul(hn::Sub(S(1.0), sa), hn::Sub(S(1.0), sb)));
  const VD l_hi = hn::Mul(hn::Add(S(1.0), sa), hn::Add(S(1.0), sb));
  const VD p0 = hn::Mul(l_lo, c_lo), p1 = hn::Mul(l_lo, c_hi), p2 = hn::Mul(l_hi, c_lo), p3 = hn::Mul(l_hi, c_hi);
  return VBand<R>(hn::Sub(smin(smin(smin(p0, p1), p2), p3), S(1e-15)),
                  hn::Add(smax(smax(smax(p0, p1), p2), p3), S(1e-15)), none())
      .widened(2.0 * (2.0 * R::add + R::mul), l_hi);
}

template <typename R> VBand<R> dot(const V3<R>& a, const V3<R>& b) {
  const VBand<R> t0 = a.x * b.x, t1 = a.y * b.y, t2 = a.z * b.z;
  const VD m = hn::Add(hn::Add(t0.mag(), t1.mag()), t2.mag());
  const VBand<R> d = VBand<R>(hn::Add(hn::Add(t0.lo, t1.lo), t2.lo), hn::Add(hn::Add(t0.hi, t1.hi), t2.hi),
                              hn::Or(hn::Or(t0.undef, t1.undef), t2.undef))
                         .widened(2.0 * R::add, m);
  const MD both = hn::And(marked(a), marked(b));
  if (hn::AllFalse(DD(), both)) return d;
  const VBand<R> u = unit_dot(a, b);
  const MD disjoint = hn::Or(hn::Gt(u.lo, d.hi), hn::Lt(u.hi, d.lo));
  return select(hn::AndNot(disjoint, both), intersect(d, u), d);
}

template <typename R> bool normalize_checked(const V3<R>& v, V3<R>& out) {
  const VBand<R> len2 = dot(v, v);
  const MD ok = hn::Ge(len2.lo, S(kMinNormal32));
  flag_undefined(hn::Not(ok));
  out = v * inversesqrt(len2);
  const double u = unit_rounding<R>();
  const double d_prod = R::mul * u, slack = (0.5 * (2.0 * R::add + R::mul) + R::isqrt) * u * 1.01 + d_prod + 1e-12;
  VD cv[3], co[3];
  mids(v, cv);
  mids(out, co);
  const VD hv = hn::Mul(S(0.5), norm3(v.x.width(), v.y.width(), v.z.width())), nv = norm3(cv[0], cv[1], cv[2]);
  const VD radius = hn::IfThenElse(
      hn::Lt(hv, nv), hn::Add(hn::Add(hn::Add(asin_up(hn::Div(hv, nv)), S(1.01 * d_prod)), angle_up(cv, co)), S(1e-12)),
      S(M_PI));
  mark_unit(out, S(slack), radius);
  const VBand<R> zero(S(0.0), S(0.0), all());
  out = {select(ok, out.x, zero), select(ok, out.y, zero), select(ok, out.z, zero)};
  return true;  // the lanes that failed are flagged
}

template <typename R> V3<R> reflect(const V3<R>& i, const V3<R>& n) {
  const VBand<R> d = dot(n, i);
  V3<R> r = i - n * (VBand<R>(2.0) * d);
  MD mk = hn::And(marked(i), marked(n));
  if (hn::AllFalse(DD(), mk)) return r;
  const VD si = slack_of(i), sn = slack_of(n), u = S(unit_rounding<R>());
  const VD one = S(1.0), sn1 = hn::Add(one, sn), si1 = hn::Add(one, si);
  const VD ni = smin(d.mag(), hn::Mul(si1, sn1));
  const VD n2 = hn::Add(hn::Mul(S(2.0), sn), hn::Mul(sn, sn));
  const VD spread = hn::Mul(hn::Mul(hn::Mul(S(4.0), ni), ni), n2);
  const VD e = hn::Mul(
      hn::Mul(hn::Mul(hn::Add(hn::Add(hn::Mul(hn::Mul(S(2.0 * (2.0 * R::add + R::mul)), sn1), si1), S(2.0 * R::mul)),
                              S(R::add)),
                      u),
              sn1),
      S(1.01));
  const VD si_1 = hn::Sub(one, si);
  const VD len_lo = hn::Sub(hn::Sqrt(smax(S(0.0), hn::Sub(hn::Mul(si_1, si_1), spread))), e);
  const VD len_hi = hn::Add(hn::Sqrt(hn::Add(hn::Mul(si1, si1), spread)), e);
  mk = hn::And(mk, hn::Gt(len_lo, S(0.5)));
  VD ci[3], cn[3], cr[3];
  mids(i, ci);
  mids(n, cn);
  mids(r, cr);
  const VD li = norm3(ci[0], ci[1], ci[2]), ln = norm3(cn[0], cn[1], cn[2]);
  mk = hn::And(mk, hn::And(hn::Gt(li, S(0.0)), hn::Gt(ln, S(0.0))));
  VD ui[3], un[3], ex[3];
  for (int k = 0; k < 3; ++k) ui[k] = hn::Div(ci[k], li), un[k] = hn::Div(cn[k], ln);
  const VD c = hn::Add(hn::Add(hn::Mul(ui[0], un[0]), hn::Mul(ui[1], un[1])), hn::Mul(ui[2], un[2]));
  for (int k = 0; k < 3; ++k) ex[k] = hn::Sub(ui[k], hn::Mul(hn::Mul(S(2.0), c), un[k]));
  const VD dev = hn::Add(hn::Mul(hn::Mul(hn::Mul(S(2.0), ni), n2), sn1), e);
  const VD radius = hn::Add(
      hn::Add(hn::Add(hn::Add(radius_of(i), hn::Mul(S(2.0), radius_of(n))), asin_up(smin(one, hn::Div(dev, len_lo)))),
              angle_up(ex, cr)),
      S(1e-12));
  V3<R> marked_r = r;
  mark_unit(marked_r, smax(hn::Sub(one, len_lo), hn::Sub(len_hi, one)), radius);
  return {select(mk, marked_r.x, r.x), select(mk, marked_r.y, r.y), select(mk, marked_r.z, r.z)};
}

template <typename R, typename F> V3<R> where_positive(const VBand<R>& x, F&& value) {
  const MD lit = hn::Not(hn::Le(x.hi, S(0.0)));  // band.h returns zero where x.hi <= 0
  if (hn::AllFalse(DD(), lit)) return V3<R>(VBand<R>(0.0));
  const MD outer = g_flags.active;
  g_flags.active = hn::And(outer, lit);
  const V3<R> v = value();
  g_flags.active = outer;
  const MD positive = hn::Gt(x.lo, S(0.0));
  const VBand<R> zero(0.0);
  const auto one = [&](const VBand<R>& c) { return select(lit, select(positive, c, hull(c, zero)), zero); };
  return {one(v.x), one(v.y), one(v.z)};
}

template <typename R> VBand<R> log2_band(VD lo, VD hi) {
  const auto log2_v = [](VD x) { return per_lane(x, [](double v) { return std::log2(v); }); };
  const VBand<R> L(log2_v(lo), log2_v(hi), none());
  const MD near_one = hn::And(hn::Ge(hi, S(0.5)), hn::Le(lo, S(2.0)));
  const MD far = hn::Or(hn::Lt(lo, S(0.5)), hn::Gt(hi, S(2.0)));
  VD d = S(0.0);
  d = hn::IfThenElse(near_one, smax(d, S(R::log2_abs * R::scale)), d);
  d = hn::IfThenElse(far, smax(d, hn::Mul(S(R::log2_ulp * R::scale), rounding_v<R>(L.mag()))), d);
  d = hn::Add(d, hn::Mul(S(R::transcendental_rel), smax(L.mag(), S(1.0))));
  return {hn::Sub(L.lo, d), hn::Add(L.hi, d), none()};
}
template <typename R> VBand<R> exp2_band(const VBand<R>& t) {
  const auto exp2_v = [](VD x) { return per_lane(x, [](double v) { return std::exp2(v); }); };
  const VD ulps = hn::Add(S(R::exp2_ulp), hn::Mul(S(R::exp2_ulp_per_x), t.mag()));
  VBand<R> E(exp2_v(t.lo), exp2_v(t.hi), t.undef);
  E = E.widened_v(ulps, S(-1.0));
  const VD rel = hn::Mul(S(R::transcendental_rel), E.hi);
  return {smax(hn::Sub(E.lo, rel), S(0.0)), hn::Add(E.hi, rel), E.undef};
}

template <typename R> VBand<R> pow_checked(const VBand<R>& x, const VBand<R>& y, bool& /*per lane: g_flags*/) {
  const MD may_be_zero = hn::Le(x.lo, S(0.0)), y_nonpos = hn::Le(y.lo, S(0.0));
  flag_undefined(hn::And(may_be_zero, y_nonpos));
  const MD dark = hn::Le(x.hi, S(0.0));
  const VBand<R> at_zero(S(0.0), hn::IfThenElse(y_nonpos, S(1.0), S(0.0)), x.undef);
  const VD lo = smax(x.lo, S(kMinNormal32));
  const VBand<R> t = y * log2_band<R>(lo, x.hi);
  VBand<R> out = exp2_band<R>(t);
  const MD low = hn::Or(may_be_zero, hn::Lt(x.lo, S(kMinNormal32)));
  out.lo = hn::IfThenElse(low, hn::IfThenElse(y_nonpos, smin(out.lo, S(0.0)), S(0.0)), out.lo);
  out.hi = hn::IfThenElse(hn::And(y_nonpos, may_be_zero), smax(out.hi, S(1.0)), out.hi);
  out.undef = hn::Or(hn::Or(out.undef, x.undef), y.undef);
  return select(dark, at_zero, out);
}

// Per lane in g_flags and the bands' marks; never for the whole vector
template <typename R> bool is_undefined(const V3<R>&) { return false; }

template <typename R> MD any_undef(const V3<R>& v) { return hn::Or(hn::Or(v.x.undef, v.y.undef), v.z.undef); }

// tab[at + offset] per lane; where every lane's `at` is the same (`same`: one triangle across the
// vector, as on a large triangle's run of pixels), a broadcast of that element instead of a gather
SC_INLINE VD gather(const double* tab, hn::Vec<DI> at, std::int64_t offset, bool same) {
  if (same) return S(tab[hn::GetLane(at) + offset]);
  return hn::GatherIndex(DD(), tab, hn::Add(at, hn::Set(DI(), offset)));
}
// Whether every lane of v holds the same
SC_INLINE bool uniform(hn::Vec<DI> v) { return hn::AllTrue(DI(), hn::Eq(v, hn::Set(DI(), hn::GetLane(v)))); }
// A mask's lanes from i0 as bools, those of the batch's n jobs (the padded lanes are dropped)
SC_INLINE void store_flags(MD m, bool* out, int i0, int n) {
  alignas(64) double bits[kMaxLanes];
  hn::Store(hn::VecFromMask(DD(), m), DD(), bits);
  for (std::size_t j = 0; j < hn::Lanes(DD()) && i0 + static_cast<int>(j) < n; ++j) {
    std::uint64_t u = 0;
    std::memcpy(&u, &bits[j], sizeof u);
    out[i0 + j] = u != 0;
  }
}

// The rasterizer's interpolate() of one component, lane by lane: the three vertices' bands of
// it gathered from the table at `at` (per lane), weighted by the barycentrics, then widened by
// the barycentrics' uncertainty and the interpolators' binary32 arithmetic
template <typename R>
SC_INLINE VBand<R> interpolate_v(const double* tab, const hn::Vec<DI> at[3], const VD bary[3], VD db, VD kappa, VD reach,
                                 bool same) {
  VD lo = S(0.0), hi = S(0.0), vmin = S(0.0), vmax = S(0.0), mag = S(0.0);
  MD undef = none();
  for (int i = 0; i < 3; ++i) {
    const VD l = gather(tab, at[i], 0, same), h = gather(tab, at[i], 1, same), u = gather(tab, at[i], 2, same);
    if (i == 0) vmin = l, vmax = h;
    const VD bl = hn::Mul(bary[i], l), bh = hn::Mul(bary[i], h);
    lo = hn::Add(lo, smin(bl, bh));
    hi = hn::Add(hi, smax(bl, bh));
    vmin = smin(vmin, l);
    vmax = smax(vmax, h);
    mag = smax(mag, smax(hn::Abs(l), hn::Abs(h)));
    undef = hn::Or(undef, hn::Gt(u, S(0.0)));
  }
  const VD spread = hn::Sub(vmax, vmin);
  const VD dd = hn::Add(hn::Add(hn::Mul(hn::Mul(S(2.0), db), spread),
                                hn::Mul(S(16.0 * R::scale), ulp32v(hn::Add(hn::Mul(mag, kappa), hn::Mul(spread, reach))))),
                        hn::Mul(S(0.5 * R::relative), mag));
  return VBand<R>(hn::Sub(lo, dd), hn::Add(hi, dd), undef);
}

// The double value on the lanes: model.h's operations on doubles, lane by lane (IEEE operations,
// correctly rounded at any width; pow from the C library per lane), with the kernel's choices
// per value made per lane as for the bands: "undefined" in g_flags, raised only in the lanes a
// branch runs
struct VDbl {
  VD v;
  VDbl() : v(S(0.0)) {}
  VDbl(double x) : v(S(x)) {}  // NOLINT: implicit, as a double literal converts
  explicit VDbl(VD x) : v(x) {}
};
SC_INLINE VDbl operator+(VDbl a, VDbl b) { return VDbl(hn::Add(a.v, b.v)); }
SC_INLINE VDbl operator-(VDbl a, VDbl b) { return VDbl(hn::Sub(a.v, b.v)); }
SC_INLINE VDbl operator-(VDbl a) { return VDbl(hn::Neg(a.v)); }
SC_INLINE VDbl operator*(VDbl a, VDbl b) { return VDbl(hn::Mul(a.v, b.v)); }
SC_INLINE VDbl operator/(VDbl a, VDbl b) { return VDbl(hn::Div(a.v, b.v)); }
SC_INLINE VDbl sqrt(VDbl x) { return VDbl(hn::Sqrt(x.v)); }
SC_INLINE VDbl choose(MD m, VDbl a, VDbl b) { return VDbl(hn::IfThenElse(m, a.v, b.v)); }
// a > 0 ? a : 0
SC_INLINE VDbl max0(VDbl a) { return choose(hn::Gt(a.v, S(0.0)), a, VDbl(0.0)); }
// model.h's normalize_checked: zero and undefined where dot(v, v) is below binary32's normal range
// (or NaN), else v * (1 / sqrt(dot(v, v)))
bool normalize_checked(const Vec3<VDbl>& v, Vec3<VDbl>& out) {
  const VDbl len2 = dot(v, v);
  const MD ok = hn::Ge(len2.v, S(kMinNormalF32));
  flag_undefined(hn::Not(ok));
  const VDbl s = VDbl(1.0) / sqrt(len2);
  out = {choose(ok, v.x * s, VDbl(0.0)), choose(ok, v.y * s, VDbl(0.0)), choose(ok, v.z * s, VDbl(0.0))};
  return true;  // the lanes that failed are flagged
}
// The value where x > 0, zero elsewhere; the lanes where it is not are not the branch's
template <typename F> Vec3<VDbl> where_positive(const VDbl& x, F&& value) {
  const MD lit = hn::Gt(x.v, S(0.0));
  if (hn::AllFalse(DD(), lit)) return Vec3<VDbl>(VDbl(0.0));
  const MD outer = g_flags.active;
  g_flags.active = hn::And(outer, lit);
  const Vec3<VDbl> v = value();
  g_flags.active = outer;
  return {choose(lit, v.x, VDbl(0.0)), choose(lit, v.y, VDbl(0.0)), choose(lit, v.z, VDbl(0.0))};
}
// model.h's pow_checked: pow(x, y) where x > 0; else 0 where y > 0, else 1 and undefined
VDbl pow_checked(VDbl x, VDbl y, bool& /*per lane: g_flags*/) {
  const MD x_pos = hn::Gt(x.v, S(0.0)), y_pos = hn::Gt(y.v, S(0.0));
  flag_undefined(hn::Not(hn::Or(x_pos, y_pos)));
  const VD p = per_lane2(x.v, y.v, [](double a, double e) { return a > 0.0 ? std::pow(a, e) : 0.0; });
  return VDbl(hn::IfThenElse(x_pos, p, hn::IfThenElse(y_pos, S(0.0), S(1.0))));
}

// The value of the lanes from i0 that ask for it (BandLaneBatch::value): evaluate's per-fragment
// path, lane by lane: position, normal and colour interpolated ((v0 b0 + v1 b1) + v2 b2, as GLM
// adds), the normal negated on a back face, then the double kernel
template <typename R>
void value_lanes(BandLaneBatch<R>& b, int i0, const LightingT<VDbl>& lighting, KernelFn<VDbl> kernel,
                 const MaterialT<VDbl>& m, const VD bary[3], MD back, bool same) {
  const DD d;
  const DI di;
  hn::Vec<DI> vtx[3];
  for (int k = 0; k < 3; ++k) vtx[k] = hn::LoadU(di, &b.value_vertex[k][i0]);
  const auto at = [&](int offset) {
    VDbl sum;
    for (int k = 0; k < 3; ++k) {
      const VDbl term(hn::Mul(gather(b.value_vertices, vtx[k], offset, same), bary[k]));
      sum = k == 0 ? term : sum + term;
    }
    return sum;
  };
  const auto attribute = [&](int first) { return Vec3<VDbl>(at(first), at(first + 1), at(first + 2)); };
  const Vec3<VDbl> p = attribute(kValueP);
  Vec3<VDbl> n = attribute(kValueN);
  n = {choose(back, -n.x, n.x), choose(back, -n.y, n.y), choose(back, -n.z, n.z)};
  MaterialT<VDbl> mat = m;
  if (b.base_from_vertex) mat.ka = mat.kd = attribute(kValueColor);
  g_flags = LaneFlags{};
  const Shade<VDbl> sh = kernel(lighting, mat, p, n);
  const Vec3<VDbl> rgb = sh.total();
  MD undefined = g_flags.undef;
  for (int k = 0; k < 3; ++k)
    undefined = hn::Or(undefined, hn::Gt(gather(b.value_vertices, vtx[k], kValueNormalUndefined, same), S(0.0)));
  const VDbl* c[3] = {&rgb.x, &rgb.y, &rgb.z};
  for (int k = 0; k < 3; ++k) hn::StoreU(c[k]->v, d, &b.value_rgb[k][i0]);  // (padded, as the bands)
  store_flags(undefined, b.value_undefined, i0, b.n);
}

template <typename R>
void band_lanes(BandLaneBatch<R>& b) {
  using B = VBand<R>;
  const DD d;
  const DI di;
  const std::size_t L = hn::Lanes(d);
  const LightingT<B> lighting = convert_lighting<B>(*b.lighting, [](const Band<R>& x) { return B(x); });
  const KernelFn<B> kernel = kernel_for<B>(b.mask);
  MaterialT<B> m;
  m.ka = {B(b.material.ka.x), B(b.material.ka.y), B(b.material.ka.z)};
  m.kd = {B(b.material.kd.x), B(b.material.kd.y), B(b.material.kd.z)};
  m.ks = {B(b.material.ks.x), B(b.material.ks.y), B(b.material.ks.z)};
  m.shininess = B(b.material.shininess);
  // The value's lighting, kernel and material, where the batch asks for values
  LightingT<VDbl> v_lighting;
  KernelFn<VDbl> v_kernel = nullptr;
  MaterialT<VDbl> v_m;
  if (b.value_lighting) {
    v_lighting = convert_lighting<VDbl>(*b.value_lighting, [](double x) { return VDbl(x); });
    v_kernel = kernel_for<VDbl>(b.value_mask);
    const MaterialT<double>& vm = b.value_material;
    v_m.ka = {VDbl(vm.ka.x), VDbl(vm.ka.y), VDbl(vm.ka.z)};
    v_m.kd = {VDbl(vm.kd.x), VDbl(vm.kd.y), VDbl(vm.kd.z)};
    v_m.ks = {VDbl(vm.ks.x), VDbl(vm.ks.y), VDbl(vm.ks.z)};
    v_m.shininess = VDbl(vm.shininess);
  }
  // The last vector's lanes past the batch repeat its last surface (their results are dropped)
  const int padded = static_cast<int>((static_cast<std::size_t>(b.n) + L - 1) / L * L);
  for (int j = b.n; j < padded && b.n > 0; ++j) {
    for (int k = 0; k < 3; ++k) b.vertex[k][j] = b.vertex[k][b.n - 1], b.bary[k][j] = b.bary[k][b.n - 1];
    b.db[j] = b.db[b.n - 1], b.kappa[j] = b.kappa[b.n - 1], b.reach[j] = b.reach[b.n - 1];
    b.normal[j] = b.normal[b.n - 1], b.side[j] = b.side[b.n - 1];
    for (int k = 0; k < 3; ++k) b.value_vertex[k][j] = b.value_vertex[k][b.n - 1];
    b.value[j] = false;
  }
  for (int i0 = 0; i0 < b.n; i0 += static_cast<int>(L)) {
    hn::Vec<DI> vtx[3];
    VD bary[3];
    for (int k = 0; k < 3; ++k) vtx[k] = hn::LoadU(di, &b.vertex[k][i0]), bary[k] = hn::LoadU(d, &b.bary[k][i0]);
    const VD db = hn::LoadU(d, &b.db[i0]), kappa = hn::LoadU(d, &b.kappa[i0]), reach = hn::LoadU(d, &b.reach[i0]);
    // One triangle across the vector: its vertices' elements broadcast, not gathered (the normal's
    // where every lane lights the same one too: a raw normal's jobs alternate with the others)
    const bool same = uniform(vtx[0]) && uniform(vtx[1]) && uniform(vtx[2]);
    const hn::Vec<DI> normal = hn::LoadU(di, &b.normal[i0]);
    // Component c of the attribute whose first element is `first` (per lane)
    const auto component = [&](hn::Vec<DI> first, int c, bool one) {
      hn::Vec<DI> at[3];
      for (int k = 0; k < 3; ++k) at[k] = hn::Add(vtx[k], hn::Add(first, hn::Set(di, 3 * c)));
      return interpolate_v<R>(b.vertices, at, bary, db, kappa, reach, one);
    };
    const auto attribute = [&](hn::Vec<DI> first, bool one) {
      return V3<R>(component(first, 0, one), component(first, 1, one), component(first, 2, one));
    };
    const V3<R> p = attribute(hn::Set(di, 3 * kLaneAttrP), same);
    V3<R> n = attribute(normal, same && uniform(normal));
    const MD back = hn::Lt(hn::LoadU(d, &b.side[i0]), S(0.0));
    if (v_kernel && std::find(b.value + i0, b.value + i0 + L, true) != b.value + i0 + L)
      value_lanes<R>(b, i0, v_lighting, v_kernel, v_m, bary, back, same);
    n = {select(back, -n.x, n.x), select(back, -n.y, n.y), select(back, -n.z, n.z)};
    MaterialT<B> mat = m;
    if (b.base_from_vertex) mat.ka = mat.kd = attribute(hn::Set(di, 3 * kLaneAttrColor), same);
    g_flags = LaneFlags{};
    const Shade<B> sh = kernel(lighting, mat, p, n);
    const V3<R> rgb = sh.total();
    const MD undefined =
        hn::Or(g_flags.undef, hn::Or(hn::Or(any_undef(sh.ambient), any_undef(sh.diffuse)), any_undef(sh.specular)));
    // (whole vectors: the arrays hold the padded lanes too)
    const B* out[3] = {&rgb.x, &rgb.y, &rgb.z};
    for (int k = 0; k < 3; ++k) hn::StoreU(out[k]->lo, d, &b.lo[k][i0]), hn::StoreU(out[k]->hi, d, &b.hi[k][i0]);
    store_flags(undefined, b.undefined, i0, b.n);
  }
}

// band_lanes.h's VertexTableJob: raster.cpp's transform, eye_relative and normalize_checked on
// the vertices' bands and, per vertex, the kernel there, lane by lane (the same VBand operations
// as the pixels' kernel, so band.h's)
template <typename R>
void vertex_table(const VertexTableJob<R>& job) {
  using B = VBand<R>;
  const DD d;
  const std::size_t L = hn::Lanes(d);
  alignas(64) double lo[kMaxLanes], hi[kMaxLanes], un[kMaxLanes];
  // Per vertex: the lighting, the kernel and the material (its colour per vertex, below)
  LightingT<B> lighting;
  KernelFn<B> kernel = nullptr;
  MaterialT<B> material;
  if (job.lighting) {
    lighting = convert_lighting<B>(*job.lighting, [](const Band<R>& x) { return B(x); });
    kernel = kernel_for<B>(job.mask);
    const MaterialT<Band<R>>& jm = job.material;
    material.ka = {B(jm.ka.x), B(jm.ka.y), B(jm.ka.z)};
    material.kd = {B(jm.kd.x), B(jm.kd.y), B(jm.kd.z)};
    material.ks = {B(jm.ks.x), B(jm.ks.y), B(jm.ks.z)};
    material.shininess = B(jm.shininess);
  }
  for (std::size_t i0 = job.begin; i0 < job.end; i0 += L) {
    const std::size_t m = std::min(L, job.end - i0);
    // (the last vector's lanes past `end` repeat its last vertex; they are not written)
    const auto input = [&](std::size_t k) {
      for (std::size_t j = 0; j < L; ++j) {
        const double* in = job.inputs + 12 * (i0 + std::min(j, m - 1)) + 2 * k;
        lo[j] = in[0], hi[j] = in[1];
      }
      return B(hn::Load(d, lo), hn::Load(d, hi), none());
    };
    const V3<R> p(input(0), input(1), input(2)), n(input(3), input(4), input(5));
    const auto transform = [](const Band<R>(*mtx)[3], bool translate, const V3<R>& x) {
      B r[3];
      for (int row = 0; row < 3; ++row) {
        B acc = B(mtx[0][row]) * x.x + B(mtx[1][row]) * x.y + B(mtx[2][row]) * x.z;
        if (translate) acc = acc + B(mtx[3][row]);
        r[row] = acc;
      }
      return V3<R>(r[0], r[1], r[2]);
    };
    V3<R> pos = transform(job.model, true, p);
    if (job.eye_relative) {
      B* c[3] = {&pos.x, &pos.y, &pos.z};
      for (int k = 0; k < 3; ++k) *c[k] = c[k]->widened(R::add, hn::Abs(hn::Sub(c[k]->mid(), S(job.eye[k]))));
    }
    const V3<R> raw = transform(job.normal, false, n);
    g_flags = LaneFlags{};
    V3<R> unit;
    normalize_checked(raw, unit);
    if (kernel) {  // per vertex: the lit colour of each side (of the bands, only their marks of undefined)
      MaterialT<B> mat = material;
      if (job.base_from_vertex) {
        const auto colour = [&](std::size_t k) {
          for (std::size_t j = 0; j < L; ++j) {
            const double* in = job.colours + 6 * (i0 + std::min(j, m - 1)) + 2 * k;
            lo[j] = in[0], hi[j] = in[1];
          }
          return B(hn::Load(d, lo), hn::Load(d, hi), none());
        };
        mat.ka = mat.kd = V3<R>(colour(0), colour(1), colour(2));
      }
      for (int side = 0; side < (job.two_sided ? 2 : 1); ++side) {
        g_flags = LaneFlags{};
        const V3<R> rgb = kernel(lighting, mat, pos, side == 0 ? unit : -unit).total();
        const B* comp[3] = {&rgb.x, &rgb.y, &rgb.z};
        for (int k = 0; k < 3; ++k) {
          hn::Store(comp[k]->lo, d, lo), hn::Store(comp[k]->hi, d, hi);
          hn::Store(hn::IfThenElse(comp[k]->undef, S(1.0), S(0.0)), d, un);
          for (std::size_t j = 0; j < m; ++j) {
            double* o = job.lit + 18 * (i0 + j) + 9 * static_cast<std::size_t>(side) + 3 * static_cast<std::size_t>(k);
            o[0] = lo[j], o[1] = hi[j], o[2] = un[j];
          }
        }
      }
      continue;
    }
    const V3<R>* attr[3] = {&pos, &unit, &raw};
    const int first[3] = {kLaneAttrP, kLaneAttrN, kLaneAttrNRaw};
    for (int a = 0; a < 3; ++a) {
      const B* comp[3] = {&attr[a]->x, &attr[a]->y, &attr[a]->z};
      for (int k = 0; k < 3; ++k) {
        hn::Store(comp[k]->lo, d, lo), hn::Store(comp[k]->hi, d, hi);
        hn::Store(hn::IfThenElse(comp[k]->undef, S(1.0), S(0.0)), d, un);
        for (std::size_t j = 0; j < m; ++j) {
          double* o = job.table + 3 * (kLaneAttrs * (i0 + j) + static_cast<std::size_t>(first[a] + k));
          o[0] = lo[j], o[1] = hi[j], o[2] = un[j];
        }
      }
    }
  }
}

void min_max(const double* a, const double* b, double* lo, double* hi, std::size_t n) {
  const DD d;
  const std::size_t L = hn::Lanes(d);
  alignas(64) double x[kMaxLanes], y[kMaxLanes], mn[kMaxLanes], mx[kMaxLanes];
  for (std::size_t i0 = 0; i0 < n; i0 += L) {
    const std::size_t m = std::min(L, n - i0);
    std::fill(x, x + L, 0.0), std::fill(y, y + L, 0.0);
    std::copy(a + i0, a + i0 + m, x), std::copy(b + i0, b + i0 + m, y);
    hn::Store(smin(hn::Load(d, x), hn::Load(d, y)), d, mn);
    hn::Store(smax(hn::Load(d, x), hn::Load(d, y)), d, mx);
    std::copy(mn, mn + m, lo + i0), std::copy(mx, mx + m, hi + i0);
  }
}

}  // namespace

const BandLanes& SHADECHECK_LANES_ENTRY() {
  static const BandLanes lanes{&band_lanes<HighpRules>,
                               &band_lanes<LooseRules>,
                               &band_lanes<MediumpRules>,
                               &band_lanes<MediumpLooseRules>,
                               hwy::TargetName(HWY_TARGET),
                               static_cast<int>(hn::Lanes(DD())),
                               &min_max,
                               &vertex_table<HighpRules>,
                               &vertex_table<LooseRules>,
                               &vertex_table<MediumpRules>,
                               &vertex_table<MediumpLooseRules>};
  return lanes;
}

}  // namespace shadecheck::ref
