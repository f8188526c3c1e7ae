// Scanning submitted text (private to the grade layer): file kinds by name, GLSL content tests,
// and text traced to its source lines; js_scan.cpp finds shaders in pages, submission.cpp walks
// a submission's files.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "shadecheck/submission.h"

namespace shadecheck::detail {

// Text with the line of the source character each of its characters came from
struct Traced {
  std::string text;
  std::vector<int> lines;
  void add(char c, int line) {
    text += c;
    lines.push_back(line);
  }
};

bool is_page(const std::string& name);        // .js .mjs .cjs .ts .tsx .jsx .html .htm
bool is_html(const std::string& name);
bool is_shader_file(const std::string& name);  // .vert .frag .glsl .vs .fs .vsh .fsh ...
std::string without_comments(const std::string& glsl);
bool has_main(const std::string& glsl);         // `void main(` with any spacing
// The shader a traced text is, by content (or by `name_hint` where the content has a main() but
// does not say the stage); nullopt where it is none.
std::optional<FoundShader> as_shader(const Traced& value, const std::string& path, const std::string& name_hint,
                                     const std::string& how, int line);

}  // namespace shadecheck::detail
