// Feedback on a submission's image (private to the grade layer, beside grade.h's attribution and
// mistake naming).
#pragma once

#include <cstddef>
#include <string>

#include "shadecheck/image.h"
#include "shadecheck/reference/raster.h"

namespace shadecheck {

// "your shader outputs NaN at 1200 of 3000 compared pixels, first at (42, 80): ..." with the
// usual causes for the terms the scene has
std::string nonfinite_reason(const ref::Scene& scene, const ref::Expected& ex, const Image& act, std::size_t count);

}  // namespace shadecheck
