// The software rasterizer: what every pixel of a scene must be under GL's rules.
//
// It follows the GL pipeline step by step (GL 4.6 sections 13.6 "Coordinate transformations",
// 14.6 "Polygons"):
//   1. vertex stage: clip = P V M p; lighting per vertex where the scene asks for it;
//   2. clipping against the near and far planes (and a guard band for x and y);
//   3. perspective division and the viewport transform;
//   4. snapping to 8 sub-pixel bits, as llvmpipe does;
//   5. coverage at pixel centres with exact integer edge functions;
//   6. depth test (LESS) on window z interpolated linearly in screen space;
//   7. perspective-correct interpolation of every attribute.
// Each pixel gets a coverage class. A pixel whose centre lies within `edge_margin_px` of an edge
// may be decided either way by a conforming rasterizer, so it is *partial* unless the triangles
// that may cover it all give the same value (the two sides of a shared edge of a smooth mesh).
#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "shadecheck/reference/effects.h"
#include "shadecheck/reference/model.h"
#include "shadecheck/reference/scene.h"

namespace shadecheck::ref {

enum class Coverage : std::uint8_t { none = 0, partial = 1, full = 2 };

// The precision the bands assume: GLSL highp (binary32), or ESSL mediump (relative 2^-10).
enum class Precision { highp, mediump };

// A vertex stage that hands the lighting the wrong geometry (the catalogue's mistakes, value only)
enum class VertexMistake {
  none,
  normals_by_model,         // n' = mat3(M) n, not the normal matrix
  normals_untransformed,    // n' = n, the object-space normal
  normals_as_points,        // n' = (M vec4(n, 1)).xyz: the translation leaks in
  normals_unnormalised,     // n' = N n, its length kept (with a kernel that does not normalise)
  positions_untransformed,  // the lighting's point is the object-space position
  light_vector_per_vertex,  // l = normalize(light - p) per vertex, interpolated, renormalised
};

struct RasterOptions {
  // A pixel centre closer than this to an edge may fall either side in GL: 1/64 pixel, four
  // times llvmpipe's sub-pixel step of 1/256, to absorb single-precision vertex transforms.
  double edge_margin_px = 1.0 / 64.0;
  // Half the sub-pixel step of a GL that snaps vertices to its grid (round to nearest) and then
  // interpolates attributes from the snapped positions, as SwiftShader does with GL ES's 4
  // sub-pixel bits (1/32). The reference then takes its barycentrics from positions snapped to
  // that grid too; a coordinate within binary32's reach of a midpoint between two grid points may
  // be rounded either way, and that triangle's barycentrics get the uncertainty of a move by the
  // whole snap. 0: attributes from the binary32 positions, as llvmpipe interpolates them.
  double vertex_snap_px = 0.0;
  // Two surfaces closer than this in window depth ([0, 1]) may be resolved either way.
  double depth_margin = 1e-5;
  // Candidate values of a pixel near a shared edge that differ by more than this (absolute,
  // output units) make the pixel partial rather than full.
  double agree = 1.0 / 4096.0;
  // Compute the per-pixel bands (band.h) as well as the value. Off: the value alone, for
  // benchmarks of the value kernel and coverage tests.
  bool bands = true;
  // The value kernel's effect mask; 0: the scene's own (derive_effects). A benchmark sets a wider
  // mask (kAllEffects) to measure what specialisation saves; the image is the same.
  std::uint32_t kernel_mask = 0;
  Precision precision = Precision::highp;
  // The frame the shader's inputs arrive in. World (false): the bands are built from world-space
  // inputs, and allow a shader to form positions relative to the eye (one rounding at each
  // position's distance from the eye). Eye (true): from the inputs an eye-space profile uploads,
  // V M as the model matrix, its normal matrix, lights carried by V, the eye at the origin. The
  // value is the same in both; the roundings are not.
  bool eye_space = false;
  // Also compute, at every full pixel, the first-order bound of the tight band's arithmetic
  // (first_order.h): Expected::fo_lo, fo_hi, fo_kink. For the benchmark and the tests that keep
  // the bands honest; highp only; several times the cost of the bands.
  bool first_order = false;
  // Threads for the per-pixel resolve (values and bands); 0: one per hardware thread.
  int threads = 0;
  // Tests only: walk every pixel of each triangle's bounding box, as the walk did before it
  // found each row's run of pixels inside the edges (raster.cpp: triangle); the same image.
  bool whole_boxes = false;
  // Tests only: an entry for every fragment, those behind a surface already sure to cover the
  // pixel by more than depth_margin too, which the walk leaves out (none of them is ever a
  // candidate); the same image.
  bool every_entry = false;
  // The catalogue of mistakes (mistakes.h) draws what a wrong shader would: another value
  // kernel, or a wrong vertex stage (VertexMistake). Off for everything else; the value only.
  KernelFn<double> value_kernel = nullptr;
  VertexMistake vertex_mistake = VertexMistake::none;
  // The value with the transformed normal interpolated as it is (renormalised per fragment), not
  // normalised per vertex first: a conforming shader may do either, and where the normals' lengths
  // differ (a non-uniform scale) the two differ within the band. The catalogue draws a mistake
  // both ways to match a shader's image.
  bool raw_normals = false;
  // The per-fragment bands on SIMD lanes (band_lanes.h: simd_band_lanes() of shadecheck::fast),
  // bit for bit the scalar path's; null: the scalar path.
  const struct BandLanes* band_lanes = nullptr;
  // Compute the loose (quality-warning) band as well as the tight one. Off: only where it is
  // asked for later (complete_loose): the comparator reads the loose band only at a pixel whose
  // value lies outside the tight band, and a run that passes has none, so the loose band's
  // kernel (about as costly as the tight band's) is left out of every image that passes.
  bool loose = true;
  // The per-term images (Expected::ambient, diffuse, specular), which grading reads; a verdict
  // does not
  bool terms = true;
  // Leave the planes of the pixels nothing covers unwritten, and list them in
  // Expected::unwritten_background (write_background fills them in), as a read from the reference
  // cache does: the runner's image, whose comparator reads no pixel of coverage none. Writing the
  // clear colour into 96 bytes a pixel was the larger part of a small object's image.
  bool leave_background = false;
  // Resolve only the pixels marked 1 here (image order, top row first; complete_loose); others
  // keep the background. Null: every pixel.
  const std::vector<std::uint8_t>* only = nullptr;
};

// An allocator whose resize leaves new doubles unwritten (default-initialised): an image's
// planes are written whole by whoever makes them (the rasterizer over its threads' rows, the
// cache's reader), and zero-filling megabytes first cost a tenth of a small scene's image.
template <typename T> struct UninitializedAllocator : std::allocator<T> {
  template <typename U> struct rebind { using other = UninitializedAllocator<U>; };
  UninitializedAllocator() = default;
  template <typename U> UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}  // NOLINT: as std::allocator's
  template <typename U> void construct(U* p) noexcept { ::new (static_cast<void*>(p)) U; }
  template <typename U, typename... A> void construct(U* p, A&&... a) { ::new (static_cast<void*>(p)) U(std::forward<A>(a)...); }
};
// RGBA per pixel, 4 doubles each; `resize` leaves new elements unwritten (`assign` to fill)
using Plane = std::vector<double, UninitializedAllocator<double>>;

// The expected image. Images are stored top row first (as written to files); x right, y down.
struct Expected {
  int width = 0;
  int height = 0;
  Plane value;   // RGBA per pixel, unclamped I (what an RGBA32F target holds)
  // RGBA per pixel: the band a conforming binary32 implementation may produce (GLSL's highp
  // rules, band.h), over every surface that may cover the pixel, and the looser
  // quality-warning band around it. Unclamped; the comparator quantises for RGBA8. Equal to
  // `value` where no band was computed (background, partial pixels, bands off).
  Plane lo, hi;
  Plane loose_lo, loose_hi;
  // RasterOptions::loose off: per pixel, 0 where the loose band is still to be computed (the
  // loose arrays are empty until complete_loose first makes them; then they hold the tight band
  // there, which the loose band contains); empty: known everywhere.
  std::vector<std::uint8_t> loose_known;
  std::size_t loose_made = 0;  // pixels complete_loose has computed into it (what a cache re-stores)
  // The options it was made with (complete_loose makes the rest of it with them)
  RasterOptions options;
  std::vector<Coverage> coverage;
  std::vector<std::uint8_t> undefined;  // 1 where GLSL leaves the result open
  // RasterOptions::first_order: per full pixel, RGBA (alpha: the value), value +- the
  // first-order bound over every surface and reading the tight band allows, and 1 where a kink
  // of the model lies within that bound (the linearisation does not hold there). Empty otherwise.
  Plane fo_lo, fo_hi;
  std::vector<std::uint8_t> fo_kink;
  // Per-term images (RGB), for attribution of a student's image to terms (RasterOptions::terms).
  std::vector<double> ambient, diffuse, specular;
  Effects effects;
  // A read from the reference cache may leave the background unwritten (harness:
  // reference_cache.h), and so does the rasterizer under RasterOptions::leave_background: runs
  // [from, to) of pixels in image order, each of coverage none, whose planes hold the clear
  // colour `background` once write_background has run and are unwritten until then. The comparator reads no pixel of coverage none; anything else that reads the
  // planes calls write_background first. Empty: every pixel written.
  std::vector<std::pair<std::size_t, std::size_t>> unwritten_background;
  dvec4 background{0.0};

  [[nodiscard]] std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  }
  [[nodiscard]] std::size_t count(Coverage c) const;
};

// The kernel's inputs for a scene, in double: its lights, and the material at a vertex colour.
LightingT<double> scene_lighting(const Scene& scene);
MaterialT<double> scene_material(const Scene& scene, const dvec4& color);

// Renders the scene with the model evaluated in double precision.
Expected render(const Scene& scene, const RasterOptions& options = {});

// Writes the background a read from the reference cache left unwritten (Expected::
// unwritten_background) into every plane the image has; nothing where it left none.
void write_background(Expected& ex);

// Whether the loose band is known at pixel i (image order).
inline bool loose_known(const Expected& ex, std::size_t i) {
  return ex.loose_known.empty() || (ex.loose_known[i] != 0 && ex.loose_lo.size() == ex.lo.size());
}

// Computes the loose band of `ex` (rendered from `scene` with RasterOptions::loose off) at the
// pixels marked 1 in `want` (image order) where it is not known yet, with the options `ex` was
// made with: the same bits the full render gives there. Returns how many pixels it computed.
std::size_t complete_loose(const Scene& scene, Expected& ex, const std::vector<std::uint8_t>& want);

// How much wider the tight band is than the first-order bound of its arithmetic
// (RasterOptions::first_order), over the full, defined pixels where no kink of the model lies
// within the bound: the largest ratio of widths (and where: image coordinates, RGB channel), the
// mean, and how many pixels were compared and how many left out for a kink.
struct BandRatio {
  double max = 0.0, mean = 0.0, min = 1e300;
  std::size_t pixels = 0, kinks = 0;
  int x = 0, y = 0, channel = 0;
};
BandRatio band_ratio(const Expected& ex);

// The coverage classes alone (no shading), for tests of the rasterizer against GL.
std::vector<Coverage> coverage_only(const Scene& scene, const RasterOptions& options = {});

}  // namespace shadecheck::ref
