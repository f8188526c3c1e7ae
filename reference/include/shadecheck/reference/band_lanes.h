// The bands' kernel on SIMD lanes: the per-fragment band of up to kBandLanesMax pixels in one
// call, each lane one surface at one pixel: its inputs interpolated, then lit.
//
// The implementation (reference/fast/band_lanes-inl.h, target shadecheck::fast) instantiates the
// same templated model (model.h) over a vector interval type whose every operation is band.h's,
// lane by lane and in the same order: the same IEEE double operations, std::min and std::max's
// choices on ties, the same library calls for the transcendental functions of the unit-vector
// marks (per lane). Its bands are therefore the scalar path's, bit for bit; the scalar path
// stays as the check (tests compare the two on every case of the library). It is compiled for
// several targets (on x86-64: the baseline, AVX2, AVX-512), which give the same bits; the widest
// the CPU supports is taken.
//
// The reference proper keeps to GLM: it reaches the lanes only through RasterOptions::band_lanes,
// a table of function pointers the harness hands it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "shadecheck/reference/band.h"
#include "shadecheck/reference/model.h"

namespace shadecheck::ref {

inline constexpr int kBandLanesMax = 256;

// The vertices' bands the lanes interpolate: per vertex, kLaneAttrs components (position,
// normal, raw normal, colour: three each), each as lo, hi and undef (1 or 0), at
// vertices[3 * (kLaneAttrs * vertex + attribute + component) + {0, 1, 2}]
inline constexpr int kLaneAttrP = 0, kLaneAttrN = 3, kLaneAttrNRaw = 6, kLaneAttrColor = 9, kLaneAttrs = 12;

// The vertices' double values the lanes interpolate for the value (the rasterizer's per-fragment
// evaluate): per vertex, position, normal and colour (RGB), three each, then 1 where the
// vertex's normal is undefined (else 0), at value_vertices[kValueStride * vertex + ...]
inline constexpr int kValueP = 0, kValueN = 3, kValueColor = 6, kValueNormalUndefined = 9, kValueStride = 12;

// One call's pixels: per lane, one surface at one pixel as the rasterizer found it (its
// triangle's vertices, the barycentrics and how uncertain they and the interpolators are: the
// rasterizer's Interp), which the lanes interpolate (its interpolate(), lane by lane) into the
// kernel's inputs; the scene-wide lighting and the material; and the outputs.
template <typename R>
struct BandLaneBatch {
  const LightingT<Band<R>>* lighting = nullptr;
  std::uint32_t mask = 0;         // the kernel's effect mask (kernel_for)
  MaterialT<Band<R>> material;    // ka and kd are replaced by the colour where base_from_vertex
  bool base_from_vertex = false;
  const double* vertices = nullptr;  // the table above, in rules R's bands
  int n = 0;
  std::int64_t vertex[3][kBandLanesMax];  // the triangle's vertices' first elements in `vertices`
  double bary[3][kBandLanesMax];
  double db[kBandLanesMax], kappa[kBandLanesMax], reach[kBandLanesMax];
  std::int64_t normal[kBandLanesMax];  // the normal lit: 3 * kLaneAttrN, or 3 * kLaneAttrNRaw
  double side[kBandLanesMax];          // -1 where the normal is negated (the back of a two-sided surface), else 1
  // Out: the lit colour's band (the kernel's total), per channel, and whether GLSL leaves it open
  // (Shade::undefined, or any channel's band)
  double lo[3][kBandLanesMax], hi[3][kBandLanesMax];
  bool undefined[kBandLanesMax] = {};
  // The value too, where `value_lighting` is set, of the lanes that ask for it (value): the
  // double kernel of `value_mask` lit with the same double operations in the same order as the
  // rasterizer's scalar evaluate (and the same C library's pow per lane), so the same bits
  const LightingT<double>* value_lighting = nullptr;
  std::uint32_t value_mask = 0;
  MaterialT<double> value_material;       // ka and kd are replaced by the colour where base_from_vertex
  const double* value_vertices = nullptr;  // the table above
  std::int64_t value_vertex[3][kBandLanesMax];  // the triangle's vertices' first elements in value_vertices
  bool value[kBandLanesMax] = {};
  // Out, where value: the RGB the double kernel gives, and whether it is undefined (the kernel's
  // flag, or a vertex's normal)
  double value_rgb[3][kBandLanesMax];
  bool value_undefined[kBandLanesMax] = {};
};

template <typename R> using BandLaneFn = void (*)(BandLaneBatch<R>&);

// The per-fragment vertices' table above (BandLaneBatch::vertices) made on the lanes, as the
// rasterizer's scalar vertex stage makes it (vertex_bands, then its lane_vertices), bit for bit:
// for the vertices [begin, end), the position M p (moved by one rounding at its distance from the
// eye where `eye_relative`), the raw normal N n and that normalised; each from the binary32
// inputs in `inputs` (per vertex 12 doubles: the position's x, y, z and then the normal's, each as
// Band::input's lo and hi) and the matrices' entries as the shader receives them (Band::input of
// M[column][row], N[column][row]). The colour's entries of the table are not written.
// Per vertex (`lighting` set, `table` null): the lit colour's bands instead, the kernel's total at
// the normalised normal (and at its negation where `two_sided`), from the colour's inputs
// (`colours`: per vertex its R, G, B as Band::input's lo and hi), into `lit`: per vertex and side
// (front, back), per channel, lo, hi and undef (1 or 0).
template <typename R>
struct VertexTableJob {
  std::size_t begin = 0, end = 0;
  const double* inputs = nullptr;
  Band<R> model[4][3];
  Band<R> normal[3][3];
  bool eye_relative = false;
  double eye[3] = {0.0, 0.0, 0.0};
  double* table = nullptr;
  const LightingT<Band<R>>* lighting = nullptr;
  std::uint32_t mask = 0;
  MaterialT<Band<R>> material;  // ka and kd are replaced by the colour where base_from_vertex
  bool base_from_vertex = false, two_sided = false;
  const double* colours = nullptr;
  double* lit = nullptr;
};
template <typename R> using VertexTableFn = void (*)(const VertexTableJob<R>&);

struct BandLanes {
  BandLaneFn<HighpRules> highp = nullptr;
  BandLaneFn<LooseRules> loose = nullptr;
  BandLaneFn<MediumpRules> mediump = nullptr;
  BandLaneFn<MediumpLooseRules> mediump_loose = nullptr;
  const char* target = "";  // Highway's target ("SSE4", "AVX2", ...)
  int lanes = 0;            // doubles per vector
  // The kernel's minimum and maximum of a[i] and b[i], for i < n (std::min(a, b) and std::max(a,
  // b) bit for bit, NaNs and signed zeros included), for the tests
  void (*min_max)(const double* a, const double* b, double* lo, double* hi, std::size_t n) = nullptr;
  // The vertices' table (VertexTableJob), per rules
  VertexTableFn<HighpRules> table_highp = nullptr;
  VertexTableFn<LooseRules> table_loose = nullptr;
  VertexTableFn<MediumpRules> table_mediump = nullptr;
  VertexTableFn<MediumpLooseRules> table_mediump_loose = nullptr;
};

template <typename R> BandLaneFn<R> band_lane_fn(const BandLanes& t) {
  if constexpr (std::is_same_v<R, HighpRules>) return t.highp;
  else if constexpr (std::is_same_v<R, LooseRules>) return t.loose;
  else if constexpr (std::is_same_v<R, MediumpRules>) return t.mediump;
  else return t.mediump_loose;
}
template <typename R> VertexTableFn<R> vertex_table_fn(const BandLanes& t) {
  if constexpr (std::is_same_v<R, HighpRules>) return t.table_highp;
  else if constexpr (std::is_same_v<R, LooseRules>) return t.table_loose;
  else if constexpr (std::is_same_v<R, MediumpRules>) return t.table_mediump;
  else return t.table_mediump_loose;
}

// The lanes of this build (shadecheck::fast): the widest target the CPU supports
const BandLanes& simd_band_lanes();
// Every target of this build the CPU supports, widest first; the last is the baseline
const std::vector<const BandLanes*>& band_lane_targets();
const BandLanes& baseline_band_lanes();

}  // namespace shadecheck::ref
