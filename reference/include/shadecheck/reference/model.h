// The illumination equation of MODEL.md, written once, generic over the scalar.
//
// The body reads like the shader it checks: dot, normalize, reflect, max and pow on vec3, each
// with the definition of GLSL 4.60 section 8 ("Built-in Functions"). The scalar T needs +, -, *,
// /, comparison, and the free functions sqrt and pow found by argument-dependent lookup (or in
// std for float and double), so the same code serves float, double and, later, interval and
// high-precision types.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "shadecheck/reference/effects.h"

namespace shadecheck::ref {

template <typename T>
struct Vec3 {
  T x{}, y{}, z{};
  constexpr Vec3() = default;
  constexpr Vec3(T a, T b, T c) : x(a), y(b), z(c) {}
  constexpr explicit Vec3(T s) : x(s), y(s), z(s) {}
  constexpr Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr Vec3 operator-() const { return {-x, -y, -z}; }
  constexpr Vec3 operator*(const Vec3& o) const { return {x * o.x, y * o.y, z * o.z}; }  // (.)
  constexpr Vec3 operator*(T s) const { return {x * s, y * s, z * s}; }
  constexpr Vec3& operator+=(const Vec3& o) { x = x + o.x; y = y + o.y; z = z + o.z; return *this; }
};

// GLSL 8.5: dot(x, y) = x[0]*y[0] + x[1]*y[1] + ...
template <typename T> constexpr T dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
// GLSL 8.5: reflect(I, N) = I - 2 * dot(N, I) * N
template <typename T> constexpr Vec3<T> reflect(const Vec3<T>& i, const Vec3<T>& n) {
  return i - n * (T(2) * dot(n, i));
}
template <typename T> constexpr T max0(const T& a) { return a > T(0) ? a : T(0); }
// `value()` where x > 0, else zero: the branch of the specular gate. (An interval type overloads
// it to allow both sides where x may fall on either.)
template <typename T, typename F> auto where_positive(const T& x, F&& value) -> decltype(value()) {
  if (x > T(0)) return value();
  return decltype(value())(T(0));
}
// Whether a value carries the mark of an operation GLSL leaves undefined (never, for plain
// scalars: the kernel's checks mark those points itself).
template <typename T> constexpr bool is_undefined(const Vec3<T>&) { return false; }

// The smallest normal binary32 value: below it a conforming implementation may flush to zero,
// so inversesqrt of a dot product that small is undefined (MODEL.md).
inline constexpr double kMinNormalF32 = 1.17549435082228750797e-38;

// A point light's or a directional light's contribution needs these per light.
template <typename T>
struct LightT {
  bool point = false;
  Vec3<T> direction;  // unit, toward the light (directional)
  Vec3<T> position;   // (point)
  Vec3<T> ambient, diffuse, specular;
  bool own_att = false;  // distance coefficients of its own (else LightingT's)
  T att_a{1}, att_b{0}, att_c{0};
};

template <typename T>
struct MaterialT {
  Vec3<T> ka, kd, ks;
  T shininess{1};
};

// The three terms, kept apart for attribution, and whether the GLSL specification leaves the
// result open at this point. The values are always finite.
template <typename T>
struct Shade {
  Vec3<T> ambient, diffuse, specular;
  bool undefined = false;
  Vec3<T> total() const { return ambient + diffuse + specular; }
};

// Safe normalize: returns false (and a zero vector) where GLSL's normalize is undefined, i.e.
// where dot(v, v) is zero or below binary32's normal range (inversesqrt(x <= 0)).
template <typename T> T inversesqrt(const T& x) {
  using std::sqrt;
  return T(1) / sqrt(x);
}
template <typename T> bool normalize_checked(const Vec3<T>& v, Vec3<T>& out) {
  const T len2 = dot(v, v);
  if (!(len2 >= T(kMinNormalF32))) {
    out = Vec3<T>(T(0));
    return false;
  }
  out = v * inversesqrt(len2);  // GLSL 8.5: normalize(x) = x * inversesqrt(dot(x, x))
  return true;
}

// pow(x, y) with GLSL's domain: undefined for x < 0, or x = 0 and y <= 0. Callers clamp x at 0
// first, so only the second case arises; the value returned there is 1 (the limit at y = 0).
template <typename T> T pow_checked(const T& x, const T& y, bool& undefined) {
  using std::pow;
  if (!(x > T(0))) {
    if (!(y > T(0))) {
      undefined = true;
      return T(1);
    }
    return T(0);
  }
  return pow(x, y);
}

// The effect bits that shape the kernel (effects.h): the terms, the specular model, the light
// kinds and the distance term. Sidedness, frequency and the base colour's source shape the
// rasterizer around the kernel instead.
inline constexpr std::uint32_t kKernelBits =
    kAmbient | kGlobalAmbient | kDiffuse | kSpecular | kBlinn | kDirectional | kPoint | kAttenuation;
// Every term and both light kinds: what a kernel that is not specialised has to do.
inline constexpr std::uint32_t kAllEffects = kAmbient | kGlobalAmbient | kDiffuse | kSpecular | kDirectional |
                                             kPoint | kAttenuation;

// Masks that differ only in bits without meaning (Blinn without a specular term, a distance
// term without a point light) share one kernel.
constexpr std::uint32_t canonical_kernel_mask(std::uint32_t m) {
  m &= kKernelBits;
  if (!(m & kSpecular)) m &= ~std::uint32_t{kBlinn};
  if (!(m & kPoint)) m &= ~std::uint32_t{kAttenuation};
  return m;
}

// The scene-wide inputs of the kernel, in the kernel's scalar.
template <typename T>
struct LightingT {
  std::vector<LightT<T>> lights;
  Vec3<T> global_ambient;
  Vec3<T> eye;
  bool infinite_viewer = false;  // v is view_dir everywhere, not toward eye
  Vec3<T> view_dir;
  T att_a{1}, att_b{0}, att_c{0};
  bool gated = true;  // the specular term zero wherever l.n <= 0 (specular_gate = "n.l")
};

// I = R_a (.) I_ga + sum_i [ R_a (.) L_ia + f_i (R_d (.) L_id max(l.n, 0) + R_s (.) L_is s_i) ]
//   p: world-space point; n_raw: the normal as it reaches the lighting (renormalised here).
// Specialised at compile time for the effect mask M: a term, a light kind or a distance term the
// scene does not call for is not in the code at all. Only a scene with both light kinds pays a
// per-light test of the kind.
template <std::uint32_t M, typename T>
Shade<T> illuminate(const LightingT<T>& L, const MaterialT<T>& m, const Vec3<T>& p, const Vec3<T>& n_raw) {
  using std::sqrt;
  constexpr bool kAmb = (M & kAmbient) != 0, kGlob = (M & kGlobalAmbient) != 0, kDiff = (M & kDiffuse) != 0,
                 kSpec = (M & kSpecular) != 0, kBl = (M & kBlinn) != 0, kDir = (M & kDirectional) != 0,
                 kPt = (M & kPoint) != 0, kAtt = (M & kAttenuation) != 0;
  Shade<T> out;
  out.ambient = out.diffuse = out.specular = Vec3<T>(T(0));
  // Renormalise the normal _n_ and compute the view vector _v_
  Vec3<T> n, v;
  if (!normalize_checked(n_raw, n)) out.undefined = true;
  if constexpr (kSpec) {
    if (L.infinite_viewer) v = L.view_dir;
    else if (!normalize_checked(L.eye - p, v)) out.undefined = true;
  }
  if constexpr (kGlob) out.ambient = m.ka * L.global_ambient;
  for (const LightT<T>& light : L.lights) {
    if constexpr (kAmb) out.ambient += m.ka * light.ambient;
    if constexpr (kDiff || kSpec) {
      // Light vector _l_ and distance term _f_
      bool point = kPt;
      if constexpr (kPt && kDir) point = light.point;
      Vec3<T> l = light.direction;
      T f(1);
      if (point) {
        const Vec3<T> to_light = light.position - p;
        if (!normalize_checked(to_light, l)) out.undefined = true;
        if constexpr (kAtt) {
          const T d = sqrt(dot(to_light, to_light));
          if (light.own_att) f = T(1) / (light.att_a + light.att_b * d + light.att_c * d * d);
          else f = T(1) / (L.att_a + L.att_b * d + L.att_c * d * d);
        }
      }
      const T ndotl = dot(l, n);
      if constexpr (kDiff) {
        if constexpr (kAtt) {
          out.diffuse += m.kd * light.diffuse * (max0(ndotl) * f);
        } else {
          out.diffuse += m.kd * light.diffuse * max0(ndotl);
        }
      }
      if constexpr (kSpec) {
        // Specular term _s_, zero wherever l.n <= 0 (unless the case declares it ungated)
        const auto specular = [&] {
          T base;
          if constexpr (kBl) {
            Vec3<T> h;
            if (!normalize_checked(l + v, h)) out.undefined = true;
            base = max0(dot(n, h));
          } else {
            const Vec3<T> r = reflect(-l, n);  // 2 (l.n) n - l
            base = max0(dot(r, v));
          }
          const T s = pow_checked(base, m.shininess, out.undefined);
          if constexpr (kAtt) {
            return m.ks * light.specular * (s * f);
          } else {
            return m.ks * light.specular * s;
          }
        };
        if (L.gated) out.specular += where_positive(ndotl, specular);
        else out.specular += specular();
      }
    }
  }
  if (is_undefined(out.ambient) || is_undefined(out.diffuse) || is_undefined(out.specular)) out.undefined = true;
  return out;
}

// The kernel for a mask chosen at run time: one table lookup per scene, none per pixel.
template <typename T>
using KernelFn = Shade<T> (*)(const LightingT<T>&, const MaterialT<T>&, const Vec3<T>&, const Vec3<T>&);

namespace detail {
template <typename T, std::size_t... I>
constexpr auto kernel_table(std::index_sequence<I...>) {
  return std::array<KernelFn<T>, sizeof...(I)>{&illuminate<canonical_kernel_mask(static_cast<std::uint32_t>(I)), T>...};
}
}  // namespace detail

template <typename T>
KernelFn<T> kernel_for(std::uint32_t mask) {
  static constexpr auto table = detail::kernel_table<T>(std::make_index_sequence<kKernelBits + 1>{});
  return table[canonical_kernel_mask(mask)];
}

}  // namespace shadecheck::ref
