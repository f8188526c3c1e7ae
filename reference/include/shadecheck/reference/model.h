// The illumination equation of MODEL.md, written once, generic over the scalar.
//
// The body reads like the shader it checks: dot, normalize, reflect, max and pow on vec3, each
// with the definition of GLSL 4.60 section 8 ("Built-in Functions"). The scalar T needs +, -, *,
// /, comparison, and the free functions sqrt and pow found by argument-dependent lookup (or in
// std for float and double), so the same code serves float, double and, later, interval and
// high-precision types.
#pragma once

#include <cmath>
#include <limits>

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
};

template <typename T>
struct MaterialT {
  Vec3<T> ka, kd, ks;
  T shininess{1};
};

struct ModelSwitches {
  bool blinn = false;
  bool attenuation = false;
  bool ambient = true;   // a term the scene does not call for is not evaluated at all
  bool diffuse = true;
  bool specular = true;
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
template <typename T> bool normalize_checked(const Vec3<T>& v, Vec3<T>& out) {
  using std::sqrt;
  const T len2 = dot(v, v);
  if (!(len2 >= T(kMinNormalF32))) {
    out = Vec3<T>(T(0));
    return false;
  }
  const T inv = T(1) / sqrt(len2);
  out = v * inv;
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

// I = R_a (.) I_ga + sum_i [ R_a (.) L_ia + f_i (R_d (.) L_id max(l.n, 0) + R_s (.) L_is s_i) ]
//   p: world-space point; n_raw: the normal as it reaches the lighting (renormalised here);
//   eye: the centre of projection.
template <typename T, typename LightRange>
Shade<T> illuminate(const ModelSwitches& sw, const MaterialT<T>& m, const Vec3<T>& global_ambient,
                    const LightRange& lights, T att_a, T att_b, T att_c, const Vec3<T>& p,
                    const Vec3<T>& n_raw, const Vec3<T>& eye) {
  using std::sqrt;
  Shade<T> out;
  // Renormalise the normal _n_ and compute the view vector _v_
  Vec3<T> n, v;
  if (!normalize_checked(n_raw, n)) out.undefined = true;
  if (sw.specular && !normalize_checked(eye - p, v)) out.undefined = true;

  out.ambient = m.ka * global_ambient;
  for (const LightT<T>& light : lights) {
    if (sw.ambient) out.ambient += m.ka * light.ambient;
    // Light vector _l_ and distance term _f_
    Vec3<T> l = light.direction;
    T f(1);
    if (light.point) {
      const Vec3<T> to_light = light.position - p;
      if (!normalize_checked(to_light, l)) out.undefined = true;
      if (sw.attenuation) {
        const T d = sqrt(dot(to_light, to_light));
        f = T(1) / (att_a + att_b * d + att_c * d * d);
      }
    }
    const T ndotl = dot(l, n);
    if (sw.diffuse) out.diffuse += m.kd * light.diffuse * (max0(ndotl) * f);
    // Specular term _s_, zero wherever l.n <= 0
    if (sw.specular && ndotl > T(0)) {
      T base;
      if (sw.blinn) {
        Vec3<T> h;
        if (!normalize_checked(l + v, h)) out.undefined = true;
        base = max0(dot(n, h));
      } else {
        const Vec3<T> r = reflect(-l, n);  // 2 (l.n) n - l
        base = max0(dot(r, v));
      }
      const T s = pow_checked(base, m.shininess, out.undefined);
      out.specular += m.ks * light.specular * (s * f);
    }
  }
  return out;
}

}  // namespace shadecheck::ref
