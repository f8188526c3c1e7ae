// Grading a whole page (runtime = "browser"): the page opened in headless Chromium, its first
// frame (or frame N) captured, and two verdicts kept apart: the program's scene against the
// assignment's case, quantity by quantity; the drawing against the reference of the scene the
// page asked for.
#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "feedback.h"
#include "shadecheck/page_scene.h"
#include "page_grade.h"
#include "shadecheck/errors.h"
#include "shadecheck/precision.h"
#include "shadecheck/report.h"
#include "shadecheck/runner.h"
#include "shadecheck/safety.h"
#include "shadecheck/webgl_backend.h"

namespace shadecheck {

namespace fs = std::filesystem;

namespace {

bool is_page(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".html" || ext == ".htm";
}

// The page of a submission: the file itself, the one named by the assignment, or its one page
// (lib/, hidden folders and node_modules passed over, no link followed)
fs::path find_page(const Assignment& a, const fs::path& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) {
    if (!is_page(path)) throw InputError(path.string(), 0, "not a web page (.html): the assignment grades whole pages");
    return path;
  }
  std::vector<fs::path> pages;
  fs::recursive_directory_iterator it(path, fs::directory_options::skip_permission_denied, ec), end;
  if (ec) throw InputError(path.string(), 0, "cannot read the folder: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
    if (it->is_directory(ec) && (name == "lib" || name == "node_modules" || (!name.empty() && name[0] == '.'))) {
      it.disable_recursion_pending();
      continue;
    }
    if (!it->is_symlink(ec) && it->is_regular_file(ec) && is_page(it->path()) && (a.page.empty() || name == a.page))
      pages.push_back(it->path());
  }
  std::sort(pages.begin(), pages.end());
  if (pages.empty())
    throw InputError(path.string(), 0,
                     a.page.empty() ? "no web page (.html) in the submission" : fmt::format("no page named {} in the submission", a.page));
  if (pages.size() > 1) {
    std::string names;
    for (const fs::path& p : pages) names += fmt::format("{}{}", names.empty() ? "" : ", ", fs::relative(p, path, ec).generic_string());
    throw InputError(path.string(), 0,
                     fmt::format("several pages ({}); the assignment names none of them (page = \"...\")", names));
  }
  return pages.front();
}

}  // namespace

void grade_page(const Assignment& a, const std::vector<CaseSpec>& cases, const std::string& path, const GradeOptions& opt,
                const std::string& sub_dir, SubmissionGrade& g, std::optional<Submission>& shown) {
  const auto not_graded = [&](const std::string& status, const std::string& why) {
    g.status = status;
    g.message = why;
    for (std::size_t k = 0; k < cases.size(); ++k) {
      CaseGrade c;
      c.name = cases[k].name;
      c.max_points = a.cases[k].points;
      c.verdict = status;
      c.reason = "not graded: " + why;
      c.summary = "not graded: the page did not draw its frame (why is said above, once)";
      g.cases.push_back(c);
    }
  };
  fs::path page;
  try {
    page = find_page(a, path);
  } catch (const InputError& e) {
    not_graded("input-error", e.what());
    return;
  }
  std::error_code ec;
  const fs::path root = fs::is_regular_file(path, ec) ? fs::path(path).parent_path() : fs::path(path);
  BrowserOptions bo;
  bo.chromium = opt.chromium;
  bo.gl = opt.browser_gl;
  bo.timeout_seconds = a.page_timeout_seconds;
  bo.frame = a.frame;
  if (!a.lib_dir.empty()) bo.lib_dirs.push_back(a.lib_dir);
  // The book's layout: ch08/LightedCube.html beside ../lib/
  const fs::path beside = fs::absolute(root, ec).parent_path() / "lib";
  if (fs::is_directory(beside, ec)) bo.lib_dirs.push_back(beside.string());
  const PageCapture cap = capture_page(page.string(), root.empty() ? "." : root.string(), bo);

  g.notes.push_back(fmt::format("the page {} was opened in {} ({}, {})", cap.page, cap.browser.empty() ? "Chromium" : cap.browser,
                                cap.context_type.empty() ? "no WebGL context" : cap.context_type,
                                cap.renderer.empty() ? "renderer unknown" : cap.renderer));
  for (const std::string& f : cap.forced) g.notes.push_back("the harness made the context with " + f);
  for (const std::string& b : cap.blocked) g.notes.push_back("the page asked for " + b + ": refused");
  for (const std::string& u : cap.unsupported) g.notes.push_back("the page calls gl." + u + ", which the harness does not judge");
  int said = 0;
  for (const ConsoleLine& l : cap.console) {
    if (l.level != "exception" && l.level != "error") continue;
    if (++said > 5) break;
    g.notes.push_back(fmt::format("the page's console: {}{}{}: {}", l.file, l.line > 0 ? fmt::format(":{}", l.line) : "",
                                  l.level == "exception" ? " (exception)" : "", l.text));
  }
  if (cap.status != PageStatus::drawn) {
    std::string why = cap.message;
    if (!cap.blocked.empty()) why += fmt::format(" (the page asked for {} file(s) it was not given: {})", cap.blocked.size(), cap.blocked.front());
    not_graded(page_status_name(cap.status), why);
    return;
  }
  const Profile* profile = builtin_profile(a.profile);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const CaseSpec& c0 = cases[k];
    CaseGrade cg;
    cg.name = c0.name;
    cg.max_points = a.cases[k].points;
    const PageScene ps = page_scene(cap, *profile, c0);
    if (!shown) {
      Submission sub;
      sub.name = g.name;
      sub.path = path;
      sub.vertex = ShaderFile(cap.page + " (vertex shader, as the page handed it to WebGL)", ps.vertex_source);
      sub.fragment = ShaderFile(cap.page + " (fragment shader, as the page handed it to WebGL)", ps.fragment_source);
      shown = sub;
    }
    for (const std::string& n : ps.notes)
      if (std::find(g.notes.begin(), g.notes.end(), n) == g.notes.end()) g.notes.push_back(n);
    cg.scene_findings = ps.findings;
    bool drawing_ok = false;
    Verdict verdict = Verdict::fail;
    if (!ps.not_judged.empty()) {
      cg.drawing = "not judged: " + ps.not_judged;
      cg.reason = cg.drawing;
    } else {
      CaseSpec pc = c0;
      pc.scene = ps.scene;
      pc.vertex = shown->vertex;
      pc.fragment = shown->fragment;
      pc.vertex.text = ps.vertex_source;
      pc.fragment.text = ps.fragment_source;
      const bool mediump = declared_precision(pc.fragment, true).mediump || declared_precision(pc.vertex, false).mediump;
      // GL ES asks for 4 sub-pixel bits at least (SUBPIXEL_BITS), SwiftShader has those: a vertex
      // may be snapped 1/32 pixel from where GL's arithmetic puts it, so an edge may pass a pixel
      // centre that much further either way, and attributes are interpolated from there. Through
      // ANGLE on Mesa's EGL, llvmpipe draws, as the reference assumes by itself
      const ref::RasterOptions ro =
          reference_options(pc, mediump, false, opt.browser_gl == "egl" ? 0.0 : kWebGlVertexSnapPx);
      const ref::Expected ex = ref::render(pc.scene, ro);
      const Tolerance& tol = pc.tolerance(Target::rgba8);
      const CompareResult cmp = compare(ex, cap.canvas, cap.covered, Target::rgba8, tol);
      if (cmp.full == 0) {
        // Nothing of the scene is in view (a wrong matrix can put it all behind the eye): there is
        // no drawing to judge
        cg.drawing = "not judged: the scene your page set up puts nothing on the canvas (every triangle is outside the view)";
        cg.reason = cg.drawing;
      } else {
        verdict = cmp.verdict;
        drawing_ok = verdict == Verdict::pass || verdict == Verdict::warn || verdict == Verdict::undefined_only;
        cg.reason = cmp.reason;
        describe_drawing(pc.scene, ex, cmp, cap.canvas, Target::rgba8, false, drawing_ok, cg);
        cg.drawing = drawing_ok ? student_pass(verdict) + " (the canvas against the reference of the scene your page set up)"
                                : "wrong: " + (cg.summary.empty() ? cg.reason : cg.summary);
        if (opt.images) {
          const std::string rel = c0.name + "/rgba8";
          try {
            cg.images = write_case_images(confined_path(sub_dir, rel), ex, cap.canvas, cmp, Target::rgba8, tol);
            for (std::string& f : cg.images) f = rel + "/" + f;
          } catch (const std::exception& e) {
            g.notes.push_back(std::string("the images could not be written: ") + e.what());
          }
        }
      }
    }
    const bool scene_ok = ps.findings.empty();
    cg.points = (scene_ok ? cg.max_points / 2.0 : 0.0) + (drawing_ok ? cg.max_points / 2.0 : 0.0);
    cg.verdict = scene_ok && drawing_ok ? verdict_name(verdict) : "fail";
    std::string summary;
    if (!scene_ok)
      summary = fmt::format("your program's scene differs from the assignment's: {}{}", ps.findings.front(),
                            ps.findings.size() > 1 ? fmt::format(" (and {} more, below)", ps.findings.size() - 1) : "");
    else
      summary = "your program's scene is the assignment's";
    summary += "; the drawing: " + cg.drawing;
    cg.summary = summary;
    g.cases.push_back(std::move(cg));
  }
}

}  // namespace shadecheck
