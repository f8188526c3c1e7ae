// The bands' kernel as compiled for each target (band_lanes-inl.h), for band_lanes.cpp to choose
// from at run time. Private to shadecheck::fast.
#pragma once

#include "shadecheck/reference/band_lanes.h"

namespace shadecheck::ref {

const BandLanes& band_lanes_baseline();  // the library's own flags (on x86-64: SSE4.2)
#ifdef SHADECHECK_WIDE_LANES
const BandLanes& band_lanes_avx2();  // x86-64: AVX2, FMA, BMI2, F16C (4 doubles)
const BandLanes& band_lanes_avx3();  // x86-64: AVX-512 F, VL, DQ, BW (8 doubles)
#endif

}  // namespace shadecheck::ref
