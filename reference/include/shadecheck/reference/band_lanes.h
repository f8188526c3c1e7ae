// The bands' kernel on SIMD lanes: the per-fragment band of up to kBandLanesMax pixels in one
// call, each lane one pixel's interpolated inputs.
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

#include <cstdint>
#include <vector>

#include "shadecheck/reference/band.h"
#include "shadecheck/reference/model.h"

namespace shadecheck::ref {

inline constexpr int kBandLanesMax = 64;

// One call's pixels: the kernel's inputs as bands (interpolated position, normal and colour),
// the scene-wide lighting and the material, and the outputs.
template <typename R>
struct BandLaneBatch {
  const LightingT<Band<R>>* lighting = nullptr;
  std::uint32_t mask = 0;         // the kernel's effect mask (kernel_for)
  MaterialT<Band<R>> material;    // ka and kd are replaced by the colour where base_from_vertex
  bool base_from_vertex = false;
  int n = 0;
  Vec3<Band<R>> p[kBandLanesMax], normal[kBandLanesMax], color[kBandLanesMax];
  // Out: the lit colour (the kernel's total) and whether GLSL leaves it open (Shade::undefined)
  Vec3<Band<R>> rgb[kBandLanesMax];
  bool undefined[kBandLanesMax] = {};
};

template <typename R> using BandLaneFn = void (*)(BandLaneBatch<R>&);

struct BandLanes {
  BandLaneFn<HighpRules> highp = nullptr;
  BandLaneFn<LooseRules> loose = nullptr;
  BandLaneFn<MediumpRules> mediump = nullptr;
  BandLaneFn<MediumpLooseRules> mediump_loose = nullptr;
  const char* target = "";  // Highway's target ("SSE4", "AVX2", ...)
  int lanes = 0;            // doubles per vector
};

template <typename R> BandLaneFn<R> band_lane_fn(const BandLanes& t) {
  if constexpr (std::is_same_v<R, HighpRules>) return t.highp;
  else if constexpr (std::is_same_v<R, LooseRules>) return t.loose;
  else if constexpr (std::is_same_v<R, MediumpRules>) return t.mediump;
  else return t.mediump_loose;
}

// The lanes of this build (shadecheck::fast): the widest target the CPU supports
const BandLanes& simd_band_lanes();
// Every target of this build the CPU supports, widest first; the last is the baseline
const std::vector<const BandLanes*>& band_lane_targets();
const BandLanes& baseline_band_lanes();

}  // namespace shadecheck::ref
