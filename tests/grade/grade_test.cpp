// `shadecheck grade` on a folder of submissions in the webgl-guide convention: correct ones in
// several styles (.vert/.frag, .js concatenations, a template literal, an HTML page), wrong ones
// with one typical mistake each, and broken ones.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <tuple>
#include <sstream>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "cli_util.h"
#include "test_util.h"

namespace {

using shadecheck::testing::Outcome;
using shadecheck::testing::read;
using shadecheck::testing::shadecheck;
using shadecheck::testing::TempDir;
namespace fs = std::filesystem;

const std::string kData = std::string(SHADECHECK_SOURCE_DIR) + "/tests/data/grading";

// submission -> (score, status) from the gradebook
std::map<std::string, std::pair<double, std::string>> gradebook(const std::string& path) {
  std::map<std::string, std::pair<double, std::string>> out;
  std::istringstream in(read(path));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    out[f[0]] = {std::stod(f[1]), f[3]};
  }
  return out;
}

TEST(Grade, TheBatchGetsFullMarksWhereCorrectAndLosesPointsWhereWrong) {
  TempDir dir;
  const std::string out = dir.str() + "/grades";
  const Outcome r = shadecheck("grade --assignment '" + kData + "/assignment.toml' '" + kData + "/submissions' --out '" + out + "'");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("Graded 24 submission(s) in "), std::string::npos) << r.out;
  const auto book = gradebook(out + "/gradebook.csv");
  ASSERT_EQ(book.size(), 24u);
  for (const auto& [name, entry] : book) {
    if (name.rfind("good_", 0) == 0) {
      EXPECT_EQ(entry.first, 14.0) << name;
    }
    if (name.rfind("wrong_", 0) == 0) {
      EXPECT_LT(entry.first, 14.0) << name;
      EXPECT_EQ(entry.second, "graded") << name;
    }
    if (name.rfind("broken_", 0) == 0) {
      EXPECT_EQ(entry.first, 0.0) << name;
    }
  }
  EXPECT_EQ(book.at("broken_no_shaders").second, "no-shaders");
  // The one that loops: every case killed at the timeout, and the batch went on
  EXPECT_NE(r.out.find("timeout        sphere.backlit_point"), std::string::npos) << r.out;
  // Each broken one with its own clear status and message
  EXPECT_NE(r.out.find("compile-error  sphere.phong_point_per_fragment"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shader.frag:18: fragment shader does not compile"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("uniform 'u_LigthPosition' is not part of profile webgl-guide (nearest known names: u_LightPosition"),
            std::string::npos) << r.out;
  // The view vector reversed: the fit says the highlight is gone
  EXPECT_NE(r.out.find("specular 0% of what the model gives"), std::string::npos) << r.out;
  // Where the catalogue knows the mistake, the report names it
  const std::pair<const char*, const char*> named[] = {
      {"wrong_unclamped", "n.l is not clamped at 0"},
      {"wrong_blinn_for_phong", "Phong and Blinn are swapped"},
      {"wrong_not_renormalised", "the interpolated normal is not renormalised"},
      {"wrong_specular_ungated", "the specular term is not gated by n.l > 0"},
      {"wrong_view_reversed", "the view vector is reversed"},
      {"wrong_attenuated_ambient", "the distance term is applied to the ambient term too"},
      {"wrong_model_matrix_normals", "normals are transformed by the model matrix"},
      {"wrong_light_negated", "the light direction is negated"},
      {"wrong_per_vertex", "lighting is computed per vertex where per fragment is asked"},
      {"wrong_reflect_sign", "reflect(l, n) is used for reflect(-l, n)"},
  };
  for (const auto& [sub, mistake] : named) {
    // Said once, for the submission, with what to change; the cases that show it refer to it
    const nlohmann::json j = nlohmann::json::parse(read(out + "/" + sub + "/results.json"));
    const std::string o = j["output"].get<std::string>();
    const auto at = o.find("Your images look like a known mistake (");
    EXPECT_TRUE(at != std::string::npos && o.find(mistake, at) != std::string::npos) << sub << " not told: " << mistake << "\n" << o;
    EXPECT_NE(o.find("What to change: "), std::string::npos) << o;
    EXPECT_EQ(o.find(mistake, o.find(mistake) + 1), std::string::npos) << sub << ": told twice\n" << o;
    bool referred = false;
    for (const auto& t : j["tests"]) {
      const std::string to = t["output"].get<std::string>();
      referred = referred || to.find("your image shows the known mistake named at the top") != std::string::npos;
      EXPECT_EQ(to.find(mistake), std::string::npos) << sub << ": the case repeats the mistake\n" << to;
    }
    EXPECT_TRUE(referred) << sub;
  }
  // and a correct one is never told a mistake
  EXPECT_EQ(read(out + "/good_reference/results.json").find("known mistake"), std::string::npos);
  // Gradescope's format, and the HTML report with its images
  const nlohmann::json gs = nlohmann::json::parse(read(out + "/wrong_unclamped/results.json"));
  EXPECT_LT(gs["score"].get<double>(), 14.0);
  EXPECT_TRUE(gs.contains("execution_time"));
  ASSERT_EQ(gs["tests"].size(), 5u);
  for (const auto& t : gs["tests"]) {
    for (const char* k : {"name", "score", "max_score", "status", "output", "visibility"}) EXPECT_TRUE(t.contains(k)) << k;
  }
  EXPECT_EQ(gs["tests"][0]["status"], "failed");
  EXPECT_NE(gs["tests"][0]["output"].get<std::string>().find("Worst pixels (image coordinates, origin top-left):\n  ("), std::string::npos) << gs["tests"][0]["output"];
  // The student's report: the mistake once at the top with what to change, every error map with
  // its legend, the comparator's numbers folded away
  const std::string wrong_html = read(out + "/wrong_unclamped/report.html");
  EXPECT_NE(wrong_html.find("<div class=\"finding\"><b>Your images look like a known mistake"), std::string::npos);
  EXPECT_NE(wrong_html.find("<b>What to change:</b> clamp the cosine"), std::string::npos);
  std::size_t maps = 0, legends = 0;
  for (auto at = wrong_html.find("alt=\"error map\""); at != std::string::npos; at = wrong_html.find("alt=\"error map\"", at + 1)) ++maps;
  for (auto at = wrong_html.find("<b>Error map:</b>"); at != std::string::npos; at = wrong_html.find("<b>Error map:</b>", at + 1)) ++legends;
  EXPECT_EQ(maps, 5u);
  EXPECT_EQ(legends, maps);
  EXPECT_NE(wrong_html.find("<details><summary>Details"), std::string::npos);
  EXPECT_LT(wrong_html.find("<b>Where:</b>"), wrong_html.find("<details>"));
  const std::string html = read(out + "/good_js/report.html");
  EXPECT_NE(html.find("<img src=\""), std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/good_js/sphere.phong_point_per_fragment/rgba32f/actual.png"));
}

// The other convention: Angel & Shreiner's names, GLSL ES 3.00, lighting in eye space
TEST(Grade, IcgSubmissionsInEyeSpace) {
  TempDir dir;
  const std::string out = dir.str() + "/g";
  const Outcome r = shadecheck("grade --assignment '" + kData + "/icg/assignment.toml' '" + kData + "/icg/submissions' --no-images --out '" +
                        out + "'");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto book = gradebook(out + "/gradebook.csv");
  ASSERT_EQ(book.size(), 7u);
  for (const auto& [name, entry] : book) {
    if (name.rfind("good_", 0) == 0) {
      EXPECT_EQ(entry.first, 10.0) << name << "\n" << r.out;
    } else {
      EXPECT_LT(entry.first, 10.0) << name;
    }
  }
  EXPECT_NE(r.out.find("looks like: the light direction is negated"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("looks like: the specular term is not gated"), std::string::npos) << r.out;
}

// A course's own names, in a profile file the assignment names
TEST(Grade, UserProfileFromAFile) {
  TempDir dir;
  // The student's folder itself: a folder given is one submission, named after it
  const Outcome r = shadecheck("grade --assignment '" + kData + "/assignment_course.toml' '" + kData +
                        "/course_submissions/good_course_names' --no-images --out '" + dir.str() + "/g'");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("good_course_names                    14 / 14"), std::string::npos) << r.out;
  const std::string bad = dir.write("p.toml", "[profile]\nname = \"x\"\n[names]\nuFoo = \"light_direktion\"\n");
  const std::string a = dir.write("a.toml", "[assignment]\nprofile_file = \"p.toml\"\n[[case]]\nname = \"a\"\n");
  const Outcome b = shadecheck("grade --assignment '" + a + "' '" + kData + "/course_submissions'");
  EXPECT_EQ(b.rc, 2) << b.out;
  EXPECT_NE(b.out.find("p.toml:4: unknown quantity 'light_direktion' (known: position, normal"), std::string::npos) << b.out;
}

TEST(Grade, StudentTextIsEscapedInTheReport) {
  TempDir dir;
  std::string frag = read(kData + "/submissions/good_reference/shader.frag");
  frag = "// </pre><script>alert('x')</script> & more\n" + frag;
  dir.write("sub/evil/shader.frag", frag);
  dir.write("sub/evil/shader.vert", read(kData + "/submissions/good_reference/shader.vert"));
  const Outcome r = shadecheck("grade --assignment '" + kData + "/assignment.toml' '" + dir.str() + "/sub/evil' --no-images --out '" +
                        dir.str() + "/g'");
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string html = read(dir.str() + "/g/evil/report.html");
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_NE(html.find("&lt;/pre&gt;&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; more"), std::string::npos);
}

// A case that does not finish in time is killed and marked; the other cases still get graded,
// in a fresh process.
TEST(Grade, ATimeoutIsContainedAndTheRestGoesOn) {
  TempDir dir;
  std::string a = read(kData + "/assignment.toml");
  a.replace(a.find("timeout = 2.0"), 13, "timeout = 0.02");
  a.replace(a.find("../../../cases"), 14, std::string(SHADECHECK_SOURCE_DIR) + "/cases");
  const std::string file = dir.write("short.toml", a);
  const Outcome r = shadecheck("grade --assignment '" + file + "' '" + kData + "/submissions/good_reference' --no-images --out '" +
                        dir.str() + "/g'");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("timeout        "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no result within 0.02 s"), std::string::npos) << r.out;
  // The first case had the context's allowance and passed; the last one ran in a later child
  EXPECT_NE(r.out.find("pass           sphere.phong_point_per_fragment"), std::string::npos) << r.out;
}

TEST(Grade, ABadAssignmentExits2NamingTheLine) {
  TempDir dir;
  const std::string file = dir.write("bad.toml", "[assignment]\nprofile = \"webgl-guide\"\ntimout = 3\n\n[[case]]\nname = \"x\"\n");
  const Outcome r = shadecheck("grade --assignment '" + file + "' '" + kData + "/submissions/good_reference'");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("bad.toml:3: unknown key 'timout' in [assignment]"), std::string::npos) << r.out;
  const std::string missing = dir.write("missing.toml", "[assignment]\ncases_dir = \"" + std::string(SHADECHECK_SOURCE_DIR) +
                                                           "/cases\"\n\n[[case]]\nname = \"no.such_case\"\n");
  const Outcome m = shadecheck("grade --assignment '" + missing + "' '" + kData + "/submissions/good_reference'");
  EXPECT_EQ(m.rc, 2) << m.out;
  EXPECT_NE(m.out.find("case 'no.such_case' is not in the library"), std::string::npos) << m.out;
}

}  // namespace

namespace {

// `run` and `grade` take a case to its expected image by one path (expected_image): every
// library case that carries its own shaders, graded with exactly those shaders as the
// submission, gets the verdict `run` gives it, on both targets.
TEST(RunAndGrade, AgreeOnEveryLibraryCaseWithItsOwnShaders) {
  const std::string cases = SHADECHECK_SOURCE_DIR "/cases";
  const std::regex name_re(R"re(\nname = "([^"]+)")re"), profile_re(R"re(\[shader\][^\[]*profile = "([^"]+)")re"),
      vert_re(R"re(\nvertex = "([^"]+)")re"), frag_re(R"re(\nfragment = "([^"]+)")re");
  // (profile, vertex, fragment) -> the cases and their files
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<std::pair<std::string, std::string>>> groups;
  for (const auto& e : fs::recursive_directory_iterator(cases)) {
    if (e.path().extension() != ".toml") continue;
    const std::string text = read(e.path().string());
    std::smatch n, p, v, f;
    if (text.find("[mutant]") != std::string::npos || !std::regex_search(text, n, name_re) ||
        !std::regex_search(text, p, profile_re) || !std::regex_search(text, v, vert_re) || !std::regex_search(text, f, frag_re))
      continue;
    const fs::path dir = e.path().parent_path();
    groups[{p[1], fs::weakly_canonical(dir / v[1].str()).string(), fs::weakly_canonical(dir / f[1].str()).string()}]
        .emplace_back(n[1], e.path().string());
  }
  ASSERT_GE(groups.size(), 3u);
  int compared = 0;
  for (const char* target : {"rgba32f", "rgba8"}) {
    int g = 0;
    for (const auto& [key, members] : groups) {
      const auto& [profile, vert, frag] = key;
      TempDir t;
      t.write("sub/shader.vert", read(vert));
      t.write("sub/shader.frag", read(frag));
      std::string a = "[assignment]\ntitle = \"agree\"\nprofile = \"" + profile + "\"\ncases_dir = \"" + cases +
                      "\"\ntarget = \"" + target + "\"\ntimeout = 20\n";
      std::string files;
      for (const auto& [name, file] : members) {
        a += "\n[[case]]\nname = \"" + name + "\"\npoints = 1\n";
        files += " '" + file + "'";
      }
      const Outcome gr = shadecheck("grade --assignment '" + t.write("a.toml", a) + "' '" + t.str() +
                                    "/sub' --no-images --out '" + t.str() + "/g'");
      ASSERT_EQ(gr.rc, 0) << gr.out;
      const Outcome ru = shadecheck("run" + files + " --target " + target + " --no-images --no-history --out '" + t.str() + "/r'");
      std::map<std::string, std::string> by_run, by_grade;
      const nlohmann::json rj = nlohmann::json::parse(read(t.str() + "/r/results.json"));
      for (const auto& r : rj["results"]) by_run[r["case"].get<std::string>()] = r["verdict"].get<std::string>();
      const nlohmann::json gj = nlohmann::json::parse(read(t.str() + "/g/sub/grade.json"));
      for (const auto& c : gj["cases"]) by_grade[c["name"].get<std::string>()] = c["verdict"].get<std::string>();
      for (const auto& [name, file] : members) {
        EXPECT_EQ(by_grade[name], by_run[name]) << name << " [" << target << "]\nrun:\n" << ru.out << "\ngrade:\n" << gr.out;
        ++compared;
      }
      ++g;
    }
  }
  EXPECT_GE(compared, 12);
}

}  // namespace
