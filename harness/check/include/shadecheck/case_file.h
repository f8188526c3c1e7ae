// Case files (TOML, docs/cases.md): a scene, the shaders, the tolerance. Parsed into plain data;
// every error names the file and line.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "shadecheck/compare.h"
#include "shadecheck/image.h"
#include "shadecheck/reference/raster.h"
#include "shadecheck/reference/mistakes.h"
#include "shadecheck/reference/scene.h"
#include "shadecheck/renderer.h"

namespace shadecheck {

struct CaseSpec {
  std::string name;         // "seed.lighted_cube"
  std::string description;
  std::string file;         // the case file, as found
  std::string file_hash;    // FNV-1a 64 of the file's bytes, hex
  std::string profile;      // "webgl-guide" | "icg"
  ShaderFile vertex, fragment;
  ref::Precision precision = ref::Precision::highp;  // what the bands assume; the golden shaders' float precision on GLES
  ref::Scene scene;
  std::vector<Target> targets;  // which targets the case runs on (default: both)
  Tolerance tolerance_rgba32f, tolerance_rgba8;
  // How much wider than the first-order bound of its arithmetic the tight band may be at any
  // full pixel (ref::band_ratio; `bench accuracy` prints it, a test holds it), and why, where a
  // case needs more than the default 4.
  double band_ratio_limit = 4.0;
  std::string band_ratio_why;
  // [case] detects: the catalogued mistakes (reference/mistakes.h) the case is there to expose;
  // a test holds each to the computed sensitivity matrix (sensitivity.h)
  std::vector<ref::Mistake> detects;
  // [case] blind_to / blind_why: mistakes its effects imply it shows but it cannot, and why (the
  // book's per-vertex cube misses its own highlight at the vertices)
  std::vector<ref::Mistake> blind_to;
  std::string blind_why;
  // Quantities the shader fixes in its own GLSL (an assignment's [assignment.constants], by
  // quantity_name: "specular_light", "shininess", ...): the scene already holds the shader's
  // values, and a shader that declares no uniform for them is not thereby not-applicable
  std::vector<std::string> fixed_in_shader;

  [[nodiscard]] const Tolerance& tolerance(Target t) const {
    return t == Target::rgba8 ? tolerance_rgba8 : tolerance_rgba32f;
  }
};

// A known-wrong shader that must fail at least one of the cases it is run against.
struct MutantSpec {
  std::string name;      // "mutants.unclamped_ndotl"
  std::string mistake;   // "n.l not clamped at 0"
  std::string file;
  std::string file_hash;
  ShaderFile vertex, fragment;
  std::string profile = "native";          // runs on the cases of this profile only
  std::vector<std::string> case_patterns;  // globs over case names
};

struct Suite {
  std::vector<CaseSpec> cases;
  std::vector<MutantSpec> mutants;
};

// Default thresholds: 1e-5 absolute on RGBA32F (output units), 1 LSB on RGBA8.
Tolerance default_tolerance(Target t);

// Loads one file: a case (a [case] table) or a mutant (a [mutant] table). Throws InputError.
// Files over kMaxCaseFileBytes are refused.
inline constexpr std::uintmax_t kMaxCaseFileBytes = 4u << 20;
void load_file(const std::string& path, Suite& suite);
// The same from text already read (`path` names it in errors, and shader and mesh paths are
// relative to it): what the fuzz target drives.
void load_text(const std::string& text, const std::string& path, Suite& suite);
// The *.toml files under each path (a file or a folder, recursively, in name order). A path
// that does not exist, a looping link or an unreadable folder throws InputError, or, where
// `errors` is given, is named there and passed over.
std::vector<std::string> list_case_files(const std::vector<std::string>& paths,
                                         std::vector<std::string>* errors = nullptr);

// A Wavefront OBJ mesh from text (every face index range-checked); throws InputError naming
// `path`. The OBJ reader of [mesh] kind = "obj", and what its fuzz target drives.
ref::Mesh parse_obj_text(const std::string& text, const std::string& path);

// What the reference and the comparison of one case hold per pixel (the expected image with its
// bands, per-term images, coverage, GL's image and the error map), measured: the loader refuses
// an [image] whose estimate is over the memory budget.
inline constexpr std::size_t kReferenceBytesPerPixel = 320;
// Half the machine's memory (or of RLIMIT_AS, where lower); SHADECHECK_MEMORY_MB overrides.
std::size_t memory_budget_bytes();
// Empty where width x height fits the budget, else the message naming the estimate and the limit.
std::string memory_problem(int width, int height);
// Loads every *.toml under each path (a file or a folder, recursively, in name order).
Suite load_suite(const std::vector<std::string>& paths);

std::string fnv1a64_hex(const std::string& bytes);
bool glob_match(const std::string& pattern, const std::string& text);

}  // namespace shadecheck
