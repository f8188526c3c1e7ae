// Grading a whole page in the browser (private to the grade layer; grade() calls it for
// runtime = "browser").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "shadecheck/grade.h"
#include "shadecheck/submission.h"

namespace shadecheck {

// Grades the page of the submission at `path` against every case into `g` (its cases, status,
// message, notes); `shown` gets the shaders the page handed WebGL, for the report. What the page
// does wrong is a status of the submission; only an unusable browser throws (EnvironmentError).
void grade_page(const Assignment& a, const std::vector<CaseSpec>& cases, const std::string& path, const GradeOptions& opt,
                const std::string& sub_dir, SubmissionGrade& g, std::optional<Submission>& shown);

}  // namespace shadecheck
