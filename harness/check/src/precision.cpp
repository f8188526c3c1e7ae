#include "shadecheck/profile.h"
#include "shadecheck/precision.h"

#include <cctype>
#include <string_view>
#include <vector>

namespace shadecheck {

namespace {

bool id_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// The words of a line, comments already removed
std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (id_char(c)) {
      cur += c;
      continue;
    }
    if (!cur.empty()) out.push_back(cur);
    cur.clear();
    if (!std::isspace(static_cast<unsigned char>(c))) out.emplace_back(1, c);
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool float_type(std::string_view w) {
  return w == "float" || w == "vec2" || w == "vec3" || w == "vec4" || w == "mat2" || w == "mat3" || w == "mat4";
}

}  // namespace

DeclaredPrecision declared_precision(const ShaderFile& shader, bool fragment) {
  DeclaredPrecision out;
  DeclaredPrecision default_stmt;  // the last default precision statement for float
  // The lines, comments removed (a block comment may span lines)
  std::vector<std::string> lines;
  {
    std::string cur;
    bool block = false;
    const std::string& t = shader.text;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (block) {
        if (t.compare(i, 2, "*/") == 0) block = false, ++i;
        else if (t[i] == '\n') lines.push_back(cur), cur.clear();
        continue;
      }
      if (t.compare(i, 2, "/*") == 0) {
        block = true;
        ++i;
      } else if (t.compare(i, 2, "//") == 0) {
        while (i + 1 < t.size() && t[i + 1] != '\n') ++i;
      } else if (t[i] == '\n') {
        lines.push_back(cur);
        cur.clear();
      } else {
        cur += t[i];
      }
    }
    lines.push_back(cur);
  }
  // Conditional compilation: what is defined in an ES context; anything else counts as taken
  const auto defined = [&](const std::string& name) { return name == "GL_ES" || (fragment && name == "GL_FRAGMENT_PRECISION_HIGH"); };
  struct Level {
    bool active, taken;
  };
  std::vector<Level> stack;
  const auto active = [&] {
    for (const Level& l : stack)
      if (!l.active) return false;
    return true;
  };
  int depth = 0;  // braces: a default statement counts at global scope only
  for (std::size_t n = 0; n < lines.size(); ++n) {
    const std::vector<std::string> w = words(lines[n]);
    if (w.empty()) continue;
    if (w[0] == "#") {
      const std::string d = w.size() > 1 ? w[1] : "";
      const std::string arg = w.size() > 2 ? (w[2] == "defined" && w.size() > 3 ? (w[3] == "(" && w.size() > 4 ? w[4] : w[3]) : w[2]) : "";
      if (d == "ifdef" || d == "ifndef" || d == "if") {
        bool on = true;
        if (d == "ifdef") on = defined(arg);
        else if (d == "ifndef") on = !defined(arg);
        else if (arg == "GL_ES" || arg == "GL_FRAGMENT_PRECISION_HIGH") on = defined(arg);
        stack.push_back({on, on});
      } else if ((d == "else" || d == "elif") && !stack.empty()) {
        Level& l = stack.back();
        l.active = !l.taken;
        l.taken = true;
      } else if (d == "endif" && !stack.empty()) {
        stack.pop_back();
      }
      continue;
    }
    if (!active()) continue;
    const int file_line = shader.lines.to_file(static_cast<int>(n) + 1);
    for (std::size_t k = 0; k < w.size(); ++k) {
      if (w[k] == "{") ++depth;
      if (w[k] == "}") --depth;
      const bool low = w[k] == "mediump" || w[k] == "lowp";
      if (w[k] == "precision" && k + 2 < w.size() && w[k + 2] == "float" && depth == 0) {
        default_stmt.mediump = w[k + 1] == "mediump" || w[k + 1] == "lowp";
        default_stmt.line = file_line;
        default_stmt.what = "precision " + w[k + 1] + " float;";
        ++k;
      } else if (low && k + 1 < w.size() && float_type(w[k + 1]) && !(k > 0 && w[k - 1] == "precision")) {
        if (!out.mediump) out = {true, file_line, w[k] + " " + w[k + 1] + " ..."};
      }
    }
  }
  if (default_stmt.mediump && (!out.mediump || default_stmt.line < out.line)) return default_stmt;
  return out;
}

}  // namespace shadecheck

namespace shadecheck {

ContextApi context_for_shaders(const std::string& profile, const ShaderFile& vertex, const ShaderFile& fragment) {
  for (const GlslVersion& x : {glsl_version_of(vertex.text), glsl_version_of(fragment.text)})
    if (x.declared) return x.es ? (x.number >= 300 ? ContextApi::gles3 : ContextApi::gles2) : ContextApi::gl_compat;
  // No #version line: the profile's rule, where it has one
  if (const Profile* p = builtin_profile(profile)) {
    switch (p->context) {
      case DefaultContext::gles2: return ContextApi::gles2;
      case DefaultContext::gles3: return ContextApi::gles3;
      case DefaultContext::gl: return ContextApi::gl_compat;
      case DefaultContext::derived: break;
    }
  }
  const auto has_precision = [](const std::string& t) {
    for (std::size_t at = t.find("precision"); at != std::string::npos; at = t.find("precision", at + 1)) {
      const bool left = at == 0 || !(std::isalnum(static_cast<unsigned char>(t[at - 1])) || t[at - 1] == '_');
      if (left && at + 9 < t.size() && std::isspace(static_cast<unsigned char>(t[at + 9]))) return true;
    }
    return false;
  };
  return has_precision(vertex.text) || has_precision(fragment.text) ? ContextApi::gles2 : ContextApi::gl_compat;
}

}  // namespace shadecheck
