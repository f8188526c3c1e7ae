// Case files (TOML, docs/cases.md): a scene, the shaders, the tolerance. Parsed into plain data;
// every error names the file and line.
#pragma once

#include <string>
#include <vector>

#include "shadecheck/compare.h"
#include "shadecheck/image.h"
#include "shadecheck/reference/raster.h"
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
void load_file(const std::string& path, Suite& suite);
// The *.toml files under each path (a file or a folder, recursively, in name order); a path
// that does not exist throws InputError.
std::vector<std::string> list_case_files(const std::vector<std::string>& paths);
// Loads every *.toml under each path (a file or a folder, recursively, in name order).
Suite load_suite(const std::vector<std::string>& paths);

std::string fnv1a64_hex(const std::string& bytes);
bool glob_match(const std::string& pattern, const std::string& text);

}  // namespace shadecheck
