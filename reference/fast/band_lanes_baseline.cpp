// The bands' kernel (band_lanes-inl.h) compiled with the library's own flags: the lanes every CPU this build runs on has.
#define SHADECHECK_LANES_ENTRY band_lanes_baseline
#include "band_lanes-inl.h"
