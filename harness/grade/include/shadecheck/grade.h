// Grading: an assignment (which cases, points, the required model, the profile) applied to
// student submissions, each in a child process with a timeout and a memory limit
// (docs/grading.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "shadecheck/case_file.h"
#include "shadecheck/compare.h"
#include "shadecheck/image.h"
#include "shadecheck/reference/scene.h"

namespace shadecheck {

struct AssignmentCase {
  std::string name;  // a case of the library
  double points = 1.0;
};

// Quantities the assignment itself fixes in the GLSL ([assignment.constants]): every case is
// judged with these values in its scene, and a shader need not declare a uniform for them.
struct AssignmentConstants {
  std::optional<ref::dvec3> ks, specular_light, ambient_light;
  std::optional<double> shininess;
  [[nodiscard]] bool empty() const { return !ks && !specular_light && !ambient_light && !shininess; }
};

struct Assignment {
  std::string file;
  std::string title;
  std::string profile = "webgl-guide";
  std::optional<ref::SpecularModel> specular;  // required of every case
  std::optional<ref::Frequency> frequency;
  std::optional<bool> specular_gated;  // specular_gate = "n.l" (true) | "none": the model variation the assignment declares
  std::string cases_dir;                       // the library, relative to the assignment file
  std::vector<AssignmentCase> cases;
  Target target = Target::rgba32f;
  double timeout_seconds = 5.0;                // per case, wall clock
  double memory_mb = 2048.0;                   // address-space limit of each child
  bool highp_required = false;                 // precision = "highp-required": a mediump shader fails
  AssignmentConstants constants;
  // runtime = "browser": a submission is a whole WebGL page, opened in headless Chromium
  // (browser.h); its program's scene and its drawing are graded (docs/grading.md, "Whole pages")
  std::string runtime = "gl";                  // gl | browser
  std::string page;                            // the page's file name in a submission (empty: its one .html)
  std::string lib_dir;                         // a folder served at the page's ../lib/ (the book's lib/), if any
  int frame = 1;                               // the frame of the page judged
  double page_timeout_seconds = 30.0;          // the browser's whole capture of one page
};

// The assignment's cases from its library, with the model it requires and its constants applied.
// Throws InputError for a case the library lacks.
std::vector<CaseSpec> assignment_cases(const Assignment& a);

// What an assignment author should hear before grading: each catalogued mistake that a shader for
// the features the assignment asks for can make, and that none of its cases can tell from a
// correct shader ("no case of this assignment can tell ... from a correct shader"), one line each.
std::vector<std::string> assignment_warnings(const Assignment& a, const std::vector<CaseSpec>& cases);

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
  std::string attribution;  // "ambient 100%, diffuse 98%, specular 0% of what the model gives (...)"
  std::string log;          // driver log of a compile error
  // In the student's words (docs/grading.md): what is wrong, where on the image, what to change
  std::string summary;      // "your image looks like: ..." or "your image differs from the expected one ..."
  std::string where;        // "3758 pixels (28% of the object), in the highlight (70%) ..."
  std::string fix;          // the catalogue's advice for the mistake it names
  std::string mistake;      // the catalogue's mistake the image matches, if one does, in words
  std::vector<std::string> mistake_names;  // ... and by name (mistakes.h), every one that draws that image
  std::vector<std::string> worst;  // the worst pixels: "(x, y, G): expected 0.25, yours 0.5"
  double max_error = 0.0;
  std::vector<std::string> images;  // relative to the submission's output folder
  double seconds = 0.0;
  // A whole page (runtime browser): what its program's scene gets wrong against the case's, each
  // in words that name the quantity, and the drawing's own verdict against the page's scene
  std::vector<std::string> scene_findings;
  std::string drawing;      // "correct", "wrong: ...", "not judged: ..."; empty for shaders alone
};

// A mistake the submission's images show, said once for the submission with the cases it shows in
struct Finding {
  std::vector<std::string> names;  // the mistakes every one of its cases names (mistakes.h)
  std::string what, fix;
  std::vector<std::string> cases;
};

struct SubmissionGrade {
  std::string name, path;
  std::vector<Finding> findings;  // each named mistake once, in the order first seen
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
  std::string runtime;  // gl | browser; empty: the assignment's
  std::string chromium; // the browser's program (empty: chromium-headless-shell on PATH)
  std::string browser_gl = "swiftshader";  // swiftshader | egl: what ANGLE draws with in the browser
};

// Grades every submission under the paths (one per subfolder, or the path itself); writes
// out_dir/<name>/results.json (Gradescope), out_dir/<name>/report.html, out_dir/gradebook.csv.
std::vector<SubmissionGrade> grade(const Assignment& a, const std::vector<std::string>& paths, const GradeOptions& opt);

// Fits the GL image as alpha ambient + beta diffuse + gamma specular over the full pixels (least
// squares on RGB), from the reference's per-term images; a term is absent where the scene has
// none. The fit means something only where it explains the image: its residual a quarter of the
// image's error or less (or under 1/255 RMS), every factor within [-0.05, 3].
struct Attribution {
  double ambient = 0.0, diffuse = 0.0, specular = 0.0;
  bool has_ambient = false, has_diffuse = false, has_specular = false;
  double residual_rms = 0.0;  // RMS of the image minus the fitted mix
  double error_rms = 0.0;     // RMS of the image minus the model's
  bool meaningful = false;
  // "ambient 100%, diffuse 100%, specular 0% of what the model gives (the mix leaves RMS 0.0004)",
  // or "the image is not a mix of the three terms (the best mix leaves RMS 0.08 of 0.1)"
  [[nodiscard]] std::string describe() const;
};
Attribution attribute_terms(const ref::Expected& ex, const Image& actual);

// The catalogue's mistakes (mistakes.h) whose image matches the GL image far better than the
// correct model does (RMS a quarter or less, and under 0.02): the best, and those that draw the
// same image; empty where none does.
struct NamedMistake {
  std::vector<ref::Mistake> mistakes;
  std::string what;  // "the view vector is reversed (...); or, the same image: reflect(l, n) ..."
  std::string fix;   // what to change, for the first
};
// `eye_space`: the profile hands the shader eye-space inputs (Profile::eye_space()).
NamedMistake name_the_mistake(const ref::Scene& scene, const ref::Expected& ex, const Image& actual, Target t,
                              bool eye_space = false);

// Where on the image the wrong pixels lie, in a student's words: how many, which part of the
// lighting (the highlight, the lit side, the side facing away from the light), and where the worst
// one is ("top left of the object"). Empty where no pixel is wrong.
std::string where_wrong(const ref::Expected& ex, const Image& actual, Target t);

}  // namespace shadecheck
