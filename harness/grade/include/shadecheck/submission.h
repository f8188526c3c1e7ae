// A student's submission, taken in as students hand it in (docs/grading.md, "Submissions"):
// shader files of any common extension (.vert .frag .vs .fs .glsl .vsh .fsh, shader.vert.glsl,
// vertex.glsl ...), and shader strings in .js .mjs .ts .tsx .jsx .html files, in any variable,
// in concatenations, template literals, ['...'].join('\n') arrays and <script> tags of any type
// spelling. A shader is found by its content (a vertex shader writes gl_Position, a fragment
// shader gl_FragColor, gl_FragData or an `out vec4`); a file or variable name is the tie-breaker.
// Everything is read by plain scanning (no recursion, no regular expressions), without following
// symbolic links, at most kMaxSubmissionFileBytes a file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "shadecheck/renderer.h"

namespace shadecheck {

inline constexpr std::uintmax_t kMaxSubmissionFileBytes = 4u << 20;

enum class Stage { vertex, fragment };

// One shader found in a file: its text, where it stands, how it was written.
struct FoundShader {
  Stage stage = Stage::vertex;
  ShaderFile file;   // path relative to the submission; lines map to that file's own lines
  int line = 0;      // the file's line where it starts
  std::string how;   // "a string concatenation", "a template literal", "a <script> tag", "a shader file"
  bool by_name = false;  // the stage was told by a name, the content did not say
};

// The stage a GLSL text is written for, by its content; nullopt where it has no main() or does
// not say (neither gl_Position nor a fragment output).
std::optional<Stage> stage_by_content(const std::string& glsl);
// The stage a file or variable name says ("vertex.glsl", "phong_vs", "FSHADER_SOURCE"), if any.
std::optional<Stage> stage_by_name(const std::string& name);

// Every shader in a .js / .ts / .html text (html: by `path`'s extension), in the order of the file.
std::vector<FoundShader> shaders_in_page(const std::string& text, const std::string& path);

struct Submission {
  std::string name;  // the folder's or file's name
  std::string path;
  ShaderFile vertex, fragment;
  std::vector<std::string> notes;  // what intake chose where it had a choice ("also found ...")
};

// The first vertex and fragment shader of a page or script. Throws InputError naming `path`
// when a stage is missing.
struct Extracted {
  ShaderFile vertex, fragment;
};
Extracted extract_shaders(const std::string& text, const std::string& path);

// One submission from a path: a shader, page or script file, or a folder holding them at any
// depth (no links followed; hidden folders and node_modules passed over). A pair from one file
// is preferred where several files hold shaders. Throws InputError naming every file it looked at
// when no pair is found.
Submission load_submission(const std::string& path);

// The submissions under `path`: the path itself where it is a file, or a folder with shader or
// page files directly inside, or where `one` says so, or a folder of which fewer than two
// subfolders hold a shader pair (a student's src/ beside lib/); otherwise (a folder of folders: a
// batch) one per subfolder, in name order. A link in a batch is listed, to get a status of its own.
std::vector<std::string> list_submissions(const std::string& path, bool one = false);

}  // namespace shadecheck
