#include "shadecheck/submission.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cerrno>
#include <cstring>
#include <string_view>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "shadecheck/errors.h"

namespace shadecheck {

namespace fs = std::filesystem;

namespace {

// Reads a submission's file without following a symbolic link (a link in an unpacked archive
// could name any file of the grader's machine), and at most kMaxSubmissionFileBytes of it.
std::string read_text(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ELOOP) throw InputError(path, 0, "a symbolic link: submission files are read without following links");
    throw InputError(path, 0, std::string("cannot read the file: ") + std::strerror(errno));
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    throw InputError(path, 0, "not a regular file");
  }
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxSubmissionFileBytes) {
    close(fd);
    throw InputError(path, 0, fmt::format("a file of {} bytes: at most {} are read", st.st_size, kMaxSubmissionFileBytes));
  }
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = read(fd, text.data() + got, text.size() - got);
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  close(fd);
  text.resize(got);
  return text;
}

bool is_link(const fs::path& p) {
  std::error_code ec;
  return fs::is_symlink(fs::symlink_status(p, ec));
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

bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '$'; }

// `NAME = 'a' + 'b' // comment \n + "c";` or `NAME = `...`;` for any of `names`: the
// concatenated text of the first such assignment. Plain scanning, no regular expression: no
// input can make it recurse.
bool js_assignment(const std::string& t, std::initializer_list<const char*> names, std::string& out, std::size_t& at) {
  for (std::size_t pos = 0; pos < t.size(); ++pos) {
    if (!ident_char(t[pos]) || (pos > 0 && ident_char(t[pos - 1]))) continue;
    std::size_t e = pos;
    while (e < t.size() && ident_char(t[e])) ++e;
    const std::string_view word(t.data() + pos, e - pos);
    const bool wanted = std::any_of(names.begin(), names.end(), [&](const char* n) { return word == n; });
    if (!wanted) {
      pos = e - 1;
      continue;
    }
    std::size_t i = e;
    while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
    if (i >= t.size() || t[i] != '=' || (i + 1 < t.size() && t[i + 1] == '=')) {
      pos = e - 1;
      continue;
    }
    ++i;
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
    pos = e - 1;
  }
  return false;
}

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

std::size_t find_nocase(const std::string& t, std::string_view what, std::size_t from) {
  if (what.empty() || t.size() < what.size()) return std::string::npos;
  for (std::size_t i = from; i + what.size() <= t.size(); ++i) {
    std::size_t k = 0;
    while (k < what.size() && lower(t[i + k]) == what[k]) ++k;
    if (k == what.size()) return i;
  }
  return std::string::npos;
}

// <script type="x-shader/x-vertex"> ... </script> (any case, any quotes, other attributes
// around it), by plain scanning.
bool script_tag(const std::string& t, const char* type, std::string& out, std::size_t& at) {
  const std::string want = std::string("x-shader/") + type;
  for (std::size_t open = find_nocase(t, "<script", 0); open != std::string::npos; open = find_nocase(t, "<script", open + 7)) {
    const std::size_t close = t.find('>', open);
    if (close == std::string::npos) return false;
    const std::string tag = t.substr(open, close - open);
    const std::size_t ty = find_nocase(tag, "type", 0);
    if (ty == std::string::npos || find_nocase(tag, want, ty) == std::string::npos) continue;
    at = close + 1;
    const std::size_t end = find_nocase(t, "</script", at);
    if (end == std::string::npos) return false;
    out = t.substr(at, end - at);
    return true;
  }
  return false;
}

}  // namespace

Extracted extract_shaders(const std::string& text, const std::string& path) {
  static const auto vs_names = {"VSHADER_SOURCE", "VSHADER", "vertexShaderSource", "vsSource", "VERTEX_SHADER_SOURCE"};
  static const auto fs_names = {"FSHADER_SOURCE", "FSHADER", "fragmentShaderSource", "fsSource", "FRAGMENT_SHADER_SOURCE"};
  Extracted e;
  std::string vs, fsrc;
  std::size_t vat = 0, fat = 0;
  const bool v = js_assignment(text, vs_names, vs, vat) || script_tag(text, "x-vertex", vs, vat);
  const bool f = js_assignment(text, fs_names, fsrc, fat) || script_tag(text, "x-fragment", fsrc, fat);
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
  if (is_link(path)) throw InputError(path, 0, "a symbolic link: submissions are read without following links");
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
  std::string links;
  fs::directory_iterator it(path, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    const std::string ext = p.extension().string();
    const bool wanted = ext == ".vert" || ext == ".vs" || ext == ".frag" || ext == ".fs" || ext == ".js" || ext == ".html" ||
                        ext == ".htm";
    if (!wanted) continue;
    if (is_link(p)) {  // named in the message, never followed
      links += (links.empty() ? "" : ", ") + p.filename().string();
      continue;
    }
    if (ext == ".vert" || ext == ".vs") vert.push_back(p);
    if (ext == ".frag" || ext == ".fs") frag.push_back(p);
    if (ext == ".js" || ext == ".html" || ext == ".htm") pages.push_back(p);
  }
  if (ec) throw InputError(path, 0, "cannot read the folder: " + ec.message());
  const std::string link_note = links.empty() ? "" : " (symbolic links are not followed: " + links + ")";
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
  std::string why = "no .vert/.frag pair and no .js or .html file" + link_note;
  for (const fs::path& p : pages) {
    try {
      const Extracted e = extract_shaders(read_text(p.string()), p.string());
      s.vertex = e.vertex;
      s.fragment = e.fragment;
      return s;
    } catch (const InputError& err) {
      why = err.what() + link_note;
    }
  }
  throw InputError(path, 0, "no shaders found: " + why);
}

std::vector<std::string> list_submissions(const std::string& given) {
  std::error_code ec;
  if (!fs::exists(given, ec)) throw InputError(given, 0, "no such submission file or folder");
  // The path the grader names may be a link; links inside it are never followed
  const std::string path = is_link(given) ? fs::canonical(given, ec).string() : given;
  if (ec) throw InputError(given, 0, "cannot resolve the link: " + ec.message());
  if (fs::is_regular_file(path, ec)) return {path};
  std::vector<std::string> out;
  bool shaders_here = false;
  fs::directory_iterator it(path, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    const std::string ext = p.extension().string();
    if (ext == ".vert" || ext == ".frag" || ext == ".vs" || ext == ".fs") shaders_here = true;
    // A link is listed, so that it gets a status of its own (never followed, never skipped)
    std::error_code te;
    if (is_link(p) || fs::is_directory(p, te) || ext == ".js" || ext == ".html" || ext == ".htm") out.push_back(p.string());
  }
  if (ec) throw InputError(given, 0, "cannot read the folder: " + ec.message());
  // A folder that is itself one submission (shader files directly inside)
  if (shaders_here) return {path};
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace shadecheck
