// The HTML reports as a person sees them: a grading report and a run report opened in headless
// Chromium (the browser layer, offline, every request answered from the report's folder), failing
// on a console error, an image link to nothing, or student text that ran as markup.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_util.h"
#include "shadecheck/browser.h"
#include "test_util.h"

namespace {

using shadecheck::testing::read;
using shadecheck::testing::shadecheck;
using shadecheck::testing::TempDir;
namespace fs = std::filesystem;

// What is wrong with a page as a browser shows it: console errors and exceptions, requests for
// files that are not there (a broken image), each on a line; empty where nothing is
std::string problems(const fs::path& page, const fs::path& root) {
  shadecheck::BrowserOptions o;
  o.settle_ms = 300;  // a report draws no WebGL: its capture ends, as no-webgl, this long after load
  o.timeout_seconds = 30;
  const shadecheck::PageCapture cap = shadecheck::capture_page(page.string(), root.string(), o);
  std::string out;
  if (cap.status != shadecheck::PageStatus::no_webgl) out += std::string("status ") + page_status_name(cap.status) + ": " + cap.message + "\n";
  for (const auto& l : cap.console)
    if (l.level == "error" || l.level == "exception" || l.level == "warning") out += l.level + " " + l.file + ": " + l.text + "\n";
  for (const std::string& b : cap.blocked) out += "missing " + b + "\n";
  return out;
}

TEST(ReportsInBrowser, TheCheckSeesABrokenImageAConsoleErrorAndMarkupThatRan) {
  TempDir tmp;
  const std::string page = tmp.write("bad/report.html",
                                     "<!doctype html><meta charset=utf-8><img src=\"case/expected.png\" alt=x>"
                                     "<script>console.error('a script error')</script><pre>// </pre><b onmouseover=x>");
  const std::string p = problems(page, fs::path(page).parent_path());
  EXPECT_NE(p.find("missing case/expected.png"), std::string::npos) << p;
  EXPECT_NE(p.find("a script error"), std::string::npos) << p;
}

TEST(ReportsInBrowser, AGradingReportAndARunReportShowWithoutErrorsBrokenLinksOrStudentMarkup) {
  TempDir tmp;
  const fs::path batch = fs::path(tmp.str()) / "batch";
  // Two students: one correct, one wrong, each shader carrying text that would run as markup if
  // a report did not escape it
  const std::string src = std::string(SHADECHECK_SOURCE_DIR) + "/tests/data/grading/submissions/";
  const std::string hostile = "// </pre><script>console.error('student text ran as markup')</script><img src=nowhere.png>\n";
  for (const char* s : {"good_reference", "wrong_light_negated"}) {
    fs::create_directories(batch / s);
    for (const char* f : {"shader.vert", "shader.frag"}) {
      const std::string text = read(src + s + "/" + f);
      std::ofstream(batch / s / f) << hostile << text;
    }
  }
  const fs::path grades = fs::path(tmp.str()) / "grades";
  const auto g = shadecheck("grade --assignment " + std::string(SHADECHECK_SOURCE_DIR) + "/tests/data/grading/assignment.toml " +
                            batch.string() + " --out " + grades.string());
  ASSERT_EQ(g.rc, 0) << g.out;
  for (const char* s : {"good_reference", "wrong_light_negated"}) {
    const fs::path report = grades / s / "report.html";
    ASSERT_TRUE(fs::exists(report)) << report;
    EXPECT_NE(read(report.string()).find("&lt;/pre&gt;&lt;script&gt;"), std::string::npos) << "the student's text is shown, escaped";
    EXPECT_EQ(problems(report, grades / s), "") << report;
  }
  // A run with a failing mutant: its report links the images of the runs that did not pass
  const fs::path run = fs::path(tmp.str()) / "run";
  const auto r = shadecheck("run " + std::string(SHADECHECK_SOURCE_DIR) + "/cases/seed " + std::string(SHADECHECK_SOURCE_DIR) +
                            "/cases/mutants/unclamped_ndotl.toml --out " + run.string());
  ASSERT_TRUE(fs::exists(run / "report.html")) << r.out;
  EXPECT_EQ(problems(run / "report.html", run), "");
}

}  // namespace
