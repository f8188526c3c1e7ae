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

namespace fs = std::filesystem;
using namespace detail;  // the scanning of texts (scan.h)

namespace {

// Reads a submission's file without following a symbolic link (a link in an unpacked archive
// could name any file of the grader's machine), and at most kMaxSubmissionFileBytes of it.
std::string read_text(const std::string& path, const std::string& shown) {
  const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ELOOP) throw InputError(shown, 0, "a symbolic link: submission files are read without following links");
    throw InputError(shown, 0, std::string("cannot read the file: ") + std::strerror(errno));
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    throw InputError(shown, 0, "not a regular file");
  }
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxSubmissionFileBytes) {
    close(fd);
    throw InputError(shown, 0, fmt::format("a file of {} bytes: at most {} are read", st.st_size, kMaxSubmissionFileBytes));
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

}  // namespace

namespace {

constexpr int kMaxDepth = 8;
constexpr std::size_t kMaxEntries = 5000;

struct Seen {
  std::vector<std::string> links, skipped, other;
  std::size_t entries = 0;
};

// Every file of a submission folder, depth-first in name order, without following links
void walk(const fs::path& root, const fs::path& dir, int depth, std::vector<fs::path>& files, Seen& seen) {
  std::vector<fs::path> entries;
  std::error_code ec;
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end && seen.entries < kMaxEntries; it.increment(ec), ++seen.entries) entries.push_back(it->path());
  std::sort(entries.begin(), entries.end());
  for (const fs::path& p : entries) {
    const std::string rel = p.lexically_relative(root).string();
    const std::string name = p.filename().string();
    if (is_link(p)) {
      if (is_page(name) || is_shader_file(name)) seen.links.push_back(rel);
      continue;
    }
    std::error_code te;
    if (fs::is_directory(p, te)) {
      if (name.empty() || name[0] == '.' || name == "node_modules" || name == "__MACOSX" || depth >= kMaxDepth) {
        seen.skipped.push_back(rel + "/");
        continue;
      }
      walk(root, p, depth + 1, files, seen);
    } else if (fs::is_regular_file(p, te)) {
      if (is_page(name) || is_shader_file(name)) files.push_back(p);
      else if (seen.other.size() < 6) seen.other.push_back(rel);
    }
  }
}

const char* stage_name(Stage s) { return s == Stage::vertex ? "vertex" : "fragment"; }

}  // namespace

Submission load_submission(const std::string& path) {
  Submission s;
  s.path = path;
  const fs::path given(path);
  s.name = given.filename().string();
  std::error_code ec;
  if (is_link(given)) throw InputError(path, 0, "a symbolic link: submissions are read without following links");
  std::vector<fs::path> files;
  Seen seen;
  fs::path root;
  if (fs::is_regular_file(given, ec)) {
    if (!is_page(s.name) && !is_shader_file(s.name))
      throw InputError(path, 0,
                       "a submission file is a page or script (.js .mjs .ts .tsx .jsx .html) or a folder holding "
                       "shader files (.vert .frag .glsl .vs .fs .vsh .fsh ...)");
    s.name = given.stem().string();
    root = given.parent_path();
    files.push_back(given);
  } else if (fs::is_directory(given, ec)) {
    root = given;
    walk(root, given, 0, files, seen);
  } else {
    throw InputError(path, 0, "no such submission file or folder");
  }
  // Every shader in every file, each with its path relative to the submission
  std::vector<FoundShader> found;
  std::vector<std::string> looked;
  std::string unreadable;
  for (const fs::path& f : files) {
    const std::string rel = root.empty() ? f.string() : f.lexically_relative(root).string();
    std::string text;
    try {
      text = read_text(f.string(), rel);
    } catch (const InputError& e) {
      unreadable += std::string(unreadable.empty() ? "" : "; ") + e.what();
      continue;
    }
    const std::size_t before = found.size();
    if (is_page(rel)) {
      for (FoundShader& x : shaders_in_page(text, rel)) found.push_back(std::move(x));
    } else {
      Traced t;
      int line = 1;
      for (char c : text) {
        t.add(c, line);
        if (c == '\n') ++line;
      }
      std::optional<FoundShader> x = as_shader(t, rel, fs::path(rel).filename().string(), "a shader file", 1);
      // A shader file the content does not tell but the name does (no main() is no shader)
      if (x) found.push_back(std::move(*x));
    }
    std::string what = rel;
    if (found.size() == before)
      what += !is_page(rel) && has_main(without_comments(text))
                  ? " (a main() that writes neither gl_Position nor a fragment output, under a name that does not "
                    "say the stage)"
                  : " (no shader in it)";
    for (std::size_t k = before; k < found.size(); ++k)
      what += fmt::format("{} {} shader at line {}", k == before ? ":" : ",", stage_name(found[k].stage), found[k].line);
    looked.push_back(what);
  }
  // The pair: from one file where a file holds both, else the first of each stage
  const auto count = [&](Stage st) {
    return std::count_if(found.begin(), found.end(), [&](const FoundShader& f) { return f.stage == st; });
  };
  const FoundShader* v = nullptr;
  const FoundShader* f = nullptr;
  for (const FoundShader& a : found) {
    if (a.stage != Stage::vertex) continue;
    const auto b = std::find_if(found.begin(), found.end(),
                                [&](const FoundShader& x) { return x.stage == Stage::fragment && x.file.path == a.file.path; });
    if (b != found.end()) {
      v = &a;
      f = &*b;
      break;
    }
  }
  if (!v)
    for (const FoundShader& a : found) {
      if (!v && a.stage == Stage::vertex) v = &a;
      if (!f && a.stage == Stage::fragment) f = &a;
    }
  if (!v || !f) {
    std::string why;
    if (found.empty()) why = "no shaders found";
    else why = !v ? "a fragment shader but no vertex shader (none writes gl_Position)"
                  : "a vertex shader but no fragment shader (none writes gl_FragColor or an out vec4)";
    std::string detail;
    if (!looked.empty()) {
      detail += "; looked at ";
      for (std::size_t k = 0; k < looked.size(); ++k) detail += (k ? ", " : "") + looked[k];
    } else {
      detail += "; no shader, page or script file in it";
    }
    if (!seen.other.empty()) {
      detail += " (other files: ";
      for (std::size_t k = 0; k < seen.other.size(); ++k) detail += (k ? ", " : "") + seen.other[k];
      detail += ")";
    }
    if (!seen.links.empty()) {
      detail += "; symbolic links are not followed: ";
      for (std::size_t k = 0; k < seen.links.size(); ++k) detail += (k ? ", " : "") + seen.links[k];
    }
    if (!unreadable.empty()) detail += "; " + unreadable;
    throw InputError(given.filename().string(), 0, why + detail);  // the student's name for it, not the grader's path
  }
  s.vertex = v->file;
  s.fragment = f->file;
  const auto describe = [](const FoundShader& x) { return fmt::format("{}:{} ({})", x.file.path, x.line, x.how); };
  if (count(Stage::vertex) > 1 || count(Stage::fragment) > 1) {
    std::string others;
    for (const FoundShader& x : found)
      if (&x != v && &x != f) others += (others.empty() ? "" : ", ") + std::string(stage_name(x.stage)) + " " + describe(x);
    s.notes.push_back("graded the vertex shader of " + describe(*v) + " and the fragment shader of " + describe(*f) +
                      "; also found: " + others);
  }
  for (const FoundShader* x : {v, f})
    if (x->by_name)
      s.notes.push_back(fmt::format("{}: the {} stage was told by the name, as the text writes neither gl_Position nor a "
                                    "fragment output",
                                    describe(*x), stage_name(x->stage)));
  if (!seen.links.empty()) {
    std::string l;
    for (const std::string& x : seen.links) l += (l.empty() ? "" : ", ") + x;
    s.notes.push_back("symbolic links are not followed: " + l);
  }
  return s;
}

std::vector<std::string> list_submissions(const std::string& given, bool one) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(given, ec))) throw InputError(given, 0, "no such submission file or folder");
  // The path the grader names may be a link; links inside it are never followed
  const std::string path = is_link(given) ? fs::canonical(given, ec).string() : given;
  if (ec) throw InputError(given, 0, "cannot resolve the link: " + ec.message());
  if (fs::is_regular_file(path, ec) || one) return {path};
  std::vector<std::string> out;
  bool files_here = false;
  fs::directory_iterator it(path, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    const std::string name = p.filename().string();
    if ((is_page(name) || is_shader_file(name)) && !is_link(p)) files_here = true;
    if (name.empty() || name[0] == '.' || name == "__MACOSX") continue;
    // A link is listed, so that it gets a status of its own (never followed, never skipped)
    std::error_code te;
    if (is_link(p) || fs::is_directory(p, te)) out.push_back(p.string());
  }
  if (ec) throw InputError(given, 0, "cannot read the folder: " + ec.message());
  // A folder with shader or page files directly inside is one submission. A folder of folders is
  // a batch where at least two of its folders hold a vertex and fragment shader each (a student's
  // src/ beside the book's lib/ is one submission, not two)
  if (files_here || out.empty()) return {path};
  std::size_t with_pair = 0;
  for (const std::string& p : out) {
    if (is_link(p)) continue;
    try {
      load_submission(p);
      ++with_pair;
    } catch (const InputError&) {
    }
    if (with_pair >= 2) break;
  }
  if (with_pair < 2) return {path};
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace shadecheck
