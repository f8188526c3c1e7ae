// Grading: an assignment (which cases, points, the required model, the profile) applied to
// student submissions, each in a child process with a timeout and a memory limit
// (docs/grading.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "shadecheck/compare.h"
#include "shadecheck/image.h"
#include "shadecheck/reference/scene.h"

namespace shadecheck {

struct AssignmentCase {
  std::string name;  // a case of the library
  double points = 1.0;
};

struct Assignment {
  std::string file;
  std::string title;
  std::string profile = "webgl-guide";
  std::optional<ref::SpecularModel> specular;  // required of every case
  std::optional<ref::Frequency> frequency;
  std::string cases_dir;                       // the library, relative to the assignment file
  std::vector<AssignmentCase> cases;
  Target target = Target::rgba32f;
  double timeout_seconds = 5.0;                // per case, wall clock
  double memory_mb = 2048.0;                   // address-space limit of each child
  bool highp_required = false;                 // precision = "highp-required": a mediump shader fails
};

// A child process needs this much address space for llvmpipe's context and JIT before any shader
// runs (measured on Mesa 22.3.6): memory_mb below it is refused when the assignment is read.
inline constexpr double kMinChildMemoryMb = 1024.0;

// Throws InputError naming the file and line.
Assignment load_assignment(const std::string& path);
// The same from text already read (`path` names it in errors): what the fuzz target drives.
Assignment load_assignment_text(const std::string& text, const std::string& path);

struct CaseGrade {
  std::string name;
  double points = 0.0, max_points = 0.0;
  std::string verdict;  // verdict_name(), or "timeout" / "crash"
  std::string reason;
  std::string attribution;  // "ambient 100%, diffuse 98%, specular 0% of what the model gives"
  std::string log;          // driver log of a compile error
  std::string mistake;      // the catalogue's mistake the image matches, if one does
  std::vector<std::string> worst;  // the worst pixels: "(x, y, G): expected 0.25, yours 0.5"
  double max_error = 0.0;
  std::vector<std::string> images;  // relative to the submission's output folder
  double seconds = 0.0;
};

struct SubmissionGrade {
  std::string name, path;
  std::string status = "graded";  // graded | no-shaders | input-error
  std::string message;            // about the whole submission (a compile error shared by every case, say)
  std::string log;                // the driver's log of that error
  std::vector<std::string> notes; // what intake chose where it had a choice
  double score = 0.0, max_score = 0.0;
  std::vector<CaseGrade> cases;
  double seconds = 0.0;
};

struct GradeOptions {
  std::string out_dir = "grades";
  std::string backend = "egl";  // egl: the profile's own API (webgl-guide: GLES 2, icg: GLES 3)
  bool images = true;
  bool single = false;  // every path is one submission, even a folder of folders (--gradescope)
};

// Grades every submission under the paths (one per subfolder, or the path itself); writes
// out_dir/<name>/results.json (Gradescope), out_dir/<name>/report.html, out_dir/gradebook.csv.
std::vector<SubmissionGrade> grade(const Assignment& a, const std::vector<std::string>& paths, const GradeOptions& opt);

// Fits the GL image as alpha ambient + beta diffuse + gamma specular over the full pixels (least
// squares on RGB), from the reference's per-term images; false where a term is absent.
struct Attribution {
  double ambient = 0.0, diffuse = 0.0, specular = 0.0;
  bool has_ambient = false, has_diffuse = false, has_specular = false;
  [[nodiscard]] std::string describe() const;
};
Attribution attribute_terms(const ref::Expected& ex, const Image& actual);

// The catalogue's mistake (mistakes.h) whose image matches the GL image far better than the
// correct model does (RMS a quarter or less, and under 0.02), in words; empty where none does.
std::string name_the_mistake(const ref::Scene& scene, const ref::Expected& ex, const Image& actual, Target t);

}  // namespace shadecheck
