// Finding shaders in text by what they are (docs/grading.md, "Where the shaders are"): the
// stage of a GLSL text by its content or a name, and every shader string of a JavaScript,
// TypeScript or HTML text, each character traced to the line it came from.
#include "scan.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string_view>

#include <fmt/format.h>

#include "shadecheck/errors.h"

namespace shadecheck {

using namespace detail;

namespace detail {

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }
std::string lowered(std::string s) {
  for (char& c : s) c = lower(c);
  return s;
}
bool ends_with(const std::string& s, std::string_view tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '$'; }
bool space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// File kinds by name
bool is_page(const std::string& name) {
  const std::string n = lowered(name);
  for (const char* e : {".js", ".mjs", ".cjs", ".ts", ".tsx", ".jsx", ".html", ".htm"})
    if (ends_with(n, e)) return true;
  return false;
}
bool is_html(const std::string& name) {
  const std::string n = lowered(name);
  return ends_with(n, ".html") || ends_with(n, ".htm");
}
bool is_shader_file(const std::string& name) {
  const std::string n = lowered(name);
  for (const char* e : {".vert", ".frag", ".vs", ".fs", ".glsl", ".vsh", ".fsh", ".vertex", ".fragment", ".vshader",
                        ".fshader", ".vp", ".fp", ".essl", ".gl"})
    if (ends_with(n, e)) return true;
  return false;
}

// The text without comments, strings of the shader's own being rare: for the content tests.
std::string without_comments(const std::string& t) {
  std::string out;
  out.reserve(t.size());
  for (std::size_t i = 0; i < t.size();) {
    if (t.compare(i, 2, "//") == 0) {
      while (i < t.size() && t[i] != '\n') ++i;
    } else if (t.compare(i, 2, "/*") == 0) {
      const std::size_t e = t.find("*/", i + 2);
      i = e == std::string::npos ? t.size() : e + 2;
      out += ' ';
    } else {
      out += t[i++];
    }
  }
  return out;
}

bool has_word(const std::string& t, std::string_view w) {
  for (std::size_t at = t.find(w); at != std::string::npos; at = t.find(w, at + 1)) {
    const bool left = at == 0 || !ident_char(t[at - 1]);
    const bool right = at + w.size() >= t.size() || !ident_char(t[at + w.size()]);
    if (left && right) return true;
  }
  return false;
}

// `void main(` with any spacing
bool has_main(const std::string& t) {
  for (std::size_t at = t.find("main"); at != std::string::npos; at = t.find("main", at + 1)) {
    if (at > 0 && ident_char(t[at - 1])) continue;
    std::size_t r = at + 4;
    while (r < t.size() && space(t[r])) ++r;
    if (r >= t.size() || t[r] != '(') continue;
    std::size_t l = at;
    while (l > 0 && space(t[l - 1])) --l;
    if (l >= 4 && t.compare(l - 4, 4, "void") == 0 && (l == 4 || !ident_char(t[l - 5]))) return true;
  }
  return false;
}

// A global `out vec4 x;` (ESSL 3.00 / GLSL 1.30+ fragment output), with optional layout and precision
bool has_fragment_out(const std::string& t) {
  for (std::size_t at = t.find("out"); at != std::string::npos; at = t.find("out", at + 1)) {
    if ((at > 0 && ident_char(t[at - 1])) || (at + 3 < t.size() && ident_char(t[at + 3]))) continue;
    std::size_t i = at + 3;
    while (i < t.size() && space(t[i])) ++i;
    for (const char* q : {"highp", "mediump", "lowp"})
      if (t.compare(i, std::strlen(q), q) == 0) {
        i += std::strlen(q);
        while (i < t.size() && space(t[i])) ++i;
      }
    if (t.compare(i, 4, "vec4") == 0 || t.compare(i, 4, "vec3") == 0) return true;
  }
  return false;
}

}  // namespace detail

std::optional<Stage> stage_by_content(const std::string& glsl) {
  const std::string t = without_comments(glsl);
  if (!has_main(t)) return std::nullopt;
  const bool vertex = has_word(t, "gl_Position");
  const bool fragment = has_word(t, "gl_FragColor") || has_word(t, "gl_FragData") ||
                        (!vertex && has_fragment_out(t));
  if (vertex == fragment) return std::nullopt;
  return vertex ? Stage::vertex : Stage::fragment;
}

std::optional<Stage> stage_by_name(const std::string& name) {
  // Tokens of the name: "shader.vert.glsl" -> shader, vert, glsl; "phongVS" -> phong, vs
  std::vector<std::string> tokens;
  std::string cur;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool upper_start = i > 0 && std::isupper(static_cast<unsigned char>(c)) && std::islower(static_cast<unsigned char>(name[i - 1]));
    if (!std::isalnum(static_cast<unsigned char>(c)) || upper_start) {
      if (!cur.empty()) tokens.push_back(lowered(cur));
      cur.clear();
      if (!std::isalnum(static_cast<unsigned char>(c))) continue;
    }
    cur += c;
  }
  if (!cur.empty()) tokens.push_back(lowered(cur));
  bool v = false, f = false;
  for (const std::string& tk : tokens) {
    if (tk == "vs" || tk == "vsh" || tk == "vp" || tk == "vshader" || tk.rfind("vert", 0) == 0 || tk == "vsource") v = true;
    if (tk == "fs" || tk == "fsh" || tk == "fp" || tk == "fshader" || tk.rfind("frag", 0) == 0 || tk == "pixel" ||
        tk == "ps" || tk == "fsource")
      f = true;
    // VSHADER_SOURCE, FSHADER: one letter glued to "shader"
    if (tk == "vshader_source" || (tk.size() > 6 && tk[0] == 'v' && tk.compare(1, 6, "shader") == 0)) v = true;
    if (tk.size() > 6 && tk[0] == 'f' && tk.compare(1, 6, "shader") == 0) f = true;
  }
  if (v == f) return std::nullopt;
  return v ? Stage::vertex : Stage::fragment;
}

namespace detail {

// Scans JavaScript (or TypeScript) text for string expressions: literals joined by '+',
// ['...', '...'].join('\n') arrays, template literals (a ${...} interpolation reads as empty).
// Comments and regular-expression literals are skipped. Plain loops: no input recurses.
class JsScanner {
 public:
  JsScanner(const std::string& t, int first_line) : t_(t), line_(first_line) {}

  struct Expr {
    Traced value;
    std::size_t at = 0;
    int line = 0;
    std::string name;  // the identifier assigned to, where there is one
    std::string how;
  };

  std::vector<Expr> all() {
    std::vector<Expr> out;
    char prev = '\0';  // the last significant character, to tell a regex literal from a division
    std::string last_ident;
    while (i_ < t_.size()) {
      const char c = t_[i_];
      if (c == '\n') {
        ++line_;
        ++i_;
        continue;
      }
      if (space(c)) {
        ++i_;
        continue;
      }
      if (skip_comment()) continue;
      if (c == '\'' || c == '"' || c == '`') {
        Expr e = expression();
        e.name = last_ident;
        if (!e.value.text.empty()) out.push_back(std::move(e));
        prev = '\'';
        continue;
      }
      if (c == '[') {
        const std::size_t save = i_;
        const int save_line = line_;
        Expr e;
        if (joined_array(e)) {
          e.name = last_ident;
          out.push_back(std::move(e));
          prev = ')';
          continue;
        }
        i_ = save, line_ = save_line;
      }
      if (c == '/' && (prev == '\0' || std::strchr("(,=:[!&|?{};+-*%<>~^", prev))) {
        skip_regex();
        prev = '/';
        continue;
      }
      if (ident_char(c)) {
        std::size_t e = i_;
        while (e < t_.size() && ident_char(t_[e])) ++e;
        const std::string word = t_.substr(i_, e - i_);
        i_ = e;
        if (word != "var" && word != "let" && word != "const" && word != "return" && word != "export") last_ident = word;
        prev = 'a';
        continue;
      }
      if (c == ';' || c == '}' || c == '{') last_ident.clear();
      prev = c;
      ++i_;
    }
    return out;
  }

 private:
  bool skip_comment() {
    if (t_.compare(i_, 2, "//") == 0) {
      while (i_ < t_.size() && t_[i_] != '\n') ++i_;
      return true;
    }
    if (t_.compare(i_, 2, "/*") == 0) {
      i_ += 2;
      while (i_ < t_.size() && t_.compare(i_, 2, "*/") != 0) {
        if (t_[i_] == '\n') ++line_;
        ++i_;
      }
      i_ = std::min(t_.size(), i_ + 2);
      return true;
    }
    return false;
  }
  void skip_space_and_comments() {
    for (;;) {
      while (i_ < t_.size() && space(t_[i_])) {
        if (t_[i_] == '\n') ++line_;
        ++i_;
      }
      if (!skip_comment()) return;
    }
  }
  void skip_regex() {
    ++i_;
    bool in_class = false;
    while (i_ < t_.size() && t_[i_] != '\n') {
      const char c = t_[i_];
      if (c == '\\') {
        i_ += 2;
        continue;
      }
      if (c == '[') in_class = true;
      else if (c == ']') in_class = false;
      else if (c == '/' && !in_class) {
        ++i_;
        return;
      }
      ++i_;
    }
  }
  // One literal at i_ (a quote), appended to `out`; false where it does not end.
  bool literal(Traced& out) {
    const char q = t_[i_++];
    while (i_ < t_.size() && t_[i_] != q) {
      const char c = t_[i_];
      if (c == '\\' && i_ + 1 < t_.size()) {
        const char e = t_[i_ + 1];
        const int at = line_;
        i_ += 2;
        if (e == '\n') {  // a line continuation
          ++line_;
          continue;
        }
        out.add(e == 'n' ? '\n' : e == 't' ? '\t' : e == 'r' ? '\r' : e, at);
        continue;
      }
      if (c == '\n') {
        if (q != '`') return false;  // unterminated
        out.add('\n', line_);
        ++line_;
        ++i_;
        continue;
      }
      if (q == '`' && c == '$' && i_ + 1 < t_.size() && t_[i_ + 1] == '{') {
        // ${...}: skipped, braces counted (strings inside it are not read)
        int depth = 0;
        for (; i_ < t_.size(); ++i_) {
          if (t_[i_] == '\n') ++line_;
          if (t_[i_] == '{') ++depth;
          if (t_[i_] == '}' && --depth == 0) break;
        }
        ++i_;
        continue;
      }
      out.add(c, line_);
      ++i_;
    }
    if (i_ >= t_.size()) return false;
    ++i_;
    return true;
  }
  // 'a' + 'b' // comment \n + `c`
  Expr expression() {
    Expr e;
    e.at = i_;
    e.line = line_;
    e.how = t_[i_] == '`' ? "a template literal" : "a string";
    int pieces = 0;
    while (i_ < t_.size() && (t_[i_] == '\'' || t_[i_] == '"' || t_[i_] == '`')) {
      if (!literal(e.value)) break;
      ++pieces;
      const std::size_t save = i_;
      const int save_line = line_;
      skip_space_and_comments();
      if (i_ < t_.size() && t_[i_] == '+') {
        ++i_;
        skip_space_and_comments();
        if (i_ < t_.size() && (t_[i_] == '\'' || t_[i_] == '"' || t_[i_] == '`')) continue;
      }
      i_ = save, line_ = save_line;
      break;
    }
    if (pieces > 1) e.how = "a string concatenation";
    return e;
  }
  // ['a', 'b'].join('\n')
  bool joined_array(Expr& e) {
    e.at = i_;
    e.line = line_;
    e.how = "an array of strings joined";
    ++i_;
    std::vector<Traced> items;
    for (;;) {
      skip_space_and_comments();
      if (i_ >= t_.size()) return false;
      if (t_[i_] == ']') break;
      if (t_[i_] != '\'' && t_[i_] != '"' && t_[i_] != '`') return false;
      Traced item;
      if (!literal(item)) return false;
      items.push_back(std::move(item));
      skip_space_and_comments();
      if (i_ < t_.size() && t_[i_] == ',') {
        ++i_;
        continue;
      }
      if (i_ < t_.size() && t_[i_] == ']') break;
      return false;
    }
    ++i_;
    skip_space_and_comments();
    if (t_.compare(i_, 5, ".join") != 0) return false;
    i_ += 5;
    skip_space_and_comments();
    if (i_ >= t_.size() || t_[i_] != '(') return false;
    ++i_;
    skip_space_and_comments();
    Traced sep;
    if (i_ < t_.size() && (t_[i_] == '\'' || t_[i_] == '"' || t_[i_] == '`')) {
      if (!literal(sep)) return false;
      skip_space_and_comments();
    } else {
      sep.add(',', line_);  // join() with no argument
    }
    if (i_ >= t_.size() || t_[i_] != ')') return false;
    ++i_;
    for (std::size_t k = 0; k < items.size(); ++k) {
      if (k > 0)
        for (std::size_t s = 0; s < sep.text.size(); ++s) e.value.add(sep.text[s], items[k - 1].lines.empty() ? e.line : items[k - 1].lines.back());
      for (std::size_t c = 0; c < items[k].text.size(); ++c) e.value.add(items[k].text[c], items[k].lines[c]);
    }
    return !items.empty();
  }

  const std::string& t_;
  std::size_t i_ = 0;
  int line_;
};

// The file's line of each line of a traced text
std::vector<int> line_table(const Traced& t, int fallback) {
  std::vector<int> out;
  bool start = true;
  for (std::size_t k = 0; k < t.text.size(); ++k) {
    if (start) out.push_back(t.lines[k]);
    start = t.text[k] == '\n';
  }
  if (start) out.push_back(t.lines.empty() ? fallback : t.lines.back());
  return out;
}

std::optional<FoundShader> as_shader(const Traced& value, const std::string& path, const std::string& name_hint,
                                     const std::string& how, int line) {
  std::optional<Stage> stage = stage_by_content(value.text);
  bool by_name = false;
  if (!stage) {
    if (!has_main(without_comments(value.text))) return std::nullopt;
    stage = stage_by_name(name_hint);
    by_name = true;
    if (!stage) return std::nullopt;
  }
  FoundShader f;
  f.stage = *stage;
  f.by_name = by_name;
  f.how = how;
  f.line = line;
  LineMap m;
  m.file_lines = line_table(value, line);
  f.file = ShaderFile(path, value.text, m);
  return f;
}

std::size_t find_nocase(const std::string& t, std::string_view what, std::size_t from) {
  if (what.empty() || t.size() < what.size()) return std::string::npos;
  for (std::size_t i = from; i + what.size() <= t.size(); ++i) {
    std::size_t k = 0;
    while (k < what.size() && lower(t[i + k]) == what[k]) ++k;
    if (k == what.size()) return i;
  }
  return std::string::npos;
}

int line_at(const std::string& text, std::size_t pos) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(std::min(pos, text.size())), '\n'));
}

void scan_js(const std::string& text, std::size_t from, std::size_t to, const std::string& path, std::vector<FoundShader>& out) {
  const std::string part = text.substr(from, to - from);
  JsScanner js(part, line_at(text, from));
  for (const JsScanner::Expr& e : js.all())
    if (auto s = as_shader(e.value, path, e.name, e.how, e.line)) out.push_back(std::move(*s));
}

// The value of attribute `name` in a tag's text, lowercased ("" where absent)
std::string attribute(const std::string& tag, std::string_view name) {
  for (std::size_t at = find_nocase(tag, name, 0); at != std::string::npos; at = find_nocase(tag, name, at + 1)) {
    if (at > 0 && (ident_char(tag[at - 1]) || tag[at - 1] == '-')) continue;
    std::size_t i = at + name.size();
    while (i < tag.size() && space(tag[i])) ++i;
    if (i >= tag.size() || tag[i] != '=') continue;
    ++i;
    while (i < tag.size() && space(tag[i])) ++i;
    if (i >= tag.size()) return {};
    const char q = tag[i];
    std::size_t e = i;
    if (q == '"' || q == '\'') {
      e = tag.find(q, i + 1);
      return lowered(tag.substr(i + 1, (e == std::string::npos ? tag.size() : e) - i - 1));
    }
    while (e < tag.size() && !space(tag[e]) && tag[e] != '>') ++e;
    return lowered(tag.substr(i, e - i));
  }
  return {};
}

bool javascript_type(const std::string& type) {
  return type.empty() || type == "text/javascript" || type == "application/javascript" || type == "module" ||
         type == "text/babel" || type == "text/ecmascript" || type == "application/ecmascript" || type == "text/jsx";
}

}  // namespace detail

std::vector<FoundShader> shaders_in_page(const std::string& text, const std::string& path) {
  std::vector<FoundShader> out;
  if (!is_html(path)) {
    scan_js(text, 0, text.size(), path, out);
    return out;
  }
  // A page: each <script>: JavaScript is scanned for strings; any other type is a shader's text
  for (std::size_t open = find_nocase(text, "<script", 0); open != std::string::npos;
       open = find_nocase(text, "<script", open + 7)) {
    const std::size_t close = text.find('>', open);
    if (close == std::string::npos) break;
    const std::string tag = text.substr(open, close - open);
    const std::size_t body = close + 1;
    std::size_t end = find_nocase(text, "</script", body);
    if (end == std::string::npos) end = text.size();
    const std::string type = attribute(tag, "type");
    if (javascript_type(type)) {
      scan_js(text, body, end, path, out);
    } else {
      Traced t;
      int line = line_at(text, body);
      for (std::size_t k = body; k < end; ++k) {
        t.add(text[k], line);
        if (text[k] == '\n') ++line;
      }
      const std::string hint = type + " " + attribute(tag, "id");
      if (auto s = as_shader(t, path, hint, "a <script type=\"" + type + "\"> tag", line_at(text, body)))
        out.push_back(std::move(*s));
    }
    open = end;
  }
  return out;
}

Extracted extract_shaders(const std::string& text, const std::string& path) {
  const std::vector<FoundShader> found = shaders_in_page(text, path);
  const auto first = [&](Stage s) {
    return std::find_if(found.begin(), found.end(), [&](const FoundShader& f) { return f.stage == s; });
  };
  const auto v = first(Stage::vertex), f = first(Stage::fragment);
  if (v == found.end() && f == found.end())
    throw InputError(path, 0,
                     "no shaders in this file: no string, template literal or <script> tag in it holds a GLSL main() "
                     "that writes gl_Position (a vertex shader) or gl_FragColor / an out vec4 (a fragment shader)");
  if (v == found.end()) throw InputError(path, f->line, "a fragment shader but no vertex shader (none writes gl_Position)");
  if (f == found.end())
    throw InputError(path, v->line, "a vertex shader but no fragment shader (none writes gl_FragColor or an out vec4)");
  return {v->file, f->file};
}

}  // namespace shadecheck
