// `shadecheck grade` of whole WebGL pages in headless Chromium (runtime = "browser"): pages written
// here in the WebGL Programming Guide's conventions (tests/data/pages: ch08/ and their lib/ beside
// them), correct, with one JavaScript mistake each, and pages that go wrong in every way a page
// can, graded in one batch.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "test_util.h"

namespace {

using shadecheck::testing::read;
using shadecheck::testing::shadecheck;
using shadecheck::testing::TempDir;
namespace fs = std::filesystem;

const std::string kPages = std::string(SHADECHECK_SOURCE_DIR) + "/tests/data/pages";
const std::string kCh08 = std::string(SHADECHECK_SOURCE_DIR) + "/assignments/webgl-guide/ch08";

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// A student's folder: the page and its script, the script edited (`from` -> `to`, which must be
// there), beside a copy of the pages' lib/
fs::path student(const fs::path& batch, const std::string& name, const std::string& page, const std::string& from = "",
                 const std::string& to = "") {
  const fs::path dir = batch / name;
  fs::create_directories(dir);
  fs::copy_file(kPages + "/ch08/" + page + ".html", dir / (page + ".html"), fs::copy_options::overwrite_existing);
  std::string js = read(kPages + "/ch08/" + page + ".js");
  if (!from.empty()) {
    const std::size_t at = js.find(from);
    EXPECT_NE(at, std::string::npos) << "the edit's text is not in " << page << ".js: " << from;
    if (at != std::string::npos) js.replace(at, from.size(), to);
  }
  write(dir / (page + ".js"), js);
  if (!fs::exists(batch / "lib")) fs::copy(kPages + "/lib", batch / "lib");
  return dir;
}

nlohmann::json grade_of(const fs::path& out, const std::string& name) {
  return nlohmann::json::parse(read((out / name / "grade.json").string()));
}
std::string findings(const nlohmann::json& g) {
  std::string all;
  for (const auto& c : g["cases"])
    for (const auto& f : c["scene_findings"]) all += f.get<std::string>() + "\n";
  return all;
}

TEST(Pages, CorrectPagesGetFullMarksAndEachJavaScriptMistakeLosesTheScenesPointsNamingTheQuantity) {
  TempDir tmp;
  const fs::path batch = fs::path(tmp.str()) / "batch";
  student(batch, "cube_ok", "LightedCube");
  student(batch, "rotated_ok", "LightedTranslatedRotatedCube");
  student(batch, "not_normalised", "LightedCube", "  lightDirection.normalize();\n", "");
  student(batch, "mvp_order", "LightedCube",
          "  mvpMatrix.setPerspective(30, canvas.width / canvas.height, 1, 100);\n  mvpMatrix.lookAt(3, 3, 7, 0, 0, 0, 0, 1, 0);\n",
          "  mvpMatrix.setLookAt(3, 3, 7, 0, 0, 0, 0, 1, 0);\n  mvpMatrix.perspective(30, canvas.width / canvas.height, 1, 100);\n");
  student(batch, "no_depth_test", "LightedCube", "  gl.enable(gl.DEPTH_TEST);\n", "");
  student(batch, "normal_matrix", "LightedTranslatedRotatedCube",
          "  normalMatrix.setInverseOf(modelMatrix);\n  normalMatrix.transpose();\n", "  normalMatrix.set(modelMatrix);\n");
  const fs::path out = fs::path(tmp.str()) / "out";
  std::map<std::string, std::string> assignment = {
      {"cube_ok", "LightedCube"},          {"rotated_ok", "LightedTranslatedRotatedCube"},
      {"not_normalised", "LightedCube"},   {"mvp_order", "LightedCube"},
      {"no_depth_test", "LightedCube"},    {"normal_matrix", "LightedTranslatedRotatedCube"}};
  for (const auto& [name, page] : assignment) {
    const auto r = shadecheck("grade --assignment " + kCh08 + "/" + page + ".toml " + (batch / name).string() + " --out " +
                              (out / name).string() + " --no-images");
    ASSERT_EQ(r.rc, 0) << r.out;
  }
  for (const char* ok : {"cube_ok", "rotated_ok"}) {
    const nlohmann::json g = grade_of(out / ok, ok);
    EXPECT_EQ(g["score"], 10.0) << ok << ": " << g.dump(2);
    EXPECT_EQ(g["status"], "graded");
    EXPECT_EQ(findings(g), "") << ok;
  }
  // The second GL: ANGLE on Mesa's EGL (llvmpipe), named in the notes
  const auto egl = shadecheck("grade --assignment " + kCh08 + "/LightedCube.toml " + (batch / "cube_ok").string() + " --out " +
                              (out / "egl").string() + " --no-images --browser-gl egl");
  ASSERT_EQ(egl.rc, 0) << egl.out;
  const nlohmann::json on_egl = grade_of(out / "egl", "cube_ok");
  EXPECT_EQ(on_egl["score"], 10.0) << on_egl.dump(1);
  EXPECT_NE(on_egl["notes"][0].get<std::string>().find("llvmpipe"), std::string::npos) << on_egl["notes"][0];
  // Each mistake: the scene's half lost, the quantity named; the shaders are right, so the drawing
  // of what the page asked for is correct
  const std::map<std::string, std::vector<std::string>> named = {
      {"not_normalised", {"u_LightDirection", "not normalised", "(0.0995, 0.597, 0.796)"}},
      {"mvp_order", {"u_MvpMatrix", "view x projection", "projection x view x model"}},
      {"no_depth_test", {"gl.DEPTH_TEST"}},
      {"normal_matrix", {"u_NormalMatrix equals the model matrix", "inverse transpose"}}};
  for (const auto& [name, words] : named) {
    const nlohmann::json g = grade_of(out / name, name);
    EXPECT_LT(g["score"].get<double>(), 10.0) << name;
    const std::string f = findings(g);
    for (const std::string& w : words) EXPECT_NE(f.find(w), std::string::npos) << name << ": no '" << w << "' in:\n" << f;
    const std::string summary = g["cases"][0]["summary"];
    EXPECT_NE(summary.find("your program's scene differs"), std::string::npos) << summary;
  }
  EXPECT_EQ(grade_of(out / "not_normalised", "not_normalised")["score"], 5.0);
  EXPECT_NE(grade_of(out / "not_normalised", "not_normalised")["cases"][0]["drawing"].get<std::string>().find("correct"),
            std::string::npos);
  // The report says both verdicts, escaped
  const std::string html = read((out / "normal_matrix" / "normal_matrix" / "report.html").string());
  EXPECT_NE(html.find("Your program's scene, against the assignment's"), std::string::npos) << html.substr(0, 2000);
}

TEST(Pages, EveryWayAPageGoesWrongGetsItsOwnStatusAndTheBatchGoesOn) {
  TempDir tmp;
  const fs::path batch = fs::path(tmp.str()) / "batch";
  student(batch, "a_correct", "LightedCube");
  student(batch, "throws", "LightedCube", "  var n = initVertexBuffers(gl);\n", "  var n = initVertexBufers(gl);\n");
  student(batch, "no_webgl", "LightedCube", "  var gl = getWebGLContext(canvas);\n",
          "  var gl = null; canvas.getContext('2d').fillRect(0, 0, 10, 10);\n");
  student(batch, "nothing_drawn", "LightedCube", "  gl.drawElements(gl.TRIANGLES, n, gl.UNSIGNED_BYTE, 0);\n", "");
  student(batch, "loops", "LightedCube", "function main() {\n", "function main() {\n  for (;;) {}\n");
  student(batch, "network", "LightedCube", "function main() {\n",
          "function main() {\n  fetch('http://example.com/steal?x=1').catch(function () {});\n");
  // A page that tries to fool the capture: it calls anything on its window that looks like the
  // harness's with a report of its own and makes WebGL's queries lie, and hands over an
  // unnormalised light
  student(batch, "forger", "LightedCube", "function main() {\n",
          "function main() {\n"
          "  for (const k of Object.getOwnPropertyNames(window))\n"
          "    if (k.indexOf('shadecheck') >= 0) window[k](JSON.stringify({status: 'drawn', width: 1, height: 1}));\n"
          "  WebGLRenderingContext.prototype.getUniform = function () { return new Float32Array([0.0995, 0.597, 0.796]); };\n");
  {
    const fs::path js = batch / "forger" / "LightedCube.js";
    std::string text = read(js.string());
    text.replace(text.find("  lightDirection.normalize();\n"), std::string("  lightDirection.normalize();\n").size(), "");
    write(js, text);
  }
  // a script tag for a file the submission does not have, and one off the machine
  const fs::path page = batch / "network" / "LightedCube.html";
  std::string html = read(page.string());
  html.replace(html.find("<script src=\"../lib/glkit.js\">"), 0,
               "<script src=\"https://cdn.example.com/three.min.js\"></script>\n    <script src=\"../../secrets/answers.js\"></script>\n    ");
  write(page, html);
  write(fs::path(tmp.str()) / "secrets" / "answers.js", "var leaked = true;\n");  // beside the batch, not in it
  const fs::path assignment = fs::path(tmp.str()) / "a.toml";
  write(assignment, "[assignment]\nruntime = \"browser\"\npage_timeout = 6\ncases_dir = \"" + std::string(SHADECHECK_SOURCE_DIR) +
                        "/cases\"\n[[case]]\nname = \"seed.lighted_cube\"\npoints = 4\n");
  const fs::path out = fs::path(tmp.str()) / "out";
  const auto r = shadecheck("grade --assignment " + assignment.string() + " " + batch.string() + " --out " + out.string());
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::map<std::string, std::string> status = {{"a_correct", "graded"},   {"throws", "js-exception"},
                                                     {"no_webgl", "no-webgl"},  {"nothing_drawn", "nothing-drawn"},
                                                     {"loops", "timeout"},      {"network", "graded"},
                                                     {"forger", "graded"}};
  for (const auto& [name, want] : status) {
    const nlohmann::json g = grade_of(out, name);
    EXPECT_EQ(g["status"], want) << name << ": " << g["message"];
  }
  EXPECT_EQ(grade_of(out, "a_correct")["score"], 4.0);
  EXPECT_EQ(grade_of(out, "network")["score"], 4.0) << "the page draws what it should without what it was refused";
  // The forger's report never counted, and GL's own values were read: its light is not normalised
  const nlohmann::json forger = grade_of(out, "forger");
  EXPECT_EQ(forger["score"], 2.0) << forger.dump(1);
  EXPECT_NE(findings(forger).find("u_LightDirection is (0.5, 3, 4): not normalised"), std::string::npos) << findings(forger);
  // The exception with its file and line
  const std::string thrown = grade_of(out, "throws")["message"];
  EXPECT_NE(thrown.find("LightedCube.js:30"), std::string::npos) << thrown;
  EXPECT_NE(thrown.find("initVertexBufers"), std::string::npos) << thrown;
  // Nothing left the folder served: every request outside it refused and named
  std::string notes;
  const nlohmann::json network = grade_of(out, "network");
  for (const auto& n : network["notes"]) notes += n.get<std::string>() + "\n";
  EXPECT_NE(notes.find("https://cdn.example.com/three.min.js"), std::string::npos) << notes;
  EXPECT_NE(notes.find("http://example.com/steal?x=1"), std::string::npos) << notes;
  EXPECT_NE(notes.find("secrets/answers.js"), std::string::npos) << notes;
  // The gradebook has every one, and no browser was left running
  const std::string csv = read((out / "gradebook.csv").string());
  for (const auto& [name, want] : status) EXPECT_NE(csv.find(name + ","), std::string::npos) << csv;
  EXPECT_NE(r.out.find("0 child process(es) left"), std::string::npos) << r.out;
}

TEST(Pages, WithoutABrowserGradingStopsWithExitCode2AndThePackagesName) {
  TempDir tmp;
  const fs::path dir = student(fs::path(tmp.str()), "s", "LightedCube");
  const auto r = shadecheck("grade --assignment " + kCh08 + "/LightedCube.toml " + dir.string() + " --out " +
                            (fs::path(tmp.str()) / "out").string() + " --chromium /nonexistent/chromium");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("chromium-headless-shell"), std::string::npos) << r.out;
  const auto path = shadecheck("grade --assignment " + kCh08 + "/LightedCube.toml " + dir.string() + " --out " +
                               (fs::path(tmp.str()) / "out2").string(),
                               "PATH=/nonexistent");
  EXPECT_EQ(path.rc, 2) << path.out;
  EXPECT_NE(path.out.find("apt-get install chromium-headless-shell"), std::string::npos) << path.out;
}

}  // namespace
