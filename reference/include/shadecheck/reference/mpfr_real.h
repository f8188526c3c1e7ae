// A high-precision real for the model's oracle: MPFR at 128 bits, with the operators and free
// functions the generic kernel (model.h) needs, so the same illumination code runs in it.
// Links MPFR (target shadecheck::oracle); the reference itself does not.
#pragma once

#include <mpfr.h>

#include <utility>

namespace shadecheck::ref {

class MpReal {
 public:
  static constexpr mpfr_prec_t kBits = 128;

  MpReal() : MpReal(0.0) {}
  MpReal(double d) {  // NOLINT: implicit, as T(0) and literals in the kernel need
    mpfr_init2(v_, kBits);
    mpfr_set_d(v_, d, MPFR_RNDN);
  }
  MpReal(const MpReal& o) {
    mpfr_init2(v_, kBits);
    mpfr_set(v_, o.v_, MPFR_RNDN);
  }
  MpReal& operator=(const MpReal& o) {
    if (this != &o) mpfr_set(v_, o.v_, MPFR_RNDN);
    return *this;
  }
  ~MpReal() { mpfr_clear(v_); }

  [[nodiscard]] double to_double() const { return mpfr_get_d(v_, MPFR_RNDN); }

  friend MpReal operator+(const MpReal& a, const MpReal& b) { return op(mpfr_add, a, b); }
  friend MpReal operator-(const MpReal& a, const MpReal& b) { return op(mpfr_sub, a, b); }
  friend MpReal operator*(const MpReal& a, const MpReal& b) { return op(mpfr_mul, a, b); }
  friend MpReal operator/(const MpReal& a, const MpReal& b) { return op(mpfr_div, a, b); }
  friend MpReal operator-(const MpReal& a) {
    MpReal r;
    mpfr_neg(r.v_, a.v_, MPFR_RNDN);
    return r;
  }
  friend bool operator>(const MpReal& a, const MpReal& b) { return mpfr_greater_p(a.v_, b.v_) != 0; }
  friend bool operator>=(const MpReal& a, const MpReal& b) { return mpfr_greaterequal_p(a.v_, b.v_) != 0; }
  friend bool operator<(const MpReal& a, const MpReal& b) { return mpfr_less_p(a.v_, b.v_) != 0; }
  friend MpReal sqrt(const MpReal& a) {
    MpReal r;
    mpfr_sqrt(r.v_, a.v_, MPFR_RNDN);
    return r;
  }
  friend MpReal pow(const MpReal& a, const MpReal& b) { return op(mpfr_pow, a, b); }

 private:
  template <typename F> static MpReal op(F f, const MpReal& a, const MpReal& b) {
    MpReal r;
    f(r.v_, a.v_, b.v_, MPFR_RNDN);
    return r;
  }
  mpfr_t v_;
};

}  // namespace shadecheck::ref
