// The software rasterizer (raster.h). Over 500 lines on purpose: one templated Rasterizer whose
// triangle setup, clipping, coverage classes, perspective-correct interpolation with its error
// terms and per-pixel shading share one state; cut into files, that state and its templates would
// have to move into a header that nothing else includes.
#include "shadecheck/reference/raster.h"

#include <algorithm>
#include <utility>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <thread>
#include <tuple>

#include "shadecheck/reference/band.h"
#include "shadecheck/reference/band_lanes.h"
#include "shadecheck/reference/first_order.h"
#include "shadecheck/reference/kernel_inputs.h"
#include "shadecheck/reference/model.h"

namespace shadecheck::ref {

std::size_t Expected::count(Coverage c) const {
  return static_cast<std::size_t>(std::count(coverage.begin(), coverage.end(), c));
}

void write_background(Expected& ex) {
  const double colour[4] = {ex.background.x, ex.background.y, ex.background.z, ex.background.w};
  for (Plane* plane : {&ex.value, &ex.lo, &ex.hi, &ex.loose_lo, &ex.loose_hi}) {
    if (plane->size() != 4 * ex.coverage.size()) continue;
    for (const auto& [from, to] : ex.unwritten_background)
      for (std::size_t i = from; i < to; ++i) std::copy(colour, colour + 4, plane->data() + 4 * i);
  }
  ex.unwritten_background.clear();
}

namespace {

using V3 = Vec3<double>;
V3 to_v3(const dvec3& v) { return {v.x, v.y, v.z}; }
dvec3 to_glm(const V3& v) { return {v.x, v.y, v.z}; }

constexpr std::int64_t kSubpixel = 256;  // 8 sub-pixel bits (llvmpipe's FIXED_ORDER)
// Rows a resolving thread takes at a time: small beside a 256-row image's share of a thread,
// large beside the lanes' last, partly filled batch of each chunk
constexpr int kResolveChunkRows = 4;
constexpr double kGuard = 8.0;           // guard band, in NDC units, for x and y clipping
// The clip planes (dot(plane, clip) >= 0 inside): near, far, and the guard band's four sides
const std::array<dvec4, 6> kClipPlanes = {dvec4(0, 0, 1, 1),       dvec4(0, 0, -1, 1),     dvec4(1, 0, 0, kGuard),
                                          dvec4(-1, 0, 0, kGuard), dvec4(0, 1, 0, kGuard), dvec4(0, -1, 0, kGuard)};

// The threads of one render besides the caller's: started at its first step that takes more
// than one (the vertex stage's, the walk's, the resolve's), handed each such step in turn, and
// joined when the render ends. A thread started and joined per step cost about 42 us on a
// virtual machine, twice or more per image: a twentieth of a simple scene's. Nothing outlives
// the render (threads kept from one render to the next made llvmpipe's draws in the same
// process faster as well: docs/benchmarks.md).
class Crew {
 public:
  explicit Crew(std::size_t size) : size_(std::max<std::size_t>(1, size)) {}
  Crew(const Crew&) = delete;
  Crew& operator=(const Crew&) = delete;
  ~Crew() {
    if (threads_.empty()) return;
    stopping_ = true;
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  // f(k) for every k in [0, n) at once (n at most size()), k = 0 on the caller's thread; returns
  // when every f(k) has
  void run(std::size_t n, const std::function<void(std::size_t)>& f) {
    n = std::min(n, size_);
    if (n <= 1) {
      if (n == 1) f(0);
      return;
    }
    if (threads_.empty()) {
      const std::uint32_t seen = generation_.load(std::memory_order_relaxed);
      for (std::size_t k = 1; k < size_; ++k) threads_.emplace_back([this, k, seen] { serve(k, seen); });
    }
    job_ = &f;
    width_ = n;
    pending_.store(static_cast<int>(threads_.size()), std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    std::exception_ptr thrown;  // (the others still run f: it must outlive them)
    try {
      f(0);
    } catch (...) {
      thrown = std::current_exception();
    }
    for (int left; (left = pending_.load(std::memory_order_acquire)) != 0;) pending_.wait(left, std::memory_order_acquire);
    if (thrown) std::rethrow_exception(thrown);
  }

 private:
  void serve(std::size_t k, std::uint32_t seen) {
    for (;;) {
      generation_.wait(seen, std::memory_order_acquire);
      seen = generation_.load(std::memory_order_acquire);
      if (stopping_) return;
      if (k < width_) (*job_)(k);
      if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
    }
  }

  const std::size_t size_;
  std::vector<std::thread> threads_;
  // Written by the caller before each step's generation is published (release), read by the
  // threads after they see it (acquire)
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t width_ = 0;
  bool stopping_ = false;
  std::atomic<std::uint32_t> generation_{0};
  std::atomic<int> pending_{0};
};

// A vertex of the clipped polygon: its clip position and its barycentric coordinates with
// respect to the original triangle, through which every attribute is interpolated.
struct ClipVertex {
  dvec4 clip;
  dvec3 bary;
};

using Polygon = std::vector<ClipVertex>;

// Sutherland-Hodgman against the half space dot(plane, clip) >= 0 (GL 4.6 section 13.7).
Polygon clip_against(const Polygon& in, const dvec4& plane) {
  Polygon out;
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % n];
    const double da = glm::dot(plane, a.clip);
    const double db = glm::dot(plane, b.clip);
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) {
      const double t = da / (da - db);
      out.push_back({a.clip + (b.clip - a.clip) * t, a.bary + (b.bary - a.bary) * t});
    }
  }
  return out;
}

// A vertex in window space, snapped to the sub-pixel grid.
struct WinVertex {
  std::int64_t X = 0, Y = 0;  // fixed point, 1/256 pixel: for coverage only
  double x = 0.0, y = 0.0;    // unsnapped: attributes and depth are interpolated from these,
                              // as llvmpipe's setup does from the float positions
  double z = 0.0;             // window depth in [0, 1]
  double inv_w = 0.0;
  dvec3 bary{0.0};
};

// A clip-space vertex in window space (w > 0), for a width x height viewport
WinVertex window_vertex(const ClipVertex& cv, int width, int height) {
  const double iw = 1.0 / cv.clip.w;
  const double xw = (cv.clip.x * iw + 1.0) * 0.5 * width;
  const double yw = (cv.clip.y * iw + 1.0) * 0.5 * height;
  WinVertex w;
  w.X = std::llround(xw * kSubpixel);
  w.Y = std::llround(yw * kSubpixel);
  w.x = xw;
  w.y = yw;
  w.z = cv.clip.z * iw * 0.5 + 0.5;
  w.inv_w = iw;
  w.bary = cv.bary;
  return w;
}

// Per-vertex results of the vertex stage.
struct VertexOut {
  dvec4 clip;
  bool unclipped = false;   // inside every clip plane (kClipPlanes)
  bool positive_w = false;  // and w > 0: its window position is
  WinVertex win;
  dvec3 world_pos;
  dvec3 world_normal;  // the model matrix's normal matrix times the normal, normalised (as the
                       // textbook shaders do before interpolating); zero where it was zero
  bool normal_undefined = false;  // normalize() of a zero normal at this vertex
  dvec4 color;
  Shade<double> front, back;  // lit colour (per-vertex frequency only)
};

// The normal matrix a vertex stage uses: the model's, or a mistaken one (in the world's frame:
// an eye-space shader's untransformed normal is the object's normal read in the eye's frame,
// which the inverse of the view's rotation carries back)
dmat3 normal_matrix_for(const dmat4& model, VertexMistake mk, const dmat4& view, bool eye_space) {
  if (mk == VertexMistake::normals_by_model) return dmat3(model);
  if (mk == VertexMistake::normals_untransformed) return eye_space ? glm::inverse(dmat3(view)) : dmat3(1.0);
  return normal_matrix(model);
}

// The vertex stage again, in the band type of rules R: what a binary32 vertex shader may have
// produced from the binary32 inputs it was given.
template <typename R>
struct VertexBand {
  using B = Band<R>;
  Vec3<B> world_pos, world_normal, color;
  Vec3<B> world_normal_raw;  // before normalisation: a shader may interpolate it so
  B alpha;
  Vec3<B> front, back;  // lit colour, total of the terms (per-vertex frequency only)
};

using EdgeKey = std::array<std::int64_t, 4>;  // an edge's canonical endpoints (snapped)

// What a rasterized triangle shares among its pixels (one per triangle per thread's rows)
struct TriangleInfo {
  double db = 0.0;          // uncertainty of each barycentric coordinate in a binary32 pipeline
  double altitude = 0.0;    // the triangle's least altitude, pixels
  double wo = 0.0, wx = 0.0, wy = 0.0;  // 1/w's plane: wo + wx x + wy y
  std::array<EdgeKey, 3> key{};  // each edge's canonical endpoints
  std::array<int, 3> side{};  // which side of each edge the triangle lies on
};

// Where a surface's band is evaluated at a pixel: its triangle's db, and the pixel's kappa and reach
struct Where {
  double db = 0.0;
  double kappa = 1.0;  // conditioning of 1/w's plane equation evaluated from the window origin
  double reach = 0.0;  // distance of the pixel from the window origin, in triangle altitudes
};

// One triangle that may cover one pixel: 56 bytes, written once per covered pixel and read back
// (what the triangle shares is in its TriangleInfo; the band's Where is made where a band is)
struct Entry {
  std::uint32_t tri = 0;    // draw order (ties in depth go to the earlier one: LESS)
  std::uint32_t prim = 0;   // the original triangle
  std::uint32_t info = 0;   // its TriangleInfo in the thread's rows
  std::int32_t next = -1;
  double z = 0.0;
  dvec3 bary{0.0};          // perspective-correct, with respect to the original triangle
  bool sure = false;        // centre inside by more than the margin on every edge
  bool exact = false;       // centre inside under the exact (top-left) rule
  bool front = true;
  std::uint8_t near_count = 0;  // edges within the margin
  std::uint8_t near_i = 0;      // the one near edge, where near_count is 1
};
static_assert(sizeof(Entry) <= 56, "an entry per covered pixel: keep it small");

double exact(double v) { return v; }

// A unit direction the shader may renormalise itself: the binary32 input, give or take the
// rounding of a normalize.
template <typename R> Band<R> unit_input(double v) { return Band<R>::input(v).widened(4.0, 1.0); }

// A unit direction given to the shader (a directional light, an infinite viewer's direction),
// marked as a unit vector (band.h): rounded to binary32, perhaps normalised again by the shader.
template <typename R> Vec3<Band<R>> unit_direction_input(const dvec3& d) {
  Vec3<Band<R>> v(unit_input<R>(d.x), unit_input<R>(d.y), unit_input<R>(d.z));
  mark_unit(v, 12.0 * unit_rounding<R>());
  return v;
}
// The same in the first-order bound: each component one source of unit_input's 4 ULPs
Vec3<Lin> unit_direction_input(const Vec3<Lin>& d) {
  const auto unit = [](const Lin& c) { return Lin::moved(c, 1.0, Lin::source(0.0, 4.0 * ulp32(1.0))); };
  return {unit(d.x), unit(d.y), unit(d.z)};
}

// y = M x (+ the translation column where `w` is 1), in the scalar T, with M's entries converted
// by `in`.
template <typename T, typename M, typename In>
Vec3<T> transform(const M& m, const Vec3<T>& x, double w, In in) {
  T r[3];
  for (int row = 0; row < 3; ++row) {
    T acc = in(m[0][row]) * x.x + in(m[1][row]) * x.y + in(m[2][row]) * x.z;
    if (w != 0.0) acc = acc + in(m[3][row]);
    r[row] = acc;
  }
  return {r[0], r[1], r[2]};
}

// A band interpolated with barycentrics `b`, each uncertain by `db`: since they sum to one, the
// uncertainty moves the result by at most 2 db times the spread of the vertex values. The
// interpolation's own binary32 arithmetic (a/w and 1/w each interpolated, then divided: two
// three-term sums of products and a division) adds 16 ULPs of the largest value.
struct Interp {
  dvec3 b;             // barycentrics
  double db = 0.0;     // their uncertainty
  double kappa = 1.0;  // see Entry
  double reach = 0.0;
};

// What interpolate() takes of the three vertices' bands alone, whatever the pixel: their
// extremes, their largest magnitude and whether any is undefined
struct Corners {
  double vmin = 0.0, vmax = 0.0, mag = 0.0;
  bool undef = false;
};
template <typename R> Corners corners_of(const Band<R>* const v[3]) {
  Corners c{v[0]->lo, v[0]->hi, 0.0, false};
  for (int i = 0; i < 3; ++i) {
    c.vmin = std::min(c.vmin, v[i]->lo);
    c.vmax = std::max(c.vmax, v[i]->hi);
    c.mag = std::max(c.mag, v[i]->mag());
    c.undef = c.undef || v[i]->undef;
  }
  return c;
}
// The bounds of that band from the three vertices' bounds (a per-vertex scene's pixels take them
// from LitCorners' copies, without a Band between)
template <typename R>
inline void interpolate_bounds(const double vlo[3], const double vhi[3], const Corners& k, const Interp& in,
                               double& out_lo, double& out_hi) {
  const dvec3& b = in.b;
  double lo = 0.0, hi = 0.0;
  for (int i = 0; i < 3; ++i) {
    lo += std::min(b[i] * vlo[i], b[i] * vhi[i]);
    hi += std::max(b[i] * vlo[i], b[i] * vhi[i]);
  }
  const double spread = k.vmax - k.vmin;
  // Interpolators work in binary32 whatever the varying's precision; a mediump varying is then
  // converted to the lower precision (half a rounding of it).
  const double d = 2.0 * in.db * spread + 16.0 * R::scale * ulp32(k.mag * in.kappa + spread * in.reach) +
                   0.5 * R::relative * k.mag;
  out_lo = lo - d;
  out_hi = hi + d;
}
template <typename R>
Band<R> interpolate(const Band<R>& v0, const Band<R>& v1, const Band<R>& v2, const Interp& in) {
  const Band<R>* const v[3] = {&v0, &v1, &v2};
  const Corners k = corners_of(v);
  const double vlo[3] = {v0.lo, v1.lo, v2.lo}, vhi[3] = {v0.hi, v1.hi, v2.hi};
  double lo = 0.0, hi = 0.0;
  interpolate_bounds<R>(vlo, vhi, k, in, lo, hi);
  return {lo, hi, k.undef};
}
template <typename R>
Vec3<Band<R>> interpolate(const Vec3<Band<R>>& v0, const Vec3<Band<R>>& v1, const Vec3<Band<R>>& v2, const Interp& in) {
  return {interpolate(v0.x, v1.x, v2.x, in), interpolate(v0.y, v1.y, v2.y, in), interpolate(v0.z, v1.z, v2.z, in)};
}

double base_alpha(const Scene& s, const dvec4& color) {
  return s.material.base_from_vertex ? color.a : s.material.alpha;
}

// The lights, eye and model matrix the bands are built from: the scene's own, or those an
// eye-space profile uploads (no mesh: the scene's is used).
Scene band_frame(const Scene& s, bool eye_space) {
  Scene f;
  f.model = s.model;
  f.camera = s.camera;
  f.lights = s.lights;
  f.material = s.material;
  f.global_ambient = s.global_ambient;
  f.attenuation = s.attenuation;
  f.specular_gated = s.specular_gated;
  if (!eye_space) return f;
  const dmat4& V = s.camera.view;
  f.model = V * s.model;
  f.camera.eye = dvec3(0.0);
  f.camera.view = dmat4(1.0);
  for (Light& l : f.lights) {
    l.position = dvec3(V * dvec4(l.position, 1.0));
    l.direction = glm::normalize(dmat3(V) * l.direction);
  }
  return f;  // (an infinite viewer's direction is then the eye's +z: view_direction of view = I)
}

// A world-space shader may form positions relative to the eye ((L - e) - (p - e) for L - p): one
// more rounding of each component at its distance from the eye.
template <typename R> Vec3<Band<R>> eye_relative(const Vec3<Band<R>>& x, const dvec3& eye) {
  return {x.x.widened(R::add, std::abs(x.x.mid() - eye.x)), x.y.widened(R::add, std::abs(x.y.mid() - eye.y)),
          x.z.widened(R::add, std::abs(x.z.mid() - eye.z))};
}

// TR, LR: the rules of the tight and the loose band (highp or mediump).
template <typename TR, typename LR>
class Rasterizer {
 public:
  Rasterizer(const Scene& scene, const RasterOptions& opt, bool shade)
      : s_(scene), opt_(opt), shade_(shade), bands_(shade && opt.bands), fx_(derive_effects(scene)),
        frame_(band_frame(scene, opt.eye_space)),
        L_(lighting_for<double>(scene, exact)),
        Lt_(lighting_for<Band<TR>>(frame_, Band<TR>::input)),
        Ll_(lighting_for<Band<LR>>(frame_, Band<LR>::input)),
        kernel_(opt.value_kernel ? opt.value_kernel : kernel_for<double>(opt.kernel_mask ? opt.kernel_mask : fx_.mask)),
        kernel_t_(kernel_for<Band<TR>>(fx_.mask)),
        kernel_l_(kernel_for<Band<LR>>(fx_.mask)) {
    for (std::size_t i = 0; i < frame_.lights.size(); ++i) {
      if (!opt.eye_space) {
        Lt_.lights[i].position = eye_relative(Lt_.lights[i].position, frame_.camera.eye);
        Ll_.lights[i].position = eye_relative(Ll_.lights[i].position, frame_.camera.eye);
      }
      Lt_.lights[i].direction = unit_direction_input<TR>(frame_.lights[i].direction);
      Ll_.lights[i].direction = unit_direction_input<LR>(frame_.lights[i].direction);
    }
    if (frame_.camera.infinite_viewer) {
      Lt_.view_dir = unit_direction_input<TR>(view_direction(frame_.camera));
      Ll_.view_dir = unit_direction_input<LR>(view_direction(frame_.camera));
    }
    heads_.assign(static_cast<std::size_t>(s_.width) * static_cast<std::size_t>(s_.height), -1);
    z_sure_.resize(heads_.size());  // (each thread fills its rows: run)
  }

  Expected run() {
    vertex_stage();
    // Rows in bands over threads, the same bands for rasterising and resolving: each thread walks
    // every triangle in draw order over its own rows, into its own entries, so a pixel's list
    // is what one thread in draw order gives (the triangles' numbers too: every thread counts
    // them all)
    // Only some pixels wanted (complete_loose): only their rows (window rows: y up)
    int row_lo = 0, row_hi = s_.height;
    if (opt_.only) {
      row_lo = s_.height, row_hi = 0;
      for (std::size_t i = 0; i < opt_.only->size(); ++i)
        if ((*opt_.only)[i]) {
          const int py = s_.height - 1 - static_cast<int>(i / static_cast<std::size_t>(s_.width));
          row_lo = std::min(row_lo, py), row_hi = std::max(row_hi, py + 1);
        }
      row_hi = std::max(row_hi, row_lo);
    }
    const int span = row_hi - row_lo;
    int threads = thread_count();
    threads = std::clamp(threads, 1, std::max(1, span / 8));
    rows_.resize(static_cast<std::size_t>(threads));
    const std::vector<double> spans = box_pixels(row_lo, row_hi);
    const std::vector<int> cut = row_cuts(spans, row_lo, row_hi, threads);
    for (int k = 0; k < threads; ++k) {
      RowBand& rb = rows_[static_cast<std::size_t>(k)];
      rb.y0 = cut[static_cast<std::size_t>(k)];
      rb.y1 = cut[static_cast<std::size_t>(k) + 1];
      // A triangle covers at most half its bounding box, and a margin's pixels more along its
      // edges: room for that, so that the entries are not moved as they grow; one a pixel at
      // least, and four at most (slivers' boxes span far more pixels than they cover: beyond
      // that the array grows as it fills)
      const double boxes = spans[static_cast<std::size_t>(rb.y1 - row_lo)] - spans[static_cast<std::size_t>(rb.y0 - row_lo)];
      const double pixels = static_cast<double>(rb.y1 - rb.y0) * static_cast<double>(s_.width);
      rb.entries.reserve(static_cast<std::size_t>(std::clamp(0.6 * boxes, pixels, 4.0 * pixels)));
    }
    const auto walk = [this](RowBand& rb) {
      const auto row = [&](int y) { return z_sure_.begin() + static_cast<std::ptrdiff_t>(y) * s_.width; };
      std::fill(row(rb.y0), row(rb.y1), std::numeric_limits<double>::infinity());
      const auto& idx = s_.mesh.indices;
      for (std::size_t t = 0; t + 2 < idx.size(); t += 3) primitive(static_cast<std::uint32_t>(t / 3), rb);
    };
    crew_.run(rows_.size(), [&](std::size_t k) { walk(rows_[k]); });
    return resolve();
  }

 private:
  // Per row from row_lo to row_hi, the pixels the triangles' bounding boxes span, summed: the
  // i-th element counts the rows below row_lo + i (the triangles inside every clip plane, less
  // those culled; the rest, a few, are not counted)
  std::vector<double> box_pixels(int row_lo, int row_hi) const {
    const int span = row_hi - row_lo;
    std::vector<double> diff(static_cast<std::size_t>(span) + 1, 0.0);
    const auto& idx = s_.mesh.indices;
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
      const VertexOut* v[3] = {&verts_[idx[t]], &verts_[idx[t + 1]], &verts_[idx[t + 2]]};
      if (!(v[0]->unclipped && v[1]->unclipped && v[2]->unclipped && v[0]->positive_w && v[1]->positive_w &&
            v[2]->positive_w))
        continue;
      const WinVertex &a = v[0]->win, &b = v[1]->win, &c = v[2]->win;
      const std::int64_t area = (b.X - a.X) * (c.Y - a.Y) - (b.Y - a.Y) * (c.X - a.X);
      if (area == 0 || (s_.cull == CullMode::back && area < 0) || (s_.cull == CullMode::front && area > 0)) continue;
      const int y0 = std::max(row_lo, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
      const int y1 = std::min(row_hi - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
      if (y0 > y1) continue;
      const double width = std::clamp(std::max({a.x, b.x, c.x}), 0.0, static_cast<double>(s_.width)) -
                           std::clamp(std::min({a.x, b.x, c.x}), 0.0, static_cast<double>(s_.width)) + 1.0;
      diff[static_cast<std::size_t>(y0 - row_lo)] += width;
      diff[static_cast<std::size_t>(y1 - row_lo) + 1] -= width;
    }
    std::vector<double> cum(static_cast<std::size_t>(span) + 1, 0.0);
    double level = 0.0;
    for (int i = 0; i < span; ++i) {
      level += diff[static_cast<std::size_t>(i)];
      cum[static_cast<std::size_t>(i) + 1] = cum[static_cast<std::size_t>(i)] + level;
    }
    return cum;
  }
  // Where the rasterizer's bands of rows begin and end (threads + 1 rows, ascending, from row_lo
  // to row_hi, each band 8 rows at least): equal shares of the pixels the triangles' bounding
  // boxes span (`cum`: box_pixels), which is what walking them costs. Equal heights where
  // nothing is counted.
  static std::vector<int> row_cuts(const std::vector<double>& cum, int row_lo, int row_hi, int threads) {
    const int span = row_hi - row_lo;
    std::vector<int> cut(static_cast<std::size_t>(threads) + 1);
    for (int k = 0; k <= threads; ++k) cut[static_cast<std::size_t>(k)] = row_lo + span * k / threads;
    if (threads < 2) return cut;
    const double total = cum[static_cast<std::size_t>(span)];
    if (!(total > 0.0)) return cut;
    for (int k = 1; k < threads; ++k) {
      const double goal = total * k / threads;
      const int i = static_cast<int>(std::lower_bound(cum.begin(), cum.end(), goal) - cum.begin());
      const int lo = cut[static_cast<std::size_t>(k) - 1] + 8, hi = row_hi - 8 * (threads - k);
      cut[static_cast<std::size_t>(k)] = std::clamp(row_lo + i, lo, std::max(lo, hi));
    }
    return cut;
  }
  int thread_count() const {
    return opt_.threads > 0 ? opt_.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }
  // f(i) for i in [0, n), in contiguous chunks over the threads where n is large enough to pay
  // for them (`grain` at least each); each i is independent (its own outputs)
  template <typename F> void for_each_vertex(std::size_t n, std::size_t grain, F&& f) const {
    for_each_chunk(n, grain, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) f(i);
    });
  }
  // f(begin, end) for each thread's contiguous chunk of [0, n), as for_each_vertex
  template <typename F> void for_each_chunk(std::size_t n, std::size_t grain, F&& f) const {
    const std::size_t threads = std::clamp<std::size_t>(n / grain, 1, static_cast<std::size_t>(thread_count()));
    crew_.run(threads, [&](std::size_t k) { f(n * k / threads, n * (k + 1) / threads); });
  }

  // 1. Vertex stage
  void vertex_stage() {
    const Mesh& m = s_.mesh;
    const dmat4 mvp = s_.camera.projection * s_.camera.view * s_.model;
    const VertexMistake mk = opt_.vertex_mistake;
    const dmat3 nm = normal_matrix_for(s_.model, mk, s_.camera.view, opt_.eye_space);
    // An eye-space shader's mistakes with the position and the normal: what it computes in the
    // eye's frame, carried back to the world's
    const dmat4 to_world = opt_.eye_space ? glm::inverse(s_.camera.view) : dmat4(1.0);
    const dmat4 carry = opt_.eye_space ? s_.camera.view * s_.model : s_.model;
    const bool per_vertex = shade_ && !fx_.has(kPerFragment);
    verts_.resize(m.positions.size());
    if (mk == VertexMistake::light_vector_per_vertex) light_vecs_.assign(m.positions.size() * L_.lights.size(), dvec3(0.0));
    for_each_vertex(m.positions.size(), 512, [&](std::size_t i) {
      VertexOut& v = verts_[i];
      const dvec4 p(m.positions[i], 1.0);
      v.clip = mvp * p;
      v.unclipped = true;
      for (const dvec4& pl : kClipPlanes) v.unclipped = v.unclipped && glm::dot(pl, v.clip) >= 0.0;
      v.positive_w = v.clip.w > 0.0;
      if (v.unclipped && v.positive_w) v.win = window_vertex({v.clip, dvec3(0.0)}, s_.width, s_.height);
      v.world_pos = mk == VertexMistake::positions_untransformed ? dvec3(to_world * p) : dvec3(s_.model * p);
      const dvec3 n_obj = i < m.normals.size() ? m.normals[i] : dvec3(0.0);
      const dvec3 raw = mk == VertexMistake::normals_as_points ? dmat3(to_world) * dvec3(carry * dvec4(n_obj, 1.0)) : nm * n_obj;
      for (std::size_t k = 0; k < light_vecs_.size() / m.positions.size(); ++k) {
        const LightT<double>& l = L_.lights[k];
        const dvec3 to = l.point ? to_glm(l.position) - v.world_pos : to_glm(l.direction);
        light_vecs_[i * L_.lights.size() + k] = glm::length(to) > 0.0 ? glm::normalize(to) : to;
      }
      V3 unit;
      v.normal_undefined = !normalize_checked(to_v3(raw), unit);
      v.world_normal = mk == VertexMistake::normals_unnormalised || opt_.raw_normals ? raw : to_glm(unit);
      v.color = i < m.colors.size() ? m.colors[i] : dvec4(1.0);
      if (per_vertex) {
        v.front = shade(v.color, to_v3(v.world_pos), to_v3(v.world_normal));
        if (fx_.has(kTwoSided)) v.back = shade(v.color, to_v3(v.world_pos), -to_v3(v.world_normal));
      }
    });
    if (bands_ && fx_.has(kPerFragment)) {
      // Do the transformed normals differ in length (non-uniform scale, or normals of a file)?
      double lo = HUGE_VAL, hi = 0.0;
      for (std::size_t i = 0; i < m.positions.size() && i < m.normals.size(); ++i) {
        const double len = glm::length(nm * m.normals[i]);
        lo = std::min(lo, len), hi = std::max(hi, len);
      }
      raw_normals_differ_ = hi > 0.0 && (hi - lo) > 1e-6 * hi;
    }
    if (bands_) {
      vertex_bands(vt_, table_t_, Lt_, kernel_t_);
      if (opt_.loose) vertex_bands(vl_, table_l_, Ll_, kernel_l_);  // left to demand: made by complete_loose's render
    }
  }

  Shade<double> shade(const dvec4& color, const V3& p, const V3& n) const {
    return kernel_(L_, material_for(s_, V3(color.r, color.g, color.b), exact), p, n);
  }

  // The light vector computed per vertex and interpolated (VertexMistake::light_vector_per_vertex):
  // each light moved to where, seen from p at its own distance, it lies along the interpolated
  // and renormalised vector, so that the distance term stays what the shader computes
  Shade<double> shade_per_vertex_l(const Entry& en, const dvec4& color, const dvec3& p, const dvec3& n) const {
    LightingT<double> L = L_;
    const auto& idx = s_.mesh.indices;
    const std::size_t nl = L.lights.size();
    for (std::size_t k = 0; k < nl; ++k) {
      dvec3 l(0.0);
      for (int c = 0; c < 3; ++c) l += light_vecs_[idx[3 * en.prim + static_cast<std::uint32_t>(c)] * nl + k] * en.bary[c];
      if (glm::length(l) > 0.0) l = glm::normalize(l);
      LightT<double>& light = L.lights[k];
      if (light.point) light.position = to_v3(p + l * glm::length(to_glm(light.position) - p));
      else light.direction = to_v3(l);
    }
    return kernel_(L, material_for(s_, V3(color.r, color.g, color.b), exact), to_v3(p), to_v3(n));
  }

  // The vertices' bands in rules R, into `out`; where the lanes are given, what the resolve reads
  // of them is made there (band_lanes.h, VertexTableJob; the same bits): per fragment the pixels'
  // lanes' table (`table`, lane_vertices' layout: position and normals from the lanes, the colour
  // from here), per vertex the lit colours of both sides. `out` then holds the colour and the
  // alpha, and per vertex the lit colours; the rest of it is left as it was made (unread)
  template <typename R>
  void vertex_bands(std::vector<VertexBand<R>>& out, std::vector<double>& table, const LightingT<Band<R>>& L,
                    KernelFn<Band<R>> kernel) {
    using B = Band<R>;
    const Mesh& m = s_.mesh;
    const dmat3 nm = normal_matrix(frame_.model);
    const bool per_vertex = !fx_.has(kPerFragment);
    const std::size_t n = m.positions.size();
    out.resize(n);
    const VertexTableFn<R> lanes = opt_.band_lanes ? vertex_table_fn<R>(*opt_.band_lanes) : nullptr;
    VertexTableJob<R> job;
    std::vector<double> inputs, colours, lit;
    if (lanes) {
      if (per_vertex) {  // the lit colours of the vertices, not the pixels' table
        colours.resize(6 * n);
        lit.resize(18 * n);
        job.lighting = &L;
        job.mask = fx_.mask;
        job.material = material_for(s_, Vec3<B>(B(0.0)), B::input);
        job.base_from_vertex = s_.material.base_from_vertex;
        job.two_sided = fx_.has(kTwoSided);
        job.colours = colours.data();
        job.lit = lit.data();
      } else {
        table.resize(3 * kLaneAttrs * n);
        job.table = table.data();
      }
      inputs.resize(12 * n);
      for (int c = 0; c < 4; ++c)
        for (int row = 0; row < 3; ++row) {
          job.model[c][row] = B::input(frame_.model[c][row]);
          if (c < 3) job.normal[c][row] = B::input(nm[c][row]);
        }
      job.eye_relative = !opt_.eye_space;
      for (int k = 0; k < 3; ++k) job.eye[k] = frame_.camera.eye[k];
      job.inputs = inputs.data();
    }
    // (a vertex's bands cost about half a microsecond, ten times its double stage: threads from 128
    // vertices on; a sphere of 561 had taken a tenth of its per-fragment image on one)
    for_each_vertex(n, 64, [&](std::size_t i) {
      VertexBand<R>& v = out[i];
      const auto in3 = [](const dvec3& x) { return Vec3<B>(B::input(x.x), B::input(x.y), B::input(x.z)); };
      if (lanes) {  // the inputs, the colour and the alpha here; the rest on the lanes, below
        const dvec3 pn[2] = {m.positions[i], i < m.normals.size() ? m.normals[i] : dvec3(0.0)};
        for (int k = 0; k < 6; ++k) {
          const B b = B::input(pn[k / 3][k % 3]);
          inputs[12 * i + 2 * static_cast<std::size_t>(k)] = b.lo, inputs[12 * i + 2 * static_cast<std::size_t>(k) + 1] = b.hi;
        }
        const dvec4 c = verts_[i].color;
        v.color = in3(dvec3(c));
        v.alpha = s_.material.base_from_vertex ? B::input(c.a) : B::input(s_.material.alpha);
        if (per_vertex) {
          double* o = &colours[6 * i];
          for (const B* b : {&v.color.x, &v.color.y, &v.color.z}) *o++ = b->lo, *o++ = b->hi;
          return;
        }
        double* o = &table[3 * (kLaneAttrs * i + kLaneAttrColor)];
        for (const B* b : {&v.color.x, &v.color.y, &v.color.z}) *o++ = b->lo, *o++ = b->hi, *o++ = b->undef ? 1.0 : 0.0;
        return;
      }
      v.world_pos = transform(frame_.model, in3(m.positions[i]), 1.0, B::input);
      if (!opt_.eye_space) v.world_pos = eye_relative(v.world_pos, frame_.camera.eye);
      const Vec3<B> raw = transform(nm, in3(i < m.normals.size() ? m.normals[i] : dvec3(0.0)), 0.0, B::input);
      v.world_normal_raw = raw;
      normalize_checked(raw, v.world_normal);
      const dvec4 c = verts_[i].color;
      v.color = in3(dvec3(c));
      v.alpha = s_.material.base_from_vertex ? B::input(c.a) : B::input(s_.material.alpha);
      if (per_vertex) {
        v.front = kernel(L, material_for(s_, v.color, B::input), v.world_pos, v.world_normal).total();
        if (fx_.has(kTwoSided)) v.back = kernel(L, material_for(s_, v.color, B::input), v.world_pos, -v.world_normal).total();
      }
    });
    if (!lanes) return;
    for_each_chunk(n, 64, [&](std::size_t begin, std::size_t end) {
      VertexTableJob<R> part = job;
      part.begin = begin, part.end = end;
      lanes(part);
    });
    if (!per_vertex) return;
    for (std::size_t i = 0; i < n; ++i) {  // the lit colours, as Bands (of which vertex_band reads the bounds and marks of undefined)
      Vec3<B>* side[2] = {&out[i].front, &out[i].back};
      for (int k = 0; k < (job.two_sided ? 2 : 1); ++k) {
        const double* o = &lit[18 * i + 9 * static_cast<std::size_t>(k)];
        *side[k] = Vec3<B>(B(o[0], o[1], o[2] != 0.0), B(o[3], o[4], o[5] != 0.0), B(o[6], o[7], o[8] != 0.0));
      }
    }
  }

  // 2.-5. Clip, project, snap, and find the pixels each piece may cover
  // One thread's rows and the entries of their pixels
  struct RowBand {
    int y0 = 0, y1 = 0;
    std::vector<Entry> entries;
    std::vector<TriangleInfo> tris;
    std::uint32_t next_tri = 0;
  };

  // Whether two of a pixel's candidates lie on the two sides of one edge, each with that edge
  // its only one near the pixel: GL's rules leave no gap between them, so one of them covers it.
  // Pairwise for the few candidates a pixel has; beyond that by edge, sorted: thousands of
  // slivers that share one edge put thousands of candidates at each of its pixels, where the
  // pairs were a quadratic cost
  static bool both_sides_of_an_edge(const std::vector<const Entry*>& cand, const RowBand& rb,
                                    std::vector<std::pair<EdgeKey, int>>& edges) {
    constexpr std::size_t kPairwise = 16;
    const auto key = [&](const Entry* en) -> const EdgeKey& { return rb.tris[en->info].key[en->near_i]; };
    const auto side = [&](const Entry* en) { return rb.tris[en->info].side[en->near_i]; };
    if (cand.size() <= kPairwise) {
      for (std::size_t i = 0; i < cand.size(); ++i)
        for (std::size_t j = i + 1; j < cand.size(); ++j)
          if (cand[i]->near_count == 1 && cand[j]->near_count == 1 && key(cand[i]) == key(cand[j]) &&
              side(cand[i]) != side(cand[j]))
            return true;
      return false;
    }
    edges.clear();
    for (const Entry* en : cand)
      if (en->near_count == 1) edges.emplace_back(key(en), side(en));
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 1; i < edges.size(); ++i)
      if (edges[i].first == edges[i - 1].first && edges[i].second != edges[i - 1].second) return true;
    return false;
  }

  void primitive(std::uint32_t prim, RowBand& rb) {
    const auto& idx = s_.mesh.indices;
    // Inside every clip plane (the vertex stage's flag): the vertices' window positions as they
    // are, no polygon
    const std::uint32_t i0 = idx[3 * prim], i1 = idx[3 * prim + 1], i2 = idx[3 * prim + 2];
    if (verts_[i0].unclipped && verts_[i1].unclipped && verts_[i2].unclipped) {
      if (!verts_[i0].positive_w || !verts_[i1].positive_w || !verts_[i2].positive_w) return;
      WinVertex w[3] = {verts_[i0].win, verts_[i1].win, verts_[i2].win};
      w[0].bary = {1, 0, 0}, w[1].bary = {0, 1, 0}, w[2].bary = {0, 0, 1};
      triangle(prim, w[0], w[1], w[2], rb);
      return;
    }
    // Some corner outside a plane: clipped
    Polygon poly = {{verts_[i0].clip, {1, 0, 0}}, {verts_[i1].clip, {0, 1, 0}}, {verts_[i2].clip, {0, 0, 1}}};
    for (const dvec4& pl : kClipPlanes) {
      poly = clip_against(poly, pl);
      if (poly.size() < 3) return;
    }
    std::vector<WinVertex> win;
    win.reserve(poly.size());
    for (const ClipVertex& cv : poly) {
      if (!(cv.clip.w > 0.0)) return;
      win.push_back(window_vertex(cv, s_.width, s_.height));
    }
    for (std::size_t k = 1; k + 1 < win.size(); ++k) triangle(prim, win[0], win[k], win[k + 1], rb);
  }

  void triangle(std::uint32_t prim, WinVertex a, WinVertex b, WinVertex c, RowBand& rb) {
    const std::uint32_t tri = rb.next_tri++;
    // The rows the triangle may reach, from its snapped corners: none of this thread's, and it is
    // done (every thread walks every triangle: on a fine mesh most are another's)
    const double margin = opt_.edge_margin_px * static_cast<double>(kSubpixel);
    const auto px_lo = [&](std::int64_t lo) {
      return static_cast<int>(std::floor((static_cast<double>(lo) - margin) / kSubpixel - 0.5));
    };
    const auto px_hi = [&](std::int64_t hi) {
      return static_cast<int>(std::ceil((static_cast<double>(hi) + margin) / kSubpixel - 0.5));
    };
    const std::int64_t minY = std::min({a.Y, b.Y, c.Y}), maxY = std::max({a.Y, b.Y, c.Y});
    const int y0 = std::max(rb.y0, px_lo(minY)), y1 = std::min(rb.y1 - 1, px_hi(maxY));
    if (y0 > y1) return;  // not in this thread's rows
    // A GL that interpolates from vertices snapped to a coarse grid (vertex_snap_px): the same
    // snap here, and whether binary32 window coordinates might have rounded the other way
    bool snap_unsure = false;
    if (opt_.vertex_snap_px > 0.0) {
      const double grid = 0.5 / opt_.vertex_snap_px;
      // How far a binary32 window coordinate may be from this one, in grid steps: the 2 ULPs of
      // the viewport's extent of the barycentrics' own bound (below), doubled; 10^-3 at least
      const double reach = std::max(1e-3, 4.0 * 0x1p-24 * std::max(s_.width, s_.height) * grid);
      for (WinVertex* w : {&a, &b, &c})
        for (double* x : {&w->x, &w->y}) {
          const double t = *x * grid, f = t - std::floor(t);
          if (std::abs(f - 0.5) < reach) snap_unsure = true;
          *x = std::round(t) / grid;
        }
    }
    std::int64_t area = (b.X - a.X) * (c.Y - a.Y) - (b.Y - a.Y) * (c.X - a.X);
    if (area == 0) return;  // zero area: no fragments
    // Counter-clockwise in window space (y up) is front facing (glFrontFace(GL_CCW))
    const bool front = area > 0;
    if ((s_.cull == CullMode::back && !front) || (s_.cull == CullMode::front && front)) return;
    if (!front) {
      std::swap(b, c);
      area = -area;
    }
    const std::array<const WinVertex*, 3> v = {&a, &b, &c};
    // Edge i runs from v[i+1] to v[i+2], opposite v[i]; E_i >= 0 inside.
    struct Edge {
      std::int64_t x0, y0, dx, dy;
      double len;
      double far;  // |E| beyond this: the centre is farther than the margin from the edge (no division)
      bool top_left;
      std::array<std::int64_t, 4> key;
      int side;
    };
    std::array<Edge, 3> e{};
    for (int i = 0; i < 3; ++i) {
      const WinVertex& p0 = *v[(i + 1) % 3];
      const WinVertex& p1 = *v[(i + 2) % 3];
      Edge& E = e[i];
      E.x0 = p0.X;
      E.y0 = p0.Y;
      E.dx = p1.X - p0.X;
      E.dy = p1.Y - p0.Y;
      E.len = std::sqrt(static_cast<double>(E.dx * E.dx + E.dy * E.dy));
      E.top_left = E.dy < 0 || (E.dy == 0 && E.dx < 0);
      // Canonical direction (smaller endpoint first), and the side the triangle lies on.
      const bool fwd = std::tie(p0.X, p0.Y) < std::tie(p1.X, p1.Y);
      E.key = fwd ? std::array<std::int64_t, 4>{p0.X, p0.Y, p1.X, p1.Y}
                  : std::array<std::int64_t, 4>{p1.X, p1.Y, p0.X, p0.Y};
      E.side = fwd ? 1 : -1;
    }
    // E / len (rounded) compares with the margin as E with margin len, once E is a few ULPs past it
    // (a margin below zero, which no caller sets, always takes the division)
    for (Edge& E : e) E.far = margin >= 0.0 ? margin * E.len * (1.0 + 0x1p-50) : HUGE_VAL;
    const std::int64_t minX = std::min({a.X, b.X, c.X}), maxX = std::max({a.X, b.X, c.X});
    const int x0 = std::max(0, px_lo(minX)), x1 = std::min(s_.width - 1, px_hi(maxX));
    // Barycentrics from the unsnapped positions
    const double area_f = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    const double inv_area = 1.0 / area_f;
    // How far a binary32 pipeline's barycentrics may be from these: normalised device
    // coordinates carry about 4 ULPs of 1 (the clip transform's dot product, the division by w),
    // which is 2 ULPs of the viewport's extent in window coordinates; that moves each
    // barycentric by that much times (sum of edge lengths) / (2 area); perspective correction
    // scales it by the spread of 1/w; the arithmetic adds a few ULPs of 1.
    const double win_err = 2.0 * 0x1p-24 * std::max(s_.width, s_.height);
    const double side_ab = std::hypot(b.x - a.x, b.y - a.y), side_bc = std::hypot(c.x - b.x, c.y - b.y),
                 side_ca = std::hypot(a.x - c.x, a.y - c.y);
    const double perimeter = side_ab + side_bc + side_ca;
    const double w_lo = std::min({a.inv_w, b.inv_w, c.inv_w}), w_hi = std::max({a.inv_w, b.inv_w, c.inv_w});
    double db = win_err * 2.0 * perimeter / std::abs(area_f) * (w_hi / w_lo) + 16.0 * 0x1p-24;
    // llvmpipe (as most rasterizers) evaluates each attribute's plane a0 + dadx x + dady y from
    // the window origin in binary32, so its rounding error is a few ULPs of the largest term,
    // not of the result: for 1/w that is kappa times the value; for an attribute, its spread
    // over the triangle times `reach`, the pixel's distance from the origin in altitudes.
    const double longest = std::max({side_ab, side_bc, side_ca});
    const double altitude = std::abs(area_f) / longest;
    // A vertex whose snap is in doubt (above) may sit a whole snap, sqrt(2) of it in all, from
    // where it was snapped here; a move delta_j of each vertex v_j moves barycentric i at a point inside by
    // -sum_j lambda_j (grad lambda_i . delta_j), at most |delta| / h_i (the altitude from
    // vertex i) to first order, then by the spread of 1/w. A quarter more covers the second
    // order while the snap is small beside the altitude; past that, anything.
    if (snap_unsure) {
      const double moved = std::sqrt(2.0) * opt_.vertex_snap_px;
      db += moved < 0.25 * altitude ? 1.25 * moved / altitude * (w_hi / w_lo) : 1.0;
    }
    const double wx = ((b.inv_w - a.inv_w) * (c.y - a.y) - (c.inv_w - a.inv_w) * (b.y - a.y)) / area_f;
    const double wy = ((c.inv_w - a.inv_w) * (b.x - a.x) - (b.inv_w - a.inv_w) * (c.x - a.x)) / area_f;
    const double wo = a.inv_w - wx * a.x - wy * a.y;  // 1/w at the window origin
    const auto info = static_cast<std::uint32_t>(rb.tris.size());
    rb.tris.push_back({db, altitude, wo, wx, wy, {e[0].key, e[1].key, e[2].key}, {e[0].side, e[1].side, e[2].side}});
    // Whether the pixel centre (Px, Py) lies outside edge i by more than the margin: the test
    // below, alone; E is linear in Px along a row and the test monotonic in E, so a row's pixels
    // inside every edge are one run, found at its ends (span) and only they are walked
    const auto outside = [&](int i, std::int64_t Px, std::int64_t Py) {
      const double Ed = static_cast<double>(e[i].dx * (Py - e[i].y0) - e[i].dy * (Px - e[i].x0));
      if (Ed > e[i].far) return false;
      return Ed < -e[i].far || Ed / e[i].len < -margin;
    };
    const auto centre = [](int p) { return static_cast<std::int64_t>(p) * kSubpixel + kSubpixel / 2; };
    for (int py = y0; py <= y1; ++py) {
      const std::int64_t Py = py * kSubpixel + kSubpixel / 2;
      int xa = x0, xb = x1;
      for (int i = 0; i < 3 && xa <= xb && !opt_.whole_boxes; ++i) {
        const Edge& E = e[i];
        if (E.dy == 0) {  // the same E along the row
          if (outside(i, centre(xa), Py)) xa = xb + 1;
          continue;
        }
        // E(px) = E.dx (Py - y0) - E.dy (Px - x0): inside from where it reaches -margin len
        const double at = (static_cast<double>(E.dx * (Py - E.y0)) + margin * E.len) / static_cast<double>(E.dy * kSubpixel) +
                          static_cast<double>(E.x0) / kSubpixel - 0.5;
        if (E.dy < 0) {  // E grows with px: outside left of the run
          int x = static_cast<int>(std::clamp(std::floor(at), static_cast<double>(xa), static_cast<double>(xb) + 1.0));
          while (x <= xb && outside(i, centre(x), Py)) ++x;
          while (x > xa && !outside(i, centre(x - 1), Py)) --x;
          xa = x;
        } else {  // outside right of it
          int x = static_cast<int>(std::clamp(std::ceil(at), static_cast<double>(xa) - 1.0, static_cast<double>(xb)));
          while (x >= xa && outside(i, centre(x), Py)) --x;
          while (x < xb && !outside(i, centre(x + 1), Py)) ++x;
          xb = x;
        }
      }
      for (int px = xa; px <= xb; ++px) {
        const std::int64_t Px = px * kSubpixel + kSubpixel / 2;
        std::array<std::int64_t, 3> E{};
        bool out = false, sure = true, exact = true;
        int near_count = 0, near_i = -1;
        for (int i = 0; i < 3; ++i) {
          E[i] = e[i].dx * (Py - e[i].y0) - e[i].dy * (Px - e[i].x0);
          const double Ed = static_cast<double>(E[i]);
          if (Ed > e[i].far) continue;  // inside, beyond the margin (E > 0: inside by the exact rule too)
          if (Ed < -e[i].far) { out = true; break; }  // outside, beyond it
          const double dist = Ed / e[i].len;  // fixed-point units
          if (dist < -margin) { out = true; break; }
          if (dist <= margin) { sure = false; ++near_count; near_i = i; }
          if (E[i] < 0 || (E[i] == 0 && !e[i].top_left)) exact = false;
        }
        if (out) continue;  // (never inside the run: the same test)
        // Screen-space barycentrics for depth, perspective-correct ones for attributes
        const double cx = px + 0.5, cy = py + 0.5;
        const double l0 = ((c.x - b.x) * (cy - b.y) - (c.y - b.y) * (cx - b.x)) * inv_area;
        const double l1 = ((a.x - c.x) * (cy - c.y) - (a.y - c.y) * (cx - c.x)) * inv_area;
        const double l2 = 1.0 - l0 - l1;
        const std::size_t pix = static_cast<std::size_t>(py) * static_cast<std::size_t>(s_.width) +
                                static_cast<std::size_t>(px);
        // Behind a surface already sure to cover the centre by more than the depth margin: never
        // a candidate (resolve keeps those within the margin of the nearest sure one, which is
        // nearer still), so no entry
        const double z = l0 * a.z + l1 * b.z + l2 * c.z;
        double& z_sure = z_sure_[pix];
        if (z > z_sure + opt_.depth_margin && !opt_.every_entry) continue;
        if (sure) z_sure = std::min(z_sure, z);
        const double w0 = l0 * a.inv_w, w1 = l1 * b.inv_w, w2 = l2 * c.inv_w;
        const double ws = w0 + w1 + w2;
        // Written in place: an entry built on the stack and copied in was read back wider than it
        // was written (a stalled store forward per pixel, a tenth of the walk)
        Entry& en = rb.entries.emplace_back();
        en.tri = tri;
        en.prim = prim;
        en.z = z;
        en.bary = (a.bary * w0 + b.bary * w1 + c.bary * w2) / ws;
        en.sure = sure;
        en.exact = exact;
        en.front = front;
        en.near_count = static_cast<std::uint8_t>(near_count);
        en.near_i = static_cast<std::uint8_t>(near_count == 1 ? near_i : 0);
        en.info = info;
        en.next = heads_[pix];
        heads_[pix] = static_cast<std::int32_t>(rb.entries.size() - 1);
      }
    }
  }

  // The band's Where of a surface at window pixel (px, py)
  Where where_of(const Entry& en, const RowBand& rb, int px, int py) const {
    const TriangleInfo& t = rb.tris[en.info];
    const double cx = px + 0.5, cy = py + 0.5;
    const double wc = t.wo + t.wx * cx + t.wy * cy;
    Where w;
    w.db = t.db;
    w.kappa = std::max(1.0, (std::abs(t.wo) + std::abs(t.wx * cx) + std::abs(t.wy * cy)) / std::abs(wc));
    // (from whichever corner the rasterizer counts)
    w.reach = (std::max(cx, s_.width - cx) + std::max(cy, s_.height - cy)) / t.altitude;
    return w;
  }

  struct Value {
    dvec4 rgba{0.0};
    dvec3 ambient{0.0}, diffuse{0.0}, specular{0.0};
    bool undefined = false;
  };

  // The alpha of a surface's value at a pixel (evaluate's, alone)
  double value_alpha(const Entry& en) const {
    if (!s_.material.base_from_vertex) return s_.material.alpha;
    const auto& idx = s_.mesh.indices;
    const dvec3 b = en.bary;
    return verts_[idx[3 * en.prim]].color.a * b[0] + verts_[idx[3 * en.prim + 1]].color.a * b[1] +
           verts_[idx[3 * en.prim + 2]].color.a * b[2];
  }

  Value evaluate(const Entry& en) const {
    const auto& idx = s_.mesh.indices;
    const VertexOut* v[3] = {&verts_[idx[3 * en.prim]], &verts_[idx[3 * en.prim + 1]],
                             &verts_[idx[3 * en.prim + 2]]};
    const dvec3 b = en.bary;
    Value out;
    const bool back = fx_.has(kTwoSided) && !en.front;
    if (!fx_.has(kPerFragment)) {
      // Gouraud: interpolate the lit colours of the vertices (of the colour, the alpha alone is
      // read)
      for (int i = 0; i < 3; ++i) {
        const Shade<double>& sh = back ? v[i]->back : v[i]->front;
        out.ambient += to_glm(sh.ambient) * b[i];
        out.diffuse += to_glm(sh.diffuse) * b[i];
        out.specular += to_glm(sh.specular) * b[i];
        out.undefined = out.undefined || sh.undefined;
      }
      out.rgba = dvec4(out.ambient + out.diffuse + out.specular, value_alpha(en));
      return out;
    }
    const dvec4 color = v[0]->color * b[0] + v[1]->color * b[1] + v[2]->color * b[2];
    // Phong shading: interpolate position and normal, light here
    const dvec3 p = v[0]->world_pos * b[0] + v[1]->world_pos * b[1] + v[2]->world_pos * b[2];
    dvec3 n = v[0]->world_normal * b[0] + v[1]->world_normal * b[1] + v[2]->world_normal * b[2];
    if (back) n = -n;
    const Shade<double> sh = light_vecs_.empty() ? shade(color, to_v3(p), to_v3(n)) : shade_per_vertex_l(en, color, p, n);
    out.ambient = to_glm(sh.ambient);
    out.diffuse = to_glm(sh.diffuse);
    out.specular = to_glm(sh.specular);
    out.undefined = sh.undefined || v[0]->normal_undefined || v[1]->normal_undefined || v[2]->normal_undefined;
    out.rgba = dvec4(out.ambient + out.diffuse + out.specular, base_alpha(s_, color));
    return out;
  }

  // A surface's inputs at a pixel, interpolated in bands of rules R: what the per-fragment kernel
  // lights (the raw normal where both interpolations are allowed), and the alpha
  template <typename R>
  struct FragmentBands {
    Vec3<Band<R>> p, n, n_raw, color;
    Band<R> alpha;
  };
  template <typename R>
  FragmentBands<R> fragment_bands(const Entry& en, const Where& w, const std::vector<VertexBand<R>>& vb) const {
    const auto& idx = s_.mesh.indices;
    const VertexBand<R>* v[3] = {&vb[idx[3 * en.prim]], &vb[idx[3 * en.prim + 1]], &vb[idx[3 * en.prim + 2]]};
    const bool back = fx_.has(kTwoSided) && !en.front;
    const Interp ip{en.bary, w.db, w.kappa, w.reach};
    FragmentBands<R> f;
    f.p = interpolate(v[0]->world_pos, v[1]->world_pos, v[2]->world_pos, ip);
    f.n = interpolate(v[0]->world_normal, v[1]->world_normal, v[2]->world_normal, ip);
    if (back) f.n = -f.n;
    if (raw_normals_differ_) {
      f.n_raw = interpolate(v[0]->world_normal_raw, v[1]->world_normal_raw, v[2]->world_normal_raw, ip);
      if (back) f.n_raw = -f.n_raw;
    }
    // (the colour only where the material takes it from the vertices: material_for reads it
    // nowhere else, and the lanes load it only then)
    if (s_.material.base_from_vertex) f.color = interpolate(v[0]->color, v[1]->color, v[2]->color, ip);
    f.alpha = interpolate(v[0]->alpha, v[1]->alpha, v[2]->alpha, ip);
    return f;
  }

  // A per-vertex scene's surface at its corners: the lit RGB of one side and the alpha, each
  // channel's three bands' bounds and their Corners; made once for the pixels of one triangle and
  // side that follow each other, not at every pixel (per fragment, the alpha's alone: the lanes
  // interpolate the rest)
  template <typename R>
  struct LitCorners {
    std::uint32_t prim = std::numeric_limits<std::uint32_t>::max();
    bool back = false;
    double lo[4][3] = {}, hi[4][3] = {};
    Corners k[4];
    // Channel c from the three bands v (their bounds and Corners)
    void set(int c, const Band<R>* const v[3]) {
      for (int i = 0; i < 3; ++i) lo[c][i] = v[i]->lo, hi[c][i] = v[i]->hi;
      k[c] = corners_of<R>(v);
    }
  };

  // A per-vertex scene's band of one surface at one pixel, in rules R: RGBA, into [lo, hi] (first:
  // the pixel's first surface, whose band it is; else hulled in)
  template <typename R>
  void vertex_band(const Entry& en, const Where& w, const std::vector<VertexBand<R>>& vb, bool first, double* lo,
                   double* hi, bool& undefined, LitCorners<R>& lit) const {
    const bool back = fx_.has(kTwoSided) && !en.front;
    if (lit.prim != en.prim || lit.back != back) {
      const auto& idx = s_.mesh.indices;
      lit.prim = en.prim, lit.back = back;
      const Band<R>* v[4][3];
      for (int i = 0; i < 3; ++i) {
        const VertexBand<R>& vi = vb[idx[3 * en.prim + static_cast<std::uint32_t>(i)]];
        const Vec3<Band<R>>& rgb = back ? vi.back : vi.front;
        v[0][i] = &rgb.x, v[1][i] = &rgb.y, v[2][i] = &rgb.z, v[3][i] = &vi.alpha;
      }
      for (int c = 0; c < 4; ++c) lit.set(c, v[c]);
    }
    const Interp ip{en.bary, w.db, w.kappa, w.reach};
    for (int c = 0; c < 4; ++c) {
      double l = 0.0, h = 0.0;
      interpolate_bounds<R>(lit.lo[c], lit.hi[c], lit.k[c], ip, l, h);
      lo[c] = first ? l : std::min(lo[c], l);
      hi[c] = first ? h : std::max(hi[c], h);
    }
    if (lit.k[0].undef || lit.k[1].undef || lit.k[2].undef) undefined = true;
  }

  // A per-fragment scene's band of one surface at one pixel, in rules R: RGBA.
  template <typename R>
  std::array<Band<R>, 4> evaluate_band(const Entry& en, const Where& w, const std::vector<VertexBand<R>>& vb,
                                       const LightingT<Band<R>>& L, KernelFn<Band<R>> kernel, bool& undefined) const {
    using B = Band<R>;
    const FragmentBands<R> f = fragment_bands(en, w, vb);
    const Shade<B> sh = kernel(L, material_for(s_, f.color, B::input), f.p, f.n);
    undefined = undefined || sh.undefined;
    Vec3<B> rgb = sh.total();
    // Whether the normal is normalised before it is interpolated is the shader's choice (the
    // textbooks do both); where the vertex normals' lengths differ, both results are allowed
    if (raw_normals_differ_) {
      const Shade<B> alt = kernel(L, material_for(s_, f.color, B::input), f.p, f.n_raw);
      if (!alt.undefined) {
        const Vec3<B> t = alt.total();
        rgb = {hull(rgb.x, t.x), hull(rgb.y, t.y), hull(rgb.z, t.z)};
      }
    }
    if (rgb.x.undef || rgb.y.undef || rgb.z.undef) undefined = true;
    return {rgb.x, rgb.y, rgb.z, f.alpha};
  }

  // The first-order bound (first_order.h) of one surface at one pixel, per RGB channel: the
  // same computation as evaluate_band's, from the same inputs and error allowances, linearised;
  // [value - bound, value + bound] of every reading is hulled into lo, hi.
  void evaluate_lin(const Entry& en, const Where& w, Tape& tape, dvec3& lo, dvec3& hi) const {
    using L = Lin;
    tape.clear();
    const Tape::Scope scope(tape);
    const auto in = [](double x) { return L(static_cast<double>(static_cast<float>(x))); };
    const auto in3 = [&](const dvec3& x) { return Vec3<L>(in(x.x), in(x.y), in(x.z)); };
    const dvec3 eye = frame_.camera.eye;
    const auto eye_rel = [&](const Vec3<L>& x) {
      if (opt_.eye_space) return x;
      const auto one = [&](const L& c, double e) {
        return L::moved(c, 1.0, L::source(0.0, HighpRules::add * ulp32(std::abs(c.v - e))));
      };
      return Vec3<L>(one(x.x, eye.x), one(x.y, eye.y), one(x.z, eye.z));
    };
    LightingT<L> Lk = lighting_for<L>(frame_, in);
    for (LightT<L>& l : Lk.lights) {
      l.position = eye_rel(l.position);
      l.direction = unit_direction_input(l.direction);
    }
    if (Lk.infinite_viewer) Lk.view_dir = unit_direction_input(Lk.view_dir);
    const KernelFn<L> kernel = kernel_for<L>(fx_.mask);
    const Mesh& m = s_.mesh;
    const dmat3 nm = normal_matrix(frame_.model);
    const auto& idx = s_.mesh.indices;
    const bool per_fragment = fx_.has(kPerFragment), back = fx_.has(kTwoSided) && !en.front;
    struct V {
      Vec3<L> pos, n, raw, color, lit;
    } v[3];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = idx[3 * en.prim + static_cast<std::uint32_t>(k)];
      v[k].pos = eye_rel(transform(frame_.model, in3(m.positions[i]), 1.0, in));
      v[k].raw = transform(nm, in3(i < m.normals.size() ? m.normals[i] : dvec3(0.0)), 0.0, in);
      normalize_checked(v[k].raw, v[k].n);
      v[k].color = in3(dvec3(verts_[i].color));
      if (!per_fragment)
        v[k].lit = kernel(Lk, material_for(s_, v[k].color, in), v[k].pos, back ? -v[k].n : v[k].n).total();
    }
    // Where the pixel lies: two barycentric shifts of size db, shared by every attribute
    const L s1 = L::source(0.0, w.db), s2 = L::source(0.0, w.db);
    const auto interp1 = [&](const L& a, const L& b, const L& c) {
      const double vmin = std::min({a.v, b.v, c.v}), vmax = std::max({a.v, b.v, c.v});
      const double mag = std::max(std::abs(vmin), std::abs(vmax)), spread = vmax - vmin;
      L x(en.bary[0] * a.v + en.bary[1] * b.v + en.bary[2] * c.v,
          tape.add(tape.add(a.id, en.bary[0], b.id, en.bary[1], 0.0), 1.0, c.id, en.bary[2], 0.0));
      x = L::moved(L::moved(x, b.v - a.v, s1), c.v - a.v, s2);
      return L::moved(x, 1.0, L::source(0.0, 16.0 * ulp32(mag * w.kappa + spread * w.reach)));
    };
    const auto interp = [&](Vec3<L> V::*f) {
      return Vec3<L>(interp1((v[0].*f).x, (v[1].*f).x, (v[2].*f).x), interp1((v[0].*f).y, (v[1].*f).y, (v[2].*f).y),
                     interp1((v[0].*f).z, (v[1].*f).z, (v[2].*f).z));
    };
    const auto widen = [&](const Vec3<L>& rgb) {
      const L c[3] = {rgb.x, rgb.y, rgb.z};
      for (int k = 0; k < 3; ++k) {
        const double f = tape.bound(c[k].id);
        lo[k] = std::min(lo[k], c[k].v - f);
        hi[k] = std::max(hi[k], c[k].v + f);
      }
    };
    if (!per_fragment) {
      widen(interp(&V::lit));
      return;
    }
    const Vec3<L> p = interp(&V::pos), color = interp(&V::color);
    Vec3<L> n = interp(&V::n);
    if (back) n = -n;
    widen(kernel(Lk, material_for(s_, color, in), p, n).total());
    if (raw_normals_differ_) {
      Vec3<L> nr = interp(&V::raw);
      if (back) nr = -nr;
      widen(kernel(Lk, material_for(s_, color, in), p, nr).total());
    }
  }

  // The band over every candidate surface of a pixel, written into `lo` and `hi`.
  template <typename R>
  void pixel_band(const std::vector<const Entry*>& cand, const std::vector<Where>& where, const std::vector<VertexBand<R>>& vb,
                  const LightingT<Band<R>>& L, KernelFn<Band<R>> kernel, std::size_t pix, Plane& lo,
                  Plane& hi, bool& undefined, LitCorners<R>& lit) const {
    for (std::size_t k = 0; k < cand.size(); ++k) {
      if (!fx_.has(kPerFragment)) {
        vertex_band(*cand[k], where[k], vb, k == 0, &lo[4 * pix], &hi[4 * pix], undefined, lit);
        continue;
      }
      const std::array<Band<R>, 4> b = evaluate_band(*cand[k], where[k], vb, L, kernel, undefined);
      for (std::size_t c = 0; c < 4; ++c) {
        double& l = lo[4 * pix + c];
        double& h = hi[4 * pix + c];
        l = k == 0 ? b[c].lo : std::min(l, b[c].lo);
        h = k == 0 ? b[c].hi : std::max(h, b[c].hi);
      }
    }
  }

  // Per-fragment band jobs waiting for the lanes: one per candidate surface of a pixel, and one
  // more for its raw normal where both interpolations are allowed (evaluate_band)
  template <typename R>
  struct LaneQueue {
    BandLaneFn<R> fn = nullptr;
    BandLaneBatch<R> batch;
    std::size_t pix[kBandLanesMax] = {};
    bool first[kBandLanesMax] = {};  // the pixel's first candidate: its band starts here
    bool alt[kBandLanesMax] = {};    // the raw-normal variant: hulled in where defined
    // Where the lanes compute values too (value_lanes: the pixels of one surface), the image they
    // go to: whether such a pixel is full waits for its value (resolve)
    Expected* ex = nullptr;
  };
  template <typename R>
  std::unique_ptr<LaneQueue<R>> lane_queue(const LightingT<Band<R>>& L, const std::vector<double>& vertices) const {
    auto q = std::make_unique<LaneQueue<R>>();
    q->fn = band_lane_fn<R>(*opt_.band_lanes);
    q->batch.lighting = &L;
    q->batch.vertices = vertices.data();
    q->batch.mask = fx_.mask;
    q->batch.material = material_for(s_, Vec3<Band<R>>(Band<R>(0.0)), Band<R>::input);
    q->batch.base_from_vertex = s_.material.base_from_vertex;
    return q;
  }
  // `undef`: per pixel, 1 where the band's arithmetic may reach an operation GLSL leaves undefined
  template <typename R>
  void flush(LaneQueue<R>& q, Plane& lo, Plane& hi, std::vector<std::uint8_t>& undef) const {
    BandLaneBatch<R>& b = q.batch;
    if (b.n == 0) return;
    q.fn(b);
    for (int j = 0; j < b.n; ++j) {
      if (q.ex && b.value[j] && !lane_value(*q.ex, q.pix[j], b.value_rgb[0][j], b.value_rgb[1][j], b.value_rgb[2][j],
                                            b.value_undefined[j]))
        continue;
      // A pixel whose value made it partial takes no band: nor its raw normal's, which may come in
      // a later batch (a guard no test reaches: a value beyond double's range comes from inputs
      // beyond binary32's, whose raw normal's band is undefined, and an undefined one is dropped)
      if (q.ex && q.ex->coverage[q.pix[j]] != Coverage::full) continue;
      if (b.undefined[j]) {
        if (q.alt[j]) continue;  // an undefined alternative is not allowed, not a mark
        undef[q.pix[j]] = 1;
      }
      for (std::size_t c = 0; c < 3; ++c) {
        double& l = lo[4 * q.pix[j] + c];
        double& h = hi[4 * q.pix[j] + c];
        l = q.first[j] ? b.lo[c][j] : std::min(l, b.lo[c][j]);
        h = q.first[j] ? b.hi[c][j] : std::max(h, b.hi[c][j]);
      }
    }
    b.n = 0;
  }
  // A value from the lanes (value_lanes) at `pix`, whose alpha is there already: written, with its
  // undefined flag; and the pixel's class, as resolve decides it for one surface (its values agree
  // with themselves unless one is not finite): false where that makes it partial, whose band is
  // then the value
  bool lane_value(Expected& ex, std::size_t pix, double r, double g, double b, bool undefined) const {
    double* v = &ex.value[4 * pix];
    v[0] = r, v[1] = g, v[2] = b;
    ex.undefined[pix] = undefined ? 1 : 0;
    const dvec4 value(v[0], v[1], v[2], v[3]);
    const dvec4 spread = value - value;
    if (std::max({spread.r, spread.g, spread.b, spread.a}) <= opt_.agree) return true;
    ex.coverage[pix] = Coverage::partial;
    ex.loose_known[pix] = 1;
    for (std::size_t c = 0; c < 4; ++c) ex.lo[4 * pix + c] = ex.hi[4 * pix + c] = v[c];
    return false;
  }
  // One surface at one pixel for the lanes, which interpolate its inputs as fragment_bands does
  // (the normal at `normal`: kLaneAttrN, or kLaneAttrNRaw)
  template <typename R>
  void push(LaneQueue<R>& q, std::size_t pix, bool first, bool alt, const Entry& en, const Where& w, int normal, Plane& lo,
            Plane& hi, std::vector<std::uint8_t>& undef, bool value = false) const {
    if (q.batch.n == kBandLanesMax) flush(q, lo, hi, undef);
    BandLaneBatch<R>& b = q.batch;
    const int j = b.n++;
    const auto& idx = s_.mesh.indices;
    for (std::size_t k = 0; k < 3; ++k) {
      b.vertex[k][j] = 3 * kLaneAttrs * static_cast<std::int64_t>(idx[3 * en.prim + k]);
      b.bary[k][j] = en.bary[static_cast<int>(k)];
      b.value_vertex[k][j] = kValueStride * static_cast<std::int64_t>(idx[3 * en.prim + k]);
    }
    b.value[j] = value;
    b.db[j] = w.db, b.kappa[j] = w.kappa, b.reach[j] = w.reach;
    b.normal[j] = 3 * normal;
    b.side[j] = fx_.has(kTwoSided) && !en.front ? -1.0 : 1.0;
    q.pix[j] = pix;
    q.first[j] = first;
    q.alt[j] = alt;
  }

  // The vertices' bands as the lanes read them (band_lanes.h: BandLaneBatch::vertices)
  template <typename R>
  static std::vector<double> lane_vertices(const std::vector<VertexBand<R>>& vb) {
    std::vector<double> t(3 * kLaneAttrs * vb.size());
    for (std::size_t i = 0; i < vb.size(); ++i) {
      const Vec3<Band<R>>* attr[4] = {&vb[i].world_pos, &vb[i].world_normal, &vb[i].world_normal_raw, &vb[i].color};
      double* o = &t[3 * kLaneAttrs * i];
      for (const Vec3<Band<R>>* a : attr)
        for (const Band<R>* c : {&a->x, &a->y, &a->z}) *o++ = c->lo, *o++ = c->hi, *o++ = c->undef ? 1.0 : 0.0;
    }
    return t;
  }

  // pixel_band for per-fragment scenes, on the lanes: the surfaces there, their alpha here
  template <typename R>
  void pixel_band_lanes(const std::vector<const Entry*>& cand, const std::vector<Where>& where,
                        const std::vector<VertexBand<R>>& vb, LaneQueue<R>& q,
                        std::size_t pix, Plane& lo, Plane& hi,
                        std::vector<std::uint8_t>& undef, LitCorners<R>& corners, bool value = false) const {
    const auto& idx = s_.mesh.indices;
    for (std::size_t k = 0; k < cand.size(); ++k) {
      const Entry& en = *cand[k];
      push(q, pix, k == 0, false, en, where[k], kLaneAttrN, lo, hi, undef, value && k == 0);
      if (raw_normals_differ_) push(q, pix, false, true, en, where[k], kLaneAttrNRaw, lo, hi, undef);
      const Interp ip{en.bary, where[k].db, where[k].kappa, where[k].reach};
      if (corners.prim != en.prim) {  // (only the alpha's: the same on both sides)
        corners.prim = en.prim;
        const Band<R>* v[3];
        for (std::uint32_t i = 0; i < 3; ++i) v[i] = &vb[idx[3 * en.prim + i]].alpha;
        corners.set(3, v);
      }
      double al = 0.0, ah = 0.0;
      interpolate_bounds<R>(corners.lo[3], corners.hi[3], corners.k[3], ip, al, ah);
      double& l = lo[4 * pix + 3];
      double& h = hi[4 * pix + 3];
      l = k == 0 ? al : std::min(l, al);
      h = k == 0 ? ah : std::max(h, ah);
    }
  }

  // 6.-7. Depth and the coverage class of every pixel
  Expected resolve() {
    Expected ex;
    ex.width = s_.width;
    ex.height = s_.height;
    ex.effects = fx_;
    ex.options = opt_;
    ex.options.only = nullptr;
    const std::size_t n = heads_.size();
    // Where the loose band's own arithmetic may reach an undefined operation (the tight band's
    // does not: the pixel is defined), it bounds nothing, and it falls back to the tight band
    std::vector<std::uint8_t> loose_undef(bands_ && opt_.loose ? n : 0, 0);
    // Left to demand, the loose band has no arrays until complete_loose makes them
    const bool loose_arrays = !bands_ || opt_.loose;
    if (!loose_arrays) ex.loose_known.assign(n, 1);
    ex.coverage.assign(n, Coverage::none);
    // The planes hold the clear colour where a pixel gets no value (nothing covers it, no surface
    // wins it, or `only` leaves it out): written by each thread over its own rows, below
    std::vector<Plane*> planes;
    if (shade_) {
      planes = {&ex.value, &ex.lo, &ex.hi};
      if (loose_arrays) planes.insert(planes.end(), {&ex.loose_lo, &ex.loose_hi});
      for (Plane* p : planes) p->resize(4 * n);  // uninitialised: every element is written below
      ex.undefined.assign(n, 0);
      if (opt_.terms) {
        ex.ambient.assign(3 * n, 0.0);
        ex.diffuse.assign(3 * n, 0.0);
        ex.specular.assign(3 * n, 0.0);
      }
    }
    // The planes every pixel with a value writes whole; the first-order ones after them
    const std::size_t n_valued = planes.size();
    // Rows in bands over threads: each pixel is resolved from read-only entry lists and
    // written once, so the bands need no locking.
    if (opt_.first_order && shade_) {
      planes.insert(planes.end(), {&ex.fo_lo, &ex.fo_hi});
      ex.fo_lo.resize(4 * n);
      ex.fo_hi.resize(4 * n);
      ex.fo_kink.assign(n, 0);
    }
    // The threads take chunks of rows, each within one band of the rasterizer's, from a shared
    // counter: the bands are cut by what walking the triangles costs (row_cuts), which is not
    // what resolving their pixels costs (per-fragment bands, several candidates); each pixel is
    // resolved as it would be by any thread.
    struct Worker {
      std::vector<const Entry*> cand;
      std::vector<std::pair<EdgeKey, int>> edges;  // both_sides_of_an_edge's
      std::vector<Where> where;  // per candidate, where a band is
      Tape tape;
      // The per-fragment bands go to the SIMD lanes in batches (band_lanes.h), where given
      std::unique_ptr<LaneQueue<TR>> lanes_t;
      std::unique_ptr<LaneQueue<LR>> lanes_l;
      LitCorners<TR> lit_t;  // the last surface's corners (per-vertex bands; per fragment, the alpha's)
      LitCorners<LR> lit_l;
      // The runs of background left unwritten (RasterOptions::leave_background), in the order found
      std::vector<std::pair<std::size_t, std::size_t>> unwritten;
    };
    const bool use_lanes = opt_.band_lanes && bands_ && fx_.has(kPerFragment);
    // The value on the lanes too, beside the band, at a pixel of one surface (most pixels): in
    // the runner's image (no loose band, no per-term images, no first-order bounds, where the
    // pixel's class is all that waits for the value) of a conforming shader's kernel
    const bool value_lanes = use_lanes && !opt_.loose && !opt_.terms && !opt_.first_order && !opt_.value_kernel &&
                             light_vecs_.empty();
    std::vector<double> lanes_vt, lanes_vl, lanes_vv;
    if (use_lanes) {
      lanes_vt = table_t_.empty() ? lane_vertices(vt_) : std::move(table_t_);
      if (opt_.loose) lanes_vl = table_l_.empty() ? lane_vertices(vl_) : std::move(table_l_);
    }
    if (value_lanes) {
      lanes_vv.resize(static_cast<std::size_t>(kValueStride) * verts_.size());
      for (std::size_t i = 0; i < verts_.size(); ++i) {
        const VertexOut& v = verts_[i];
        double* o = &lanes_vv[static_cast<std::size_t>(kValueStride) * i];
        for (int c = 0; c < 3; ++c)
          o[kValueP + c] = v.world_pos[c], o[kValueN + c] = v.world_normal[c], o[kValueColor + c] = v.color[c];
        o[kValueNormalUndefined] = v.normal_undefined ? 1.0 : 0.0;
      }
    }
    const auto rows = [&](const RowBand& rb, const int row0, const int row1, Worker& wk) {
    const std::vector<Entry>& entries = rb.entries;
    std::vector<const Entry*>& cand = wk.cand;
    std::vector<Where>& where = wk.where;
    Tape& tape = wk.tape;
    LaneQueue<TR>* const lanes_t = wk.lanes_t.get();
    LaneQueue<LR>* const lanes_l = wk.lanes_l.get();
    // The clear colour: in the first-order planes over the whole chunk first (a pixel writes only
    // their RGB), in the others at each pixel left without a value (a pixel with one writes all
    // four channels of all of them, below: written once, not twice)
    if (row1 > row0) {  // output rows: y down
      const std::size_t first = static_cast<std::size_t>(s_.height - row1) * static_cast<std::size_t>(s_.width),
                        last = static_cast<std::size_t>(s_.height - row0) * static_cast<std::size_t>(s_.width);
      for (std::size_t p = n_valued; p < planes.size(); ++p)
        for (std::size_t i = first; i < last; ++i)
          for (std::size_t c = 0; c < 4; ++c) (*planes[p])[4 * i + c] = s_.clear_color[static_cast<int>(c)];
    }
    // The clear colour in the valued planes of `count` pixels from `first` along a row, plane by
    // plane (a tenth to a fifth of a simple scene's image was writing it a pixel at a time
    // through the planes' list)
    const double clear[4] = {s_.clear_color[0], s_.clear_color[1], s_.clear_color[2], s_.clear_color[3]};
    const auto background_run = [&](const std::size_t first, const std::size_t count) {
      for (std::size_t p = 0; p < n_valued; ++p) {
        double* const o = planes[p]->data() + 4 * first;
        for (std::size_t i = 0; i < 4 * count; i += 4) o[i] = clear[0], o[i + 1] = clear[1], o[i + 2] = clear[2], o[i + 3] = clear[3];
      }
    };
    // Pixels of coverage none: the clear colour, or left unwritten and listed (the runs of one row
    // that follow each other in image order joined)
    const auto none_run = [&](const std::size_t first, const std::size_t count,
                              std::vector<std::pair<std::size_t, std::size_t>>& unwritten) {
      if (!opt_.leave_background) return background_run(first, count);
      if (!unwritten.empty() && unwritten.back().second == first) unwritten.back().second += count;
      else unwritten.emplace_back(first, first + count);
    };
    // A pixel's entries were written when its triangles were walked, far apart in memory from
    // its neighbours' on a fine mesh: the first entry of the pixel kPrefetchAhead along is
    // asked for ahead (waiting for it was a third of this loop on a torus)
    constexpr std::size_t kPrefetchAhead = 4;
    const std::size_t rows_end = static_cast<std::size_t>(row1) * static_cast<std::size_t>(s_.width);
    for (int py = row0; py < row1; ++py) {
      for (int px = 0; px < s_.width; ++px) {
        const std::size_t pix = static_cast<std::size_t>(py) * static_cast<std::size_t>(s_.width) +
                                static_cast<std::size_t>(px);
        if (pix + kPrefetchAhead < rows_end && heads_[pix + kPrefetchAhead] >= 0)
          __builtin_prefetch(&entries[static_cast<std::size_t>(heads_[pix + kPrefetchAhead])]);
        const std::size_t out_pix = static_cast<std::size_t>(s_.height - 1 - py) *
                                        static_cast<std::size_t>(s_.width) +
                                    static_cast<std::size_t>(px);
        if (heads_[pix] < 0 && !opt_.only) {  // a run of pixels nothing covers, to the row's end at most
          std::size_t run = 1;
          while (px + static_cast<int>(run) < s_.width && heads_[pix + run] < 0) ++run;
          none_run(out_pix, run, wk.unwritten);
          px += static_cast<int>(run) - 1;
          continue;
        }
        if (heads_[pix] < 0 || (opt_.only && !(*opt_.only)[out_pix])) {  // (of coverage none too)
          none_run(out_pix, 1, wk.unwritten);
          continue;
        }
        // The nearest surface sure to cover the centre hides whatever lies behind it.
        double z_sure = std::numeric_limits<double>::infinity();
        for (std::int32_t k = heads_[pix]; k >= 0; k = entries[static_cast<std::size_t>(k)].next) {
          const Entry& en = entries[static_cast<std::size_t>(k)];
          if (en.sure) z_sure = std::min(z_sure, en.z);
        }
        cand.clear();
        for (std::int32_t k = heads_[pix]; k >= 0; k = entries[static_cast<std::size_t>(k)].next) {
          const Entry& en = entries[static_cast<std::size_t>(k)];
          if (en.z <= z_sure + opt_.depth_margin) cand.push_back(&en);
        }
        bool covered = z_sure < std::numeric_limits<double>::infinity();
        if (!covered) covered = both_sides_of_an_edge(cand, rb, wk.edges);
        // The nominal winner: the nearest exactly-covering candidate, earlier on ties
        const Entry* win = nullptr;
        for (const Entry* en : cand)
          if (en->exact && (!win || en->z < win->z || (en->z == win->z && en->tri < win->tri)))
            win = en;
        if (!covered || !win) {
          ex.coverage[out_pix] = Coverage::partial;
          if (!shade_ || !win) {
            background_run(out_pix, 1);
            continue;
          }
        }
        if (!shade_) {
          ex.coverage[out_pix] = Coverage::full;
          if (cand.size() > 1) ex.coverage[out_pix] = Coverage::partial;  // no values to compare
          continue;
        }
        if (value_lanes && covered && cand.size() == 1) {
          // One surface: its value goes to the lanes with its band, and the pixel is full unless
          // the value disagrees with itself (lane_value, in flush); the alpha's value here
          ex.coverage[out_pix] = Coverage::full;
          ex.value[4 * out_pix + 3] = value_alpha(*win);
          ex.loose_known[out_pix] = 0;
          where.clear();
          where.push_back(where_of(*win, rb, px, py));
          pixel_band_lanes(cand, where, vt_, *lanes_t, out_pix, ex.lo, ex.hi, ex.undefined, wk.lit_t, true);
          continue;
        }
        const Value wv = evaluate(*win);
        dvec4 lo = wv.rgba, hi = wv.rgba;
        bool undefined = wv.undefined;
        for (const Entry* en : cand) {
          if (en == win) continue;
          const Value cv = evaluate(*en);
          lo = glm::min(lo, cv.rgba);
          hi = glm::max(hi, cv.rgba);
          undefined = undefined || cv.undefined;
        }
        const dvec4 spread = hi - lo;
        const bool agree = std::max({spread.r, spread.g, spread.b, spread.a}) <= opt_.agree;
        if (ex.coverage[out_pix] != Coverage::partial)
          ex.coverage[out_pix] = agree ? Coverage::full : Coverage::partial;
        for (int c = 0; c < 4; ++c) {
          const auto k = 4 * out_pix + static_cast<std::size_t>(c);
          ex.value[k] = wv.rgba[c];
          ex.lo[k] = lo[c];
          ex.hi[k] = hi[c];
          if (loose_arrays) ex.loose_lo[k] = lo[c], ex.loose_hi[k] = hi[c];
        }
        ex.undefined[out_pix] = undefined ? 1 : 0;
        if (bands_ && ex.coverage[out_pix] == Coverage::full) {
          where.clear();
          for (const Entry* en : cand) where.push_back(where_of(*en, rb, px, py));
          if (lanes_t) {
            pixel_band_lanes(cand, where, vt_, *lanes_t, out_pix, ex.lo, ex.hi, ex.undefined, wk.lit_t);
            if (opt_.loose)
              pixel_band_lanes(cand, where, vl_, *lanes_l, out_pix, ex.loose_lo, ex.loose_hi, loose_undef, wk.lit_l);
          } else {
            bool band_undefined = false, loose_undefined = false;
            pixel_band(cand, where, vt_, Lt_, kernel_t_, out_pix, ex.lo, ex.hi, band_undefined, wk.lit_t);
            if (opt_.loose)
              pixel_band(cand, where, vl_, Ll_, kernel_l_, out_pix, ex.loose_lo, ex.loose_hi, loose_undefined, wk.lit_l);
            if (band_undefined) ex.undefined[out_pix] = 1;
            if (loose_undefined) loose_undef[out_pix] = 1;
          }
          if (!opt_.loose) ex.loose_known[out_pix] = 0;
          if (opt_.first_order) {
            dvec3 flo(HUGE_VAL), fhi(-HUGE_VAL);
            bool kink = false;
            for (std::size_t k = 0; k < cand.size(); ++k) {
              evaluate_lin(*cand[k], where[k], tape, flo, fhi);
              kink = kink || tape.kink;
            }
            for (int c = 0; c < 3; ++c) {
              ex.fo_lo[4 * out_pix + static_cast<std::size_t>(c)] = flo[c];
              ex.fo_hi[4 * out_pix + static_cast<std::size_t>(c)] = fhi[c];
            }
            ex.fo_kink[out_pix] = kink ? 1 : 0;
          }
        }
        for (int c = 0; c < 3 && opt_.terms; ++c) {
          ex.ambient[3 * out_pix + static_cast<std::size_t>(c)] = wv.ambient[c];
          ex.diffuse[3 * out_pix + static_cast<std::size_t>(c)] = wv.diffuse[c];
          ex.specular[3 * out_pix + static_cast<std::size_t>(c)] = wv.specular[c];
        }
      }
    }
    if (lanes_t) {
      flush(*lanes_t, ex.lo, ex.hi, ex.undefined);
      flush(*lanes_l, ex.loose_lo, ex.loose_hi, loose_undef);
    }
    // The loose band contains the tight one: where its arithmetic may reach an undefined
    // operation it is the tight band, and elsewhere it takes in the tight band (the two are
    // computed apart; the hull keeps a value inside the tight band from ever lying outside the
    // loose one)
    if (bands_ && loose_arrays) {
      for (int py = row0; py < row1; ++py) {
        const std::size_t first = static_cast<std::size_t>(s_.height - 1 - py) * static_cast<std::size_t>(s_.width);
        for (std::size_t i = first; i < first + static_cast<std::size_t>(s_.width); ++i) {
          if (ex.coverage[i] != Coverage::full) continue;
          const bool fallback = loose_undef[i] != 0;
          for (std::size_t k = 4 * i; k < 4 * i + 4; ++k) {
            ex.loose_lo[k] = fallback ? ex.lo[k] : std::min(ex.loose_lo[k], ex.lo[k]);
            ex.loose_hi[k] = fallback ? ex.hi[k] : std::max(ex.loose_hi[k], ex.hi[k]);
          }
        }
      }
    }
    };
    struct Chunk {
      const RowBand* rb;
      int y0, y1;
    };
    std::vector<Chunk> chunks;
    for (const RowBand& rb : rows_)
      for (int y = rb.y0; y < rb.y1; y += kResolveChunkRows) chunks.push_back({&rb, y, std::min(rb.y1, y + kResolveChunkRows)});
    std::atomic<std::size_t> next{0};
    std::vector<std::vector<std::pair<std::size_t, std::size_t>>> unwritten(rows_.size());
    const auto work = [&](std::size_t slot) {
      Worker wk;
      if (use_lanes) wk.lanes_t = lane_queue<TR>(Lt_, lanes_vt), wk.lanes_l = lane_queue<LR>(Ll_, lanes_vl);
      if (value_lanes) {
        wk.lanes_t->ex = &ex;
        BandLaneBatch<TR>& b = wk.lanes_t->batch;
        b.value_lighting = &L_;
        b.value_mask = opt_.kernel_mask ? opt_.kernel_mask : fx_.mask;
        b.value_material = material_for(s_, Vec3<double>(0.0), exact);
        b.value_vertices = lanes_vv.data();
      }
      for (std::size_t k; (k = next.fetch_add(1, std::memory_order_relaxed)) < chunks.size();)
        rows(*chunks[k].rb, chunks[k].y0, chunks[k].y1, wk);
      unwritten[slot] = std::move(wk.unwritten);
    };
    crew_.run(rows_.size(), work);
    if (opt_.leave_background && shade_) {  // every thread's runs, in image order, those that touch joined
      ex.background = s_.clear_color;
      std::vector<std::pair<std::size_t, std::size_t>> all;
      for (const auto& u : unwritten) all.insert(all.end(), u.begin(), u.end());
      std::sort(all.begin(), all.end());
      for (const auto& r : all) {
        if (!ex.unwritten_background.empty() && ex.unwritten_background.back().second == r.first)
          ex.unwritten_background.back().second = r.second;
        else
          ex.unwritten_background.push_back(r);
      }
    }
    return ex;
  }

  const Scene& s_;
  RasterOptions opt_;
  bool shade_, bands_;
  bool raw_normals_differ_ = false;
  Effects fx_;
  Scene frame_;  // band_frame: declared before the band lightings built from it
  LightingT<double> L_;
  LightingT<Band<TR>> Lt_;
  LightingT<Band<LR>> Ll_;
  KernelFn<double> kernel_;
  KernelFn<Band<TR>> kernel_t_;
  KernelFn<Band<LR>> kernel_l_;
  std::vector<VertexOut> verts_;
  std::vector<dvec3> light_vecs_;  // VertexMistake::light_vector_per_vertex: per vertex, per light
  std::vector<VertexBand<TR>> vt_;
  std::vector<VertexBand<LR>> vl_;
  std::vector<double> table_t_, table_l_;  // their lanes' tables, where vertex_bands made them on the lanes
  std::vector<RowBand> rows_;       // per thread: its rows, and the entries of their pixels
  std::vector<std::int32_t> heads_;  // per pixel: its last entry in its rows' band, or -1
  Plane z_sure_;                     // per pixel: the nearest depth of the entries sure to cover it so far
  mutable Crew crew_{static_cast<std::size_t>(thread_count())};  // last: its threads are joined first
};

}  // namespace

LightingT<double> scene_lighting(const Scene& scene) { return lighting_for<double>(scene, exact); }
MaterialT<double> scene_material(const Scene& scene, const dvec4& color) {
  return material_for(scene, Vec3<double>(color.r, color.g, color.b), exact);
}

Expected render(const Scene& scene, const RasterOptions& options) {
  if (options.precision == Precision::mediump)
    return Rasterizer<MediumpRules, MediumpLooseRules>(scene, options, true).run();
  return Rasterizer<HighpRules, LooseRules>(scene, options, true).run();
}

std::size_t complete_loose(const Scene& scene, Expected& ex, const std::vector<std::uint8_t>& want) {
  if (ex.loose_known.empty()) return 0;
  const std::size_t n = ex.coverage.size();
  std::vector<std::uint8_t> only(n, 0);
  std::size_t count = 0;
  for (std::size_t i = 0; i < n && i < want.size(); ++i)
    if (want[i] && !ex.loose_known[i]) only[i] = 1, ++count;
  if (count == 0) return 0;
  RasterOptions o = ex.options;
  o.loose = true;
  o.only = &only;
  o.terms = false;
  const Expected part = render(scene, o);
  if (ex.loose_lo.size() != ex.lo.size()) {  // the first: the arrays, holding the tight band
    ex.loose_lo = ex.lo;
    ex.loose_hi = ex.hi;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!only[i]) continue;
    for (std::size_t k = 4 * i; k < 4 * i + 4; ++k) ex.loose_lo[k] = part.loose_lo[k], ex.loose_hi[k] = part.loose_hi[k];
    ex.loose_known[i] = 1;
  }
  ex.loose_made += count;
  return count;
}

std::vector<Coverage> coverage_only(const Scene& scene, const RasterOptions& options) {
  return Rasterizer<HighpRules, LooseRules>(scene, options, false).run().coverage;
}

BandRatio band_ratio(const Expected& ex) {
  BandRatio r;
  if (ex.fo_lo.empty()) return r;
  double sum = 0.0;
  for (int y = 0; y < ex.height; ++y) {
    for (int x = 0; x < ex.width; ++x) {
      const std::size_t i = ex.index(x, y);
      if (ex.coverage[i] != Coverage::full || ex.undefined[i]) continue;
      if (ex.fo_kink[i]) {
        ++r.kinks;
        continue;
      }
      ++r.pixels;
      for (int c = 0; c < 3; ++c) {
        const std::size_t k = 4 * i + static_cast<std::size_t>(c);
        // below one binary32 rounding of the value, widths are not compared
        const double t = 0x1p-24 * std::abs(ex.value[k]) + 1e-30;
        const double q = (ex.hi[k] - ex.lo[k] + t) / (ex.fo_hi[k] - ex.fo_lo[k] + t);
        sum += q;
        if (q > r.max) r.max = q, r.x = x, r.y = y, r.channel = c;
        r.min = std::min(r.min, q);
      }
    }
  }
  r.mean = r.pixels ? sum / (3.0 * static_cast<double>(r.pixels)) : 0.0;
  if (!r.pixels) r.min = 0.0;
  return r;
}

}  // namespace shadecheck::ref
