// The bands' kernel (band_lanes-inl.h) compiled for AVX-512 (band_lanes.cpp takes it only where the CPU and the OS support it).
#define SHADECHECK_LANES_ENTRY band_lanes_avx3
#include "band_lanes-inl.h"
