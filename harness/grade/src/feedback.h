// Feedback on a submission's image (private to the grade layer, beside grade.h's attribution and
// mistake naming).
#pragma once

#include <cstddef>
#include <string>

#include "shadecheck/grade.h"
#include "shadecheck/image.h"
#include "shadecheck/reference/raster.h"

namespace shadecheck {

// "your shader outputs NaN at 1200 of 3000 compared pixels, first at (42, 80): ..." with the
// usual causes for the terms the scene has
// The first line a student reads about a failed case: the mistake the image looks like, or how
// the terms of the image differ from the model's where the fit says so, or that it differs.
std::string student_summary(const NamedMistake& nm, const Attribution& at);
// ... and about a case that passes: "correct", or correct within the looser band (warn)
std::string student_pass(Verdict v);

// What the comparison of a drawing says, into `g` (whose reason is the comparator's): the worst
// pixels, NaN or Inf named where they are, the terms' fit, and for a drawing that is not `ok`
// the catalogued mistake it looks like, where it is wrong and the summary a student reads.
void describe_drawing(const ref::Scene& scene, const ref::Expected& ex, const CompareResult& cmp, const Image& actual,
                      Target target, bool eye_space, bool ok, CaseGrade& g);

std::string nonfinite_reason(const ref::Scene& scene, const ref::Expected& ex, const Image& act, std::size_t count);

}  // namespace shadecheck
