#include "shadecheck/submission.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "shadecheck/errors.h"

namespace shadecheck {

namespace fs = std::filesystem;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot read the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int line_at(const std::string& text, std::size_t pos) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

// The JavaScript string literal starting at text[i] (a quote), unescaped; i moves past it.
bool js_string(const std::string& t, std::size_t& i, std::string& out) {
  const char q = t[i];
  ++i;
  while (i < t.size() && t[i] != q) {
    char c = t[i];
    if (c == '\\' && i + 1 < t.size()) {
      const char e = t[++i];
      c = e == 'n' ? '\n' : e == 't' ? '\t' : e == 'r' ? '\r' : e;
      if (e == '\n') c = '\0';  // line continuation
    } else if (c == '\n' && q != '`') {
      return false;  // unterminated
    }
    if (c != '\0') out += c;
    ++i;
  }
  if (i >= t.size()) return false;
  ++i;
  return true;
}

void skip_space_and_comments(const std::string& t, std::size_t& i) {
  for (;;) {
    while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
    if (t.compare(i, 2, "//") == 0) {
      i = t.find('\n', i);
      if (i == std::string::npos) i = t.size();
    } else if (t.compare(i, 2, "/*") == 0) {
      i = t.find("*/", i);
      i = i == std::string::npos ? t.size() : i + 2;
    } else {
      return;
    }
  }
}

// `NAME = 'a' + 'b' // comment \n + "c";` or `NAME = `...`;` : the concatenated text.
bool js_assignment(const std::string& t, const std::regex& name, std::string& out, std::size_t& at) {
  std::smatch m;
  auto begin = t.cbegin();
  while (std::regex_search(begin, t.cend(), m, name)) {
    std::size_t i = static_cast<std::size_t>(m.position(0) + (begin - t.cbegin()) + m.length(0));
    skip_space_and_comments(t, i);
    std::string acc;
    bool any = false;
    while (i < t.size() && (t[i] == '\'' || t[i] == '"' || t[i] == '`')) {
      if (!any) at = i;
      if (!js_string(t, i, acc)) break;
      any = true;
      skip_space_and_comments(t, i);
      if (i < t.size() && t[i] == '+') {
        ++i;
        skip_space_and_comments(t, i);
        continue;
      }
      break;
    }
    if (any) {
      out = acc;
      return true;
    }
    begin = t.cbegin() + static_cast<std::ptrdiff_t>(i);
  }
  return false;
}

bool script_tag(const std::string& t, const char* type, std::string& out, std::size_t& at) {
  const std::regex open(std::string(R"(<script[^>]*type\s*=\s*["']x-shader/)") + type + R"(["'][^>]*>)",
                        std::regex::icase);
  std::smatch m;
  if (!std::regex_search(t, m, open)) return false;
  at = static_cast<std::size_t>(m.position(0) + m.length(0));
  const std::size_t end = t.find("</script>", at);
  if (end == std::string::npos) return false;
  out = t.substr(at, end - at);
  return true;
}

}  // namespace

Extracted extract_shaders(const std::string& text, const std::string& path) {
  static const std::regex vs_name(R"(\b(VSHADER_SOURCE|VSHADER|vertexShaderSource|vsSource|VERTEX_SHADER_SOURCE)\s*=)");
  static const std::regex fs_name(R"(\b(FSHADER_SOURCE|FSHADER|fragmentShaderSource|fsSource|FRAGMENT_SHADER_SOURCE)\s*=)");
  Extracted e;
  std::string vs, fsrc;
  std::size_t vat = 0, fat = 0;
  const bool v = js_assignment(text, vs_name, vs, vat) || script_tag(text, "x-vertex", vs, vat);
  const bool f = js_assignment(text, fs_name, fsrc, fat) || script_tag(text, "x-fragment", fsrc, fat);
  if (!v && !f)
    throw InputError(path, 0,
                     "no shaders in this file: expected VSHADER_SOURCE / FSHADER_SOURCE strings or "
                     "<script type=\"x-shader/x-vertex\"> and x-fragment tags");
  if (!v) throw InputError(path, 0, "a fragment shader but no vertex shader (VSHADER_SOURCE or x-shader/x-vertex)");
  if (!f) throw InputError(path, 0, "a vertex shader but no fragment shader (FSHADER_SOURCE or x-shader/x-fragment)");
  // Driver line 1 is the file's line where the shader starts
  const auto map = [&](std::size_t at) {
    LineMap m;
    m.inserted_after = 0;
    m.inserted = -(line_at(text, at) - 1);
    return m;
  };
  e.vertex = ShaderFile(path, vs, map(vat));
  e.fragment = ShaderFile(path, fsrc, map(fat));
  return e;
}

Submission load_submission(const std::string& path) {
  Submission s;
  s.path = path;
  s.name = fs::path(path).filename().string();
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) {
    const std::string ext = fs::path(path).extension().string();
    if (ext != ".js" && ext != ".html" && ext != ".htm")
      throw InputError(path, 0, "a submission file must be .js or .html (or give a folder with .vert and .frag)");
    s.name = fs::path(path).stem().string();
    const Extracted e = extract_shaders(read_text(path), path);
    s.vertex = e.vertex;
    s.fragment = e.fragment;
    return s;
  }
  if (!fs::is_directory(path, ec)) throw InputError(path, 0, "no such submission file or folder");
  std::vector<fs::path> vert, frag, pages;
  for (const auto& entry : fs::directory_iterator(path)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".vert" || ext == ".vs") vert.push_back(entry.path());
    if (ext == ".frag" || ext == ".fs") frag.push_back(entry.path());
    if (ext == ".js" || ext == ".html" || ext == ".htm") pages.push_back(entry.path());
  }
  std::sort(vert.begin(), vert.end());
  std::sort(frag.begin(), frag.end());
  std::sort(pages.begin(), pages.end());
  if (vert.size() == 1 && frag.size() == 1) {
    s.vertex = ShaderFile(vert[0].string(), read_text(vert[0].string()));
    s.fragment = ShaderFile(frag[0].string(), read_text(frag[0].string()));
    return s;
  }
  if (vert.size() > 1 || frag.size() > 1)
    throw InputError(path, 0, "more than one .vert or .frag file: which pair is the submission?");
  // A page or script: the first one that has shaders in it
  std::string why = "no .vert/.frag pair and no .js or .html file";
  for (const fs::path& p : pages) {
    try {
      const Extracted e = extract_shaders(read_text(p.string()), p.string());
      s.vertex = e.vertex;
      s.fragment = e.fragment;
      return s;
    } catch (const InputError& err) {
      why = err.what();
    }
  }
  throw InputError(path, 0, "no shaders found: " + why);
}

std::vector<std::string> list_submissions(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, 0, "no such submission file or folder");
  if (fs::is_regular_file(path, ec)) return {path};
  // A folder that is itself one submission (shader files directly inside)
  for (const auto& entry : fs::directory_iterator(path)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".vert" || ext == ".frag" || ext == ".vs" || ext == ".fs") return {path};
  }
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(path)) {
    const std::string ext = entry.path().extension().string();
    if (entry.is_directory() || ext == ".js" || ext == ".html" || ext == ".htm") out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace shadecheck
