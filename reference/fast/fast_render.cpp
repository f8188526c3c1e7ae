#include "shadecheck/reference/fast_render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <thread>

#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>

#include "shadecheck/reference/effects.h"
#include "shadecheck/reference/kernel_inputs.h"
#include "shadecheck/reference/model.h"

namespace shadecheck::ref {

namespace hn = hwy::HWY_NAMESPACE;
using DF = hn::ScalableTag<float>;
using VecF = hn::Vec<DF>;

// A Highway vector as a scalar type of the generic kernel: each lane one pixel.
struct VF {
  VecF v;
  VF() : v(hn::Zero(DF())) {}
  VF(double s) : v(hn::Set(DF(), static_cast<float>(s))) {}  // NOLINT: implicit, for T(0) and literals
  explicit VF(VecF x) : v(x) {}
};
inline VF operator+(const VF& a, const VF& b) { return VF(hn::Add(a.v, b.v)); }
inline VF operator-(const VF& a, const VF& b) { return VF(hn::Sub(a.v, b.v)); }
inline VF operator*(const VF& a, const VF& b) { return VF(hn::Mul(a.v, b.v)); }
inline VF operator/(const VF& a, const VF& b) { return VF(hn::Div(a.v, b.v)); }
inline VF operator-(const VF& a) { return VF(hn::Neg(a.v)); }
inline VF max0(const VF& a) { return VF(hn::Max(a.v, hn::Zero(DF()))); }
inline VF sqrt(const VF& a) { return VF(hn::Sqrt(a.v)); }
inline VF inversesqrt(const VF& a) { return VF(hn::Div(hn::Set(DF(), 1.0f), hn::Sqrt(a.v))); }
inline bool normalize_checked(const Vec3<VF>& v, Vec3<VF>& out) {
  const VecF len2 = dot(v, v).v;
  const VecF tiny = hn::Set(DF(), static_cast<float>(kMinNormalF32));
  out = v * inversesqrt(VF(hn::Max(len2, tiny)));
  return hn::AllTrue(DF(), hn::Ge(len2, tiny));
}
template <typename F> Vec3<VF> where_positive(const VF& x, F&& value) {
  const auto m = hn::Gt(x.v, hn::Zero(DF()));
  if (hn::AllFalse(DF(), m)) return Vec3<VF>(VF(0.0));
  const Vec3<VF> r = value();
  return {VF(hn::IfThenElseZero(m, r.x.v)), VF(hn::IfThenElseZero(m, r.y.v)), VF(hn::IfThenElseZero(m, r.z.v))};
}
// pow as exp(y log x), 0 where x <= 0 (llvmpipe's select); pow(0, y <= 0) marks undefined
inline VF pow_checked(const VF& x, const VF& y, bool& undefined) {
  const DF d;
  const auto pos = hn::Gt(x.v, hn::Zero(d));
  if (!hn::AllTrue(d, pos) && !hn::AllTrue(d, hn::Gt(y.v, hn::Zero(d)))) undefined = true;
  const VecF safe = hn::Max(x.v, hn::Set(d, 1e-37f));
  return VF(hn::IfThenElseZero(pos, hn::Exp(d, hn::Mul(y.v, hn::Log(d, safe)))));
}

const char* fast_simd_target() { return hwy::TargetName(HWY_TARGET); }
int fast_simd_lanes() { return static_cast<int>(hn::Lanes(DF())); }

namespace {

using V3f = Vec3<float>;

struct Vtx {
  float cx, cy, cz, cw;  // clip
  V3f pos, nrm;          // world
  std::array<float, 4> col;
  V3f front, back;       // lit colour (per vertex)
};

struct Win {
  float x, y, z, iw;
  float b[3];  // barycentrics with respect to the original triangle
};

struct Setup {
  const Scene& s;
  Effects fx;
  std::vector<Vtx> v;
  LightingT<float> Lf;
  LightingT<VF> Lv;
  KernelFn<float> kf;
  KernelFn<VF> kv;
  MaterialT<VF> mat_uniform;
  bool per_fragment, two_sided, vertex_color;
  float alpha;
};

Vec3<VF> broadcast(const V3f& x) { return {VF(x.x), VF(x.y), VF(x.z)}; }
float to_f(double x) { return static_cast<float>(x); }
MaterialT<float> material_f(const Scene& s, const V3f& base) { return material_for<float>(s, base, to_f); }

// Pixels of one row of one triangle waiting to be shaded together, one SIMD vector at a time.
struct Batch {
  static constexpr int kMax = 64;
  int n = 0;
  int x[kMax], y[kMax];
  alignas(64) float b0[kMax], b1[kMax], b2[kMax];
  bool front[kMax];
};

class Worker {
 public:
  Worker(const Setup& su, FastImage& img, std::vector<float>& depth) : su_(su), img_(img), depth_(depth) {}

  void triangle(const Win& a, const Win& b, const Win& c, const Vtx* v[3], int y0, int y1) {
    // Rows of this band first: most triangles of a thread's walk lie outside them
    const int miny = std::max(y0, int(std::floor(std::min({a.y, b.y, c.y}))));
    const int maxy = std::min(y1 - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
    if (miny > maxy) return;
    float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (area == 0.0f) return;
    const bool front = area > 0.0f;
    const CullMode cull = su_.s.cull;
    if ((cull == CullMode::back && !front) || (cull == CullMode::front && front)) return;
    const Win* p[3] = {&a, &b, &c};
    if (!front) {
      std::swap(p[1], p[2]);
      area = -area;
    }
    const float inv_area = 1.0f / area;
    const int W = img_.width;
    const int minx = std::max(0, int(std::floor(std::min({a.x, b.x, c.x}))));
    const int maxx = std::min(W - 1, int(std::ceil(std::max({a.x, b.x, c.x}))));
    // Edge i opposite vertex i: E_i(x, y) = A x + B y + C, >= 0 inside; top-left rule on ties
    float A[3], B[3], C[3];
    bool tl[3];
    for (int i = 0; i < 3; ++i) {
      const Win& e0 = *p[(i + 1) % 3];
      const Win& e1 = *p[(i + 2) % 3];
      A[i] = -(e1.y - e0.y);
      B[i] = e1.x - e0.x;
      C[i] = -(A[i] * e0.x + B[i] * e0.y);
      tl[i] = (e1.y - e0.y) < 0.0f || ((e1.y - e0.y) == 0.0f && (e1.x - e0.x) < 0.0f);
    }
    Batch batch;
    for (int py = miny; py <= maxy; ++py) {
      const float cy = float(py) + 0.5f;
      for (int px = minx; px <= maxx; ++px) {
        const float cx = float(px) + 0.5f;
        float l[3];
        bool in = true;
        for (int i = 0; i < 3 && in; ++i) {
          const float e = A[i] * cx + B[i] * cy + C[i];
          in = e > 0.0f || (e == 0.0f && tl[i]);
          l[i] = e * inv_area;
        }
        if (!in) continue;
        const float z = l[0] * p[0]->z + l[1] * p[1]->z + l[2] * p[2]->z;
        const std::size_t at = std::size_t(img_.height - 1 - py) * std::size_t(W) + std::size_t(px);
        if (!(z < depth_[at])) continue;
        depth_[at] = z;
        // Perspective-correct barycentrics with respect to the original triangle
        const float w0 = l[0] * p[0]->iw, w1 = l[1] * p[1]->iw, w2 = l[2] * p[2]->iw;
        const float iws = 1.0f / (w0 + w1 + w2);
        float ob[3];
        for (int k = 0; k < 3; ++k) ob[k] = (w0 * p[0]->b[k] + w1 * p[1]->b[k] + w2 * p[2]->b[k]) * iws;
        const int j = batch.n++;
        batch.x[j] = px;
        batch.y[j] = py;
        batch.b0[j] = ob[0];
        batch.b1[j] = ob[1];
        batch.b2[j] = ob[2];
        batch.front[j] = front;
        if (batch.n == Batch::kMax) flush(batch, v);
      }
    }
    flush(batch, v);
  }

 private:
  void flush(Batch& batch, const Vtx* v[3]) {
    if (batch.n == 0) return;
    const DF d;
    const int lanes = int(hn::Lanes(d));
    const int W = img_.width;
    const bool back = su_.two_sided && !batch.front[0];  // one triangle: one facing
    alignas(64) float out[4][Batch::kMax];
    for (int i = 0; i < batch.n; i += lanes) {
      const VecF b0 = hn::LoadU(d, batch.b0 + i), b1 = hn::LoadU(d, batch.b1 + i), b2 = hn::LoadU(d, batch.b2 + i);
      const auto lerp = [&](float a0, float a1, float a2) {
        return VF(hn::MulAdd(b0, hn::Set(d, a0), hn::MulAdd(b1, hn::Set(d, a1), hn::Mul(b2, hn::Set(d, a2)))));
      };
      const auto lerp3 = [&](const V3f& a0, const V3f& a1, const V3f& a2) {
        return Vec3<VF>(lerp(a0.x, a1.x, a2.x), lerp(a0.y, a1.y, a2.y), lerp(a0.z, a1.z, a2.z));
      };
      Vec3<VF> rgb;
      if (!su_.per_fragment) {
        rgb = back ? lerp3(v[0]->back, v[1]->back, v[2]->back) : lerp3(v[0]->front, v[1]->front, v[2]->front);
      } else {
        const Vec3<VF> pos = lerp3(v[0]->pos, v[1]->pos, v[2]->pos);
        Vec3<VF> n = lerp3(v[0]->nrm, v[1]->nrm, v[2]->nrm);
        if (back) n = -n;
        MaterialT<VF> m = su_.mat_uniform;
        if (su_.vertex_color) {
          m.ka = m.kd = Vec3<VF>(lerp(v[0]->col[0], v[1]->col[0], v[2]->col[0]),
                                 lerp(v[0]->col[1], v[1]->col[1], v[2]->col[1]),
                                 lerp(v[0]->col[2], v[1]->col[2], v[2]->col[2]));
        }
        rgb = su_.kv(su_.Lv, m, pos, n).total();
      }
      const VF alpha = su_.vertex_color ? lerp(v[0]->col[3], v[1]->col[3], v[2]->col[3]) : VF(su_.alpha);
      hn::StoreU(rgb.x.v, d, out[0] + i);
      hn::StoreU(rgb.y.v, d, out[1] + i);
      hn::StoreU(rgb.z.v, d, out[2] + i);
      hn::StoreU(alpha.v, d, out[3] + i);
    }
    for (int j = 0; j < batch.n; ++j) {
      const std::size_t at = std::size_t(img_.height - 1 - batch.y[j]) * std::size_t(W) + std::size_t(batch.x[j]);
      for (int c = 0; c < 4; ++c) img_.rgba[4 * at + std::size_t(c)] = out[c][j];
      img_.covered[at] = 1;
    }
    batch.n = 0;
  }

  const Setup& su_;
  FastImage& img_;
  std::vector<float>& depth_;
};

// Clip-space polygon against z >= -w (near) and z <= w (far), as in GL.
using Poly = std::vector<std::pair<std::array<float, 4>, std::array<float, 3>>>;
Poly clip(Poly in, float sz) {
  Poly out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto& A = in[i];
    const auto& B = in[(i + 1) % in.size()];
    const float da = A.first[3] + sz * A.first[2], db = B.first[3] + sz * B.first[2];
    if (da >= 0.0f) out.push_back(A);
    if ((da >= 0.0f) != (db >= 0.0f)) {
      const float t = da / (da - db);
      std::pair<std::array<float, 4>, std::array<float, 3>> m;
      for (int k = 0; k < 4; ++k) m.first[k] = A.first[k] + (B.first[k] - A.first[k]) * t;
      for (int k = 0; k < 3; ++k) m.second[k] = A.second[k] + (B.second[k] - A.second[k]) * t;
      out.push_back(m);
    }
  }
  return out;
}

}  // namespace

FastImage render_float(const Scene& s, int threads) {
  Setup su{s, derive_effects(s), {}, lighting_for<float>(s, to_f), {}, nullptr, nullptr, {}, false, false, false, 1.0f};
  su.Lv = convert_lighting<VF>(su.Lf, [](float x) { return VF(x); });
  su.kf = kernel_for<float>(su.fx.mask);
  su.kv = kernel_for<VF>(su.fx.mask);
  su.per_fragment = su.fx.has(kPerFragment);
  su.two_sided = su.fx.has(kTwoSided);
  su.vertex_color = s.material.base_from_vertex;
  su.alpha = float(s.material.alpha);
  {
    const MaterialT<float> m = material_f(s, V3f(0.0f));
    su.mat_uniform = {broadcast(m.ka), broadcast(m.kd), broadcast(m.ks), VF(m.shininess)};
  }
  // Vertex stage, in binary32
  const glm::mat4 mvp(s.camera.projection * s.camera.view * s.model);
  const glm::mat4 model(s.model);
  const glm::mat3 nm(normal_matrix(s.model));
  su.v.resize(s.mesh.positions.size());
  for (std::size_t i = 0; i < su.v.size(); ++i) {
    Vtx& x = su.v[i];
    const glm::vec4 p(glm::vec3(s.mesh.positions[i]), 1.0f);
    const glm::vec4 c = mvp * p;
    x.cx = c.x, x.cy = c.y, x.cz = c.z, x.cw = c.w;
    const glm::vec3 w(model * p);
    glm::vec3 n = nm * glm::vec3(i < s.mesh.normals.size() ? s.mesh.normals[i] : dvec3(0.0));
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : n;
    x.pos = V3f(w.x, w.y, w.z);
    x.nrm = V3f(n.x, n.y, n.z);
    const dvec4 col = i < s.mesh.colors.size() ? s.mesh.colors[i] : dvec4(s.material.kd, s.material.alpha);
    x.col = {float(col.r), float(col.g), float(col.b), float(col.a)};
    if (!su.per_fragment) {
      const MaterialT<float> m = material_f(s, V3f(x.col[0], x.col[1], x.col[2]));
      x.front = su.kf(su.Lf, m, x.pos, x.nrm).total();
      if (su.two_sided) x.back = su.kf(su.Lf, m, x.pos, -x.nrm).total();
    }
  }
  FastImage img;
  img.width = s.width;
  img.height = s.height;
  const std::size_t n = std::size_t(s.width) * std::size_t(s.height);
  img.rgba.resize(4 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 4; ++c) img.rgba[4 * i + std::size_t(c)] = float(s.clear_color[c]);
  img.covered.assign(n, 0);
  std::vector<float> depth(n, 1.0f);

  // Triangles in window space (clipped where they cross the near or far plane)
  struct Tri {
    Win w[3];
    std::uint32_t prim;
  };
  std::vector<Tri> tris;
  const auto& idx = s.mesh.indices;
  tris.reserve(idx.size() / 3);
  const auto to_win = [&](const std::array<float, 4>& c, const std::array<float, 3>& b) {
    const float iw = 1.0f / c[3];
    return Win{(c[0] * iw + 1.0f) * 0.5f * float(s.width), (c[1] * iw + 1.0f) * 0.5f * float(s.height),
               c[2] * iw * 0.5f + 0.5f, iw, {b[0], b[1], b[2]}};
  };
  for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
    std::array<std::array<float, 4>, 3> c;
    bool inside = true;
    for (std::size_t k = 0; k < 3; ++k) {
      const Vtx& x = su.v[idx[t + k]];
      c[k] = {x.cx, x.cy, x.cz, x.cw};
      inside = inside && x.cw > 0.0f && x.cz >= -x.cw && x.cz <= x.cw;
    }
    const auto prim = std::uint32_t(t / 3);
    if (inside) {
      tris.push_back({{to_win(c[0], {1, 0, 0}), to_win(c[1], {0, 1, 0}), to_win(c[2], {0, 0, 1})}, prim});
      continue;
    }
    Poly poly = {{c[0], {1, 0, 0}}, {c[1], {0, 1, 0}}, {c[2], {0, 0, 1}}};
    poly = clip(clip(poly, 1.0f), -1.0f);
    for (std::size_t k = 1; k + 1 < poly.size(); ++k)
      tris.push_back({{to_win(poly[0].first, poly[0].second), to_win(poly[k].first, poly[k].second),
                       to_win(poly[k + 1].first, poly[k + 1].second)},
                      prim});
  }

  // Rows in bands, one per thread; each thread walks every triangle over its rows, in order
  if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min(threads, s.height));
  const auto work = [&](int y0, int y1) {
    Worker w(su, img, depth);
    for (const Tri& t : tris) {
      const Vtx* v[3] = {&su.v[idx[3 * t.prim]], &su.v[idx[3 * t.prim + 1]], &su.v[idx[3 * t.prim + 2]]};
      w.triangle(t.w[0], t.w[1], t.w[2], v, y0, y1);
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work, s.height * k / threads, s.height * (k + 1) / threads);
  work(0, s.height / threads);
  for (std::thread& t : pool) t.join();
  return img;
}

}  // namespace shadecheck::ref
