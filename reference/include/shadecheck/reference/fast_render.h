// The reference in float mode, built for speed: the same kernel (model.h) in binary32, shading
// SIMD lanes of pixels through Google Highway, rows split over threads, a plain z-buffer. No
// bands, no coverage classes: it answers "what does the model give in binary32", as fast as a
// GL driver draws the scene, for the speed and accuracy benchmarks.
#pragma once

#include <vector>

#include "shadecheck/reference/scene.h"

namespace shadecheck::ref {

struct FastImage {
  int width = 0, height = 0;
  std::vector<float> rgba;          // top row first
  std::vector<unsigned char> covered;
};

// `threads` <= 0: one per hardware thread.
FastImage render_float(const Scene& scene, int threads = 0);

// The SIMD target Highway compiled the shading for ("SSE4", "AVX2", ...) and its lane count.
const char* fast_simd_target();
int fast_simd_lanes();

}  // namespace shadecheck::ref
