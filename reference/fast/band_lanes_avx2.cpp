// The bands' kernel (band_lanes-inl.h) compiled for AVX2 (band_lanes.cpp takes it only where the CPU and the OS support it).
#define SHADECHECK_LANES_ENTRY band_lanes_avx2
#include "band_lanes-inl.h"
