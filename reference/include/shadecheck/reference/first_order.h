// A first-order error bound from GLSL's rules, against which the bands are measured.
//
// `Lin` is a double value recorded on a tape with every operation that computed it and the error
// HighpRules allows that operation (band.h: + - * one ULP at the result, / 2.5, inversesqrt 2,
// sqrt 4.5, log2 3 ULP or 2^-21 absolute on [0.5, 2], exp2 (3 + 2|x|) ULP), plus the error
// sources of the inputs (a rounded unit vector, where a pixel lies in its triangle). The bound
// of a result is the sum over every source of |d result / d source| times the source's size: the
// linearisation of the computation, exact in its dependencies (a vector's error turns a dot
// product of unit vectors by the sine of the angle between them, not by the error itself), blind
// to what is second order. A band much wider than this is wider than the arithmetic needs; a
// band narrower than it is suspect. Where a kink of the model (max at 0, the specular gate) lies
// within a few bounds of its argument, the linearisation does not hold: the value is marked.
//
// One tape per thread (Tape::Scope); not for the reference's own images: for the benchmark and
// the tests that keep the bands honest.
#pragma once

#include <cmath>
#include <vector>

#include "shadecheck/reference/band.h"
#include "shadecheck/reference/model.h"

namespace shadecheck::ref {

struct Tape {
  struct Node {
    int a = -1, b = -1;         // parents (-1: none)
    double da = 0.0, db = 0.0;  // d node / d parent
    double eps = 0.0;           // size of the node's own error source
  };
  std::vector<Node> nodes;
  bool kink = false;  // some kink of the model lies within the error of its argument

  static Tape*& current() {
    thread_local Tape* t = nullptr;
    return t;
  }
  struct Scope {
    Tape* prev;
    explicit Scope(Tape& t) : prev(current()) { current() = &t; }
    ~Scope() { current() = prev; }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
  };
  int add(int a, double da, int b, double db, double eps) {
    nodes.push_back({a, b, da, db, eps});
    return static_cast<int>(nodes.size()) - 1;
  }
  // sum |d out / d source| * eps over every source out depends on
  double bound(int out) {
    if (out < 0) return 0.0;
    adj_.assign(static_cast<std::size_t>(out) + 1, 0.0);
    adj_[static_cast<std::size_t>(out)] = 1.0;
    double f = 0.0;
    for (int n = out; n >= 0; --n) {
      const double g = adj_[static_cast<std::size_t>(n)];
      if (g == 0.0) continue;
      const Node& k = nodes[static_cast<std::size_t>(n)];
      f += std::abs(g) * k.eps;
      if (k.a >= 0) adj_[static_cast<std::size_t>(k.a)] += g * k.da;
      if (k.b >= 0) adj_[static_cast<std::size_t>(k.b)] += g * k.db;
    }
    return f;
  }
  void clear() {
    nodes.clear();
    kink = false;
  }

 private:
  std::vector<double> adj_;
};

struct Lin {
  double v = 0.0;
  int id = -1;  // node on the tape; -1: an exact constant or input

  constexpr Lin() = default;
  constexpr Lin(double x) : v(x) {}  // NOLINT: as a literal converts in GLSL
  Lin(double x, int node) : v(x), id(node) {}

  // A source of error of size eps on its own (a shifted barycentric, a rounded input)
  static Lin source(double x, double eps) { return {x, Tape::current()->add(-1, 0.0, -1, 0.0, eps)}; }
  // x moved by coefficient * s, s a source
  static Lin moved(const Lin& x, double coefficient, const Lin& s) {
    return {x.v + coefficient * s.v, Tape::current()->add(x.id, 1.0, s.id, coefficient, 0.0)};
  }
  [[nodiscard]] double bound() const { return Tape::current()->bound(id); }
};

inline Lin lin_op(double v, const Lin& a, double da, const Lin& b, double db, double ulps) {
  return {v, Tape::current()->add(a.id, da, b.id, db, ulps * ulp32(std::abs(v)))};
}
inline Lin operator+(const Lin& a, const Lin& b) { return lin_op(a.v + b.v, a, 1.0, b, 1.0, HighpRules::add); }
inline Lin operator-(const Lin& a, const Lin& b) { return lin_op(a.v - b.v, a, 1.0, b, -1.0, HighpRules::add); }
inline Lin operator-(const Lin& a) { return a.id < 0 ? Lin(-a.v) : lin_op(-a.v, a, -1.0, Lin(), 0.0, 0.0); }
inline Lin operator*(const Lin& a, const Lin& b) { return lin_op(a.v * b.v, a, b.v, b, a.v, HighpRules::mul); }
inline Lin operator/(const Lin& a, const Lin& b) {
  return lin_op(a.v / b.v, a, 1.0 / b.v, b, -a.v / (b.v * b.v), HighpRules::div);
}
inline bool operator>(const Lin& a, const Lin& b) { return a.v > b.v; }
inline bool operator>=(const Lin& a, const Lin& b) { return a.v >= b.v; }
inline bool operator<(const Lin& a, const Lin& b) { return a.v < b.v; }
inline bool operator<=(const Lin& a, const Lin& b) { return a.v <= b.v; }

inline Lin sqrt(const Lin& a) {
  const double s = std::sqrt(a.v);
  return lin_op(s, a, 0.5 / s, Lin(), 0.0, HighpRules::isqrt + HighpRules::div);
}
inline Lin inversesqrt(const Lin& a) {
  const double s = 1.0 / std::sqrt(a.v);
  return lin_op(s, a, -0.5 * s / a.v, Lin(), 0.0, HighpRules::isqrt);
}
// pow(x, y) = exp2(y log2 x), y a constant of the case: log2's error times y, the product's
// rounding, exp2's error, each scaled by d exp2 / d t = ln 2 * result
inline Lin pow(const Lin& x, const Lin& y) {
  const double L = std::log2(x.v), t = y.v * L, r = std::exp2(t);
  double log_err = HighpRules::log2_ulp * ulp32(std::abs(L));
  if (x.v >= 0.5 && x.v <= 2.0) log_err = HighpRules::log2_abs;
  Tape& tp = *Tape::current();
  const int n1 = tp.add(x.id, y.v * r / x.v, y.id, r * std::log(x.v), std::log(2.0) * r * std::abs(y.v) * log_err);
  const int n2 = tp.add(n1, 1.0, -1, 0.0, std::log(2.0) * r * ulp32(std::abs(t)));
  return {r, tp.add(n2, 1.0, -1, 0.0, (HighpRules::exp2_ulp + HighpRules::exp2_ulp_per_x * std::abs(t)) * ulp32(r))};
}

// The kinks: where the argument lies within kKinkReach bounds of 0, mark the tape. A band may
// be that many times wider than the first-order bound and still be a good one; where its
// argument straddles 0 it holds both sides of the kink, which no linearisation describes.
inline constexpr double kKinkReach = 4.0;
inline Lin max0(const Lin& a) {
  if (std::abs(a.v) <= kKinkReach * a.bound()) Tape::current()->kink = true;
  return a.v > 0.0 ? a : Lin(0.0);
}
template <typename F> auto where_positive(const Lin& x, F&& value) -> decltype(value()) {
  if (std::abs(x.v) <= kKinkReach * x.bound()) Tape::current()->kink = true;
  if (x.v > 0.0) return value();
  return decltype(value())(Lin(0.0));
}

}  // namespace shadecheck::ref
