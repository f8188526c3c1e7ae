// Which of the bands' kernels this process uses: the widest target this build was compiled for
// that the CPU and the OS support (Highway's own test of CPUID and XCR0), else the baseline. The
// targets give the same bands bit for bit (band_lanes-inl.h), so the choice changes only speed.
#include "shadecheck/reference/band_lanes.h"

#include <hwy/targets.h>

#include "lanes_targets.h"

namespace shadecheck::ref {

const std::vector<const BandLanes*>& band_lane_targets() {
  static const std::vector<const BandLanes*> targets = [] {
    std::vector<const BandLanes*> t;
#ifdef SHADECHECK_WIDE_LANES
    const std::int64_t supported = hwy::SupportedTargets();
    if (supported & HWY_AVX3) t.push_back(&band_lanes_avx3());
    if (supported & HWY_AVX2) t.push_back(&band_lanes_avx2());
#endif
    t.push_back(&band_lanes_baseline());
    return t;
  }();
  return targets;
}

const BandLanes& simd_band_lanes() { return *band_lane_targets().front(); }
const BandLanes& baseline_band_lanes() { return *band_lane_targets().back(); }

}  // namespace shadecheck::ref
