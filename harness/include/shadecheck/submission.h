// A student's submission: a vertex + fragment shader pair, or a WebGL page or script from which
// the shaders are extracted (PROFILES.md; docs/grading.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shadecheck/renderer.h"

namespace shadecheck {

// A submission's files are read up to this size (and never through a symbolic link).
inline constexpr std::uintmax_t kMaxSubmissionFileBytes = 4u << 20;

struct Submission {
  std::string name;  // the folder's or file's name
  std::string path;
  ShaderFile vertex, fragment;
};

// The shaders in a JavaScript or HTML text: `VSHADER_SOURCE = '...\n' + '...'` concatenations
// (comments between the pieces), template literals (`...`), and <script type="x-shader/x-vertex">
// / x-fragment tags. Throws InputError naming `path` when a stage is not found; line numbers
// of the extracted shaders map to the line where the shader starts in the file (LineMap).
struct Extracted {
  ShaderFile vertex, fragment;
};
Extracted extract_shaders(const std::string& text, const std::string& path);

// One submission from a path: a folder holding *.vert and *.frag (or one .js / .html), or a
// .js / .html file, or a folder of those. Throws InputError.
Submission load_submission(const std::string& path);

// The submissions under `path`: the path itself if it is one, otherwise one per subfolder (and
// per .js / .html file directly inside), in name order.
std::vector<std::string> list_submissions(const std::string& path);

}  // namespace shadecheck
