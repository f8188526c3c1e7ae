// End to end: the shadecheck binary in a child process, as a user runs it.
#include <gtest/gtest.h>

#include <set>
#include <tuple>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "cli_util.h"
#include "test_util.h"

namespace {

namespace fs = std::filesystem;
using shadecheck::testing::Outcome;
using shadecheck::testing::read;
using shadecheck::testing::shadecheck;
using shadecheck::testing::TempDir;

const std::string kCases = SHADECHECK_SOURCE_DIR "/cases";

std::string fmt_count(const std::string& before, std::size_t n, const std::string& after) {
  return before + std::to_string(n) + after;
}

TEST(Cli, SeedCasesPassAndLeaveResultsAndImages) {
  TempDir out;
  const Outcome r = shadecheck("run '" + kCases + "/seed' --out '" + out.str() + "'");
  EXPECT_EQ(r.rc, 0) << r.out;
  for (const char* id : {"seed.lighted_cube[rgba32f]", "seed.lighted_cube[rgba8]", "seed.lighted_cube_ambient[rgba32f]",
                         "seed.lighted_cube_ambient[rgba8]"})
    EXPECT_NE(r.out.find(std::string("PASS            ") + id), std::string::npos) << id << "\n" << r.out;
  EXPECT_NE(r.out.find("Summary: 4 pass, 0 warn, 0 fail"), std::string::npos) << r.out;
  const std::string json = read(out.str() + "/results.json");
  EXPECT_NE(json.find("\"schema\": \"shadecheck.results\""), std::string::npos);
  EXPECT_NE(json.find("\"schema_version\": 1"), std::string::npos);
  EXPECT_NE(json.find("\"mesa_version\""), std::string::npos);
  // By default images only where someone will look: these runs passed, so none
  EXPECT_FALSE(fs::exists(out.str() + "/seed.lighted_cube")) << r.out;
  EXPECT_NE(r.out.find("Time: reference "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(images for 0 of 4 runs: --images failures)"), std::string::npos) << r.out;
  TempDir all;
  const Outcome a = shadecheck("run '" + kCases + "/seed' --images all --out '" + all.str() + "'");
  EXPECT_EQ(a.rc, 0) << a.out;
  for (const char* f : {"expected.png", "actual.png", "error.png", "coverage.png", "expected.exr"})
    EXPECT_TRUE(fs::exists(all.str() + "/seed.lighted_cube/rgba32f/" + f)) << f;
  EXPECT_TRUE(fs::exists(all.str() + "/seed.lighted_cube_ambient/rgba8/error.png"));
  EXPECT_NE(read(all.str() + "/report.html").find("seed.lighted_cube/rgba32f/expected.png"), std::string::npos);
}

// The default images: a run that fails gets its images, one that passes none, and report.html
// links exactly what exists
TEST(Cli, ImagesByDefaultOnlyForTheRunsThatDidNotPass) {
  TempDir dir;
  dir.write("cases/cube.vert", shadecheck::testing::kCubeVert);
  dir.write("cases/cube.frag", shadecheck::testing::kCubeFrag);
  std::string bad = shadecheck::testing::kCubeVert;
  const std::string clamp = "max(dot(u_LightDirection, normal), 0.0)";
  ASSERT_NE(bad.find(clamp), std::string::npos);
  bad.replace(bad.find(clamp), clamp.size(), "max(dot(-u_LightDirection, normal), 0.0)");
  dir.write("cases/bad.vert", bad);
  for (const auto& [name, vert] : {std::pair<std::string, std::string>{"t.good", "cube.vert"}, {"t.bad", "bad.vert"}}) {
    std::string t = shadecheck::testing::case_text(vert);
    t.replace(t.find("t.cube"), 6, name);
    dir.write("cases/" + name + ".toml", t);
  }
  const Outcome r = shadecheck("run '" + dir.str() + "/cases' --target rgba8 --no-history --out '" + dir.str() + "/out'");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_FALSE(fs::exists(dir.str() + "/out/t.good")) << r.out;
  EXPECT_TRUE(fs::exists(dir.str() + "/out/t.bad/rgba8/error.png")) << r.out;
  const std::string html = read(dir.str() + "/out/report.html");
  EXPECT_NE(html.find("t.bad/rgba8/error.png"), std::string::npos);
  EXPECT_EQ(html.find("t.good/rgba8/"), std::string::npos);
  const Outcome none = shadecheck("run '" + dir.str() + "/cases' --target rgba8 --no-history --images none --out '" + dir.str() +
                                  "/none'");
  EXPECT_FALSE(fs::exists(dir.str() + "/none/t.bad")) << none.out;
}

TEST(Cli, SeedCasesPassOnEglSurfacelessToo) {
  for (const char* api : {"gl", "gles2"}) {
    const Outcome r = shadecheck("run '" + kCases + "/seed' --no-images --backend egl --api " + api);
    EXPECT_EQ(r.rc, 0) << api << "\n" << r.out;
    EXPECT_NE(r.out.find("Summary: 4 pass, 0 warn, 0 fail"), std::string::npos) << api << "\n" << r.out;
    EXPECT_NE(r.out.find("| egl ("), std::string::npos) << r.out;
  }
}

// The whole library on EGL: GLSL ES shaders in a GLES 3 context, and legacy GLSL in a desktop
// core-profile context (where it needs the #version 330 header the renderer gives it).
TEST(Cli, WholeSuitePassesOnEglGles3AndCore) {
  for (const char* api : {"gles3", "gl-core"}) {
    const Outcome r = shadecheck("run '" + kCases + "' --no-images --backend egl --api " + api);
    EXPECT_EQ(r.rc, 0) << api << "\n" << r.out;
    EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(Summary: \d+ pass, 0 warn, 0 fail(, \d+ undefined only)?; mutants: (\d+) of \2 caught)")))
        << api << "\n" << r.out;
  }
  const Outcome core = shadecheck("run '" + kCases + "/seed' --no-images --backend egl --api gl-core");
  EXPECT_NE(core.out.find("| egl (OpenGL core profile) |"), std::string::npos) << core.out;
}

TEST(Cli, EsApiOnOsmesaExits2) {
  const Outcome r = shadecheck("run '" + kCases + "/seed' --api gles3");
  EXPECT_EQ(r.rc, 2) << r.out;
}

// The library's promise: every golden run lies inside its tight band on every full pixel, and
// no band is so wide that a mutant slips through it.
TEST(Cli, WholeSuiteCatchesEveryMutant) {
  TempDir dir;
  const Outcome r = shadecheck("run '" + kCases + "' --no-images --out '" + dir.str() + "'");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(r.out.find("MUTANT MISSED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("MUTANT CAUGHT   mutants.unclamped_ndotl"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(mutation score 100%)"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(read(dir.str() + "/results.json"));
  std::set<std::string> cases;
  std::size_t golden_runs = 0;
  for (const auto& c : j["results"]) {
    if (c.contains("mutant")) continue;
    const std::string name = c["case"].get<std::string>();
    cases.insert(name);
    const bool hard = name.rfind("hard.", 0) == 0;
    // The hard cases where the spec leaves every pixel open are undefined-only, by design
    if (hard && c["verdict"] == "undefined-only") continue;
    EXPECT_EQ(c["verdict"], "pass") << c["id"] << ": " << c["reason"];
    if (c["tolerance"]["mode"] != "band") continue;
    ++golden_runs;
    EXPECT_EQ(c["metrics"]["over_warn"], 0) << c["id"] << ": pixels outside the tight band";
    // RGBA32F bands stay well under the mistakes the mutants make (1e-2 and up); they are
    // widest where a branch may go either way (the terminator) or a high power amplifies
    if (c["target"] == "rgba32f" && !hard) {
      EXPECT_LT(c["metrics"]["mean_band_width"].get<double>(), 1e-3) << c["id"];
    }
  }
  EXPECT_GE(cases.size(), 40u);
  EXPECT_GE(golden_runs, 80u);
  EXPECT_GE(j["mutants"].size(), 15u);
  for (const auto& m : j["mutants"]) EXPECT_TRUE(m["caught"].get<bool>()) << m["name"];
}

// At a pinpoint highlight the tight band knows that unit vectors are unit (band.h): a shininess
// 10% off fails on RGBA32F, not merely warns; the golden shaders themselves pass there.
TEST(Cli, ShininessTenPercentOffFailsAtAlpha1e4) {
  TempDir dir;
  const Outcome r = shadecheck("run '" + kCases + "/hard/alpha_1e4.toml' '" + kCases +
                               "/mutants/golden_shininess_10_percent.toml' --target rgba32f --no-images --no-history --out '" +
                               dir.str() + "'");
  EXPECT_EQ(r.rc, 0) << r.out;  // the case passes; the mutant is caught
  EXPECT_NE(r.out.find("PASS            hard.alpha_1e4[rgba32f]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("CAUGHT          hard.alpha_1e4@mutants.golden_shininess_10_percent[rgba32f]"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("beyond the loose band"), std::string::npos) << r.out;
}

// A viewer at infinity: the golden shaders take u_ViewDirection and pass (the library's
// mutants of either reading fail the other's case); a profile with no view direction cannot
// express it, and says so rather than failing the shader
TEST(Cli, AnInfiniteViewerIsNotApplicableToAProfileWithoutAViewDirection) {
  TempDir dir;
  std::string text = read(kCases + "/sphere/coarse_point_per_fragment.toml");
  text.replace(text.find("eye = [0.0, 1.5, 7.0]"), 21, "eye = [0.0, 1.5, 7.0]\nviewer = \"infinite\"");
  text.replace(text.find("shaders/phong_point.vert"), 24, kCases + "/sphere/shaders/phong_point.vert");
  text.replace(text.find("shaders/phong_point.frag"), 24, kCases + "/sphere/shaders/phong_point.frag");
  const Outcome r = shadecheck("run '" + dir.write("infinite.toml", text) + "' --target rgba8 --no-images --no-history --out '" +
                               dir.str() + "/o'");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("NOT-APPLICABLE  sphere.coarse_point_per_fragment[rgba8]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("one view direction for every point, which profile webgl-guide has no input for"), std::string::npos)
      << r.out;
  const Outcome g = shadecheck("run '" + kCases + "/sphere/orthographic_infinite_viewer.toml' --no-images --no-history --out '" +
                               dir.str() + "/g'");
  EXPECT_EQ(g.rc, 0) << g.out;
  EXPECT_NE(g.out.find("PASS            sphere.orthographic_infinite_viewer[rgba32f]"), std::string::npos) << g.out;
}

TEST(Cli, MutantAsACasesOwnShaderFailsWithItsWorstPixelNamed) {
  TempDir dir;
  std::string text = read(kCases + "/seed/lighted_cube.toml");
  text.replace(text.find("shaders/lighted_cube.vert"), 25, kCases + "/mutants/shaders/negated_light.vert");
  text.replace(text.find("shaders/lighted_cube.frag"), 25, kCases + "/seed/shaders/lighted_cube.frag");
  const Outcome r = shadecheck("run '" + dir.write("negated.toml", text) + "' --target rgba8");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("FAIL            seed.lighted_cube[rgba8]"), std::string::npos) << r.out;
  // Every pixel of the front face is equally wrong; the worst is named with its value and band
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex(R"(farthest @ \(\d+, \d+, R\): actual 0, band \[0\.796078, 0\.796078\], 202 LSB beyond the loose band\n)")))
      << r.out;
}

TEST(Cli, JunitReportsAFailingCaseAndACaughtMutant) {
  TempDir dir;
  std::string text = read(kCases + "/seed/lighted_cube.toml");
  text.replace(text.find("shaders/lighted_cube.vert"), 25, kCases + "/mutants/shaders/negated_light.vert");
  text.replace(text.find("shaders/lighted_cube.frag"), 25, kCases + "/seed/shaders/lighted_cube.frag");
  const std::string out = dir.str() + "/out";
  const Outcome r = shadecheck("run '" + dir.write("negated.toml", text) + "' '" + kCases +
                               "/mutants/half_lambert.toml' --target rgba8 --no-images --out '" + out + "'");
  EXPECT_EQ(r.rc, 1) << r.out;
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file((out + "/junit.xml").c_str())) << r.out;
  const pugi::xml_node cases = doc.child("testsuites").find_child_by_attribute("testsuite", "name", "cases");
  EXPECT_EQ(cases.attribute("tests").as_int(), 2);  // the case, and the mutant's run on it
  EXPECT_EQ(cases.attribute("failures").as_int(), 1);
  const pugi::xml_node own = cases.find_child_by_attribute("testcase", "name", "rgba8");
  EXPECT_NE(std::string(own.child("failure").attribute("message").value()).find("fail: 21872 of 21872 pixels"),
            std::string::npos);
  const pugi::xml_node mutants = doc.child("testsuites").find_child_by_attribute("testsuite", "name", "mutants");
  EXPECT_EQ(mutants.attribute("tests").as_int(), 1);
  EXPECT_EQ(mutants.attribute("failures").as_int(), 0);  // caught: the mutant's own test passes
  EXPECT_TRUE(mutants.child("testcase").child("failure").empty());
}

// docs/case-matrix.md is the library's cases x effects matrix, as `shadecheck cases --markdown`
// prints it: a new case without the docs regenerated fails here.
TEST(Cli, CaseMatrixInTheDocsMatchesTheLibrary) {
  const Outcome r = shadecheck("cases '" + kCases + "' --markdown");
  EXPECT_EQ(r.rc, 0) << r.out;
  const std::string doc = read(kCases + "/../docs/case-matrix.md");
  const auto table = doc.find("| case |"), end = doc.find("\n# Cases x mistakes");
  ASSERT_NE(table, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(doc.substr(table, end - table), r.out) << "regenerate docs/case-matrix.md with: shadecheck cases cases --markdown";
  EXPECT_NE(r.out.find("| `sphere.eight_lights_per_fragment` | 8 |"), std::string::npos) << r.out;
}

TEST(Cli, CasesListsEffectsAndABadFileExits2) {
  const Outcome ok = shadecheck("cases '" + kCases + "/seed'");
  EXPECT_EQ(ok.rc, 0);
  EXPECT_NE(ok.out.find("seed.lighted_cube                            webgl-guide  diffuse+directional+vertex-color+per-vertex, 1 light"),
            std::string::npos) << ok.out;
  TempDir dir;
  const Outcome bad = shadecheck("cases '" + dir.write("bad.toml", "[case]\nname = 1\n") + "'");
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.out.find("bad.toml:2: 'name' must be a string"), std::string::npos) << bad.out;
}

// `cases --sensitivity`: the matrix for the cases given, and exit 1 naming the file where a case
// claims what its matrix row does not show
TEST(Cli, SensitivityPrintsTheMatrixAndAnUnshownClaimExits1) {
  const Outcome ok = shadecheck("cases '" + kCases + "/books/guide_lighted_translated_rotated_cube.toml' --sensitivity");
  EXPECT_EQ(ok.rc, 0) << ok.out;
  EXPECT_NE(ok.out.find("| books.guide_lighted_translated_rotated_cube | x |"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("| `normal_as_point` |"), std::string::npos) << ok.out;
  TempDir dir;
  std::string text = read(kCases + "/sphere/diffuse_per_vertex.toml");  // the golden shaders: no files beside it
  text.insert(text.find("\n", text.find("name = ")) + 1, "detects = [\"model_matrix_for_normals\"]\n");
  const std::string f = dir.write("claims.toml", text);
  const Outcome bad = shadecheck("cases '" + f + "' --sensitivity");
  EXPECT_EQ(bad.rc, 1) << bad.out;
  EXPECT_NE(bad.out.find("claims.toml: sphere.diffuse_per_vertex: its 'detects' key claims it detects model_matrix_for_normals"),
            std::string::npos)
      << bad.out;
}

// `grade --check`: an assignment whose cases all have an identity model matrix cannot tell the
// model matrix from the normal matrix, and its author is told so; a ready one is told nothing
TEST(Cli, GradeCheckWarnsOfWhatAnAssignmentCannotTell) {
  TempDir dir;
  const std::string a = dir.write("lab.toml", "[assignment]\ntitle = \"lab\"\nfrequency = \"per-vertex\"\ncases_dir = \"" + kCases +
                                                  "\"\n[[case]]\nname = \"seed.lighted_cube_ambient\"\npoints = 1\n");
  const Outcome warn = shadecheck("grade --assignment '" + a + "' --check");
  EXPECT_EQ(warn.rc, 1) << warn.out;
  EXPECT_NE(warn.out.find("no case of this assignment can tell a shader where normals are transformed by the model matrix "
                          "instead of the normal matrix (model_matrix_for_normals) from a correct one"),
            std::string::npos)
      << warn.out;
  const Outcome ready = shadecheck("grade --assignment '" + kCases + "/../assignments/guide-ch08-directional-per-vertex.toml' --check");
  EXPECT_EQ(ready.rc, 0) << ready.out;
  EXPECT_NE(ready.out.find("4 case(s); 0 catalogued mistake(s) no case can detect"), std::string::npos) << ready.out;
}

TEST(Cli, BenchAccuracyPrintsItsTableAndWritesThePlot) {
  TempDir dir;
  const std::string out = dir.str() + "/acc";
  const Outcome r = shadecheck("bench accuracy --cases '" + kCases + "' --samples 2000 --out '" + out + "'");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(reference +double: sphere\.phong_point_per_fragment +[0-9.]+ +[0-9.e-]+)"))) << r.out;
  EXPECT_NE(r.out.find("oracle outside the band at 0 of"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("per-vertex sphere 6x12, RGBA32F, highp"), std::string::npos) << r.out;
  const std::string svg = read(out + "/accuracy.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("<circle"), std::string::npos);
  EXPECT_NE(read(out + "/accuracy.csv").find("part,what,ms_per_megapixel"), std::string::npos);
  const Outcome bad = shadecheck("bench accuracy --cases /nonexistent --out '" + out + "'");
  EXPECT_EQ(bad.rc, 2) << bad.out;
  EXPECT_NE(bad.out.find("/nonexistent"), std::string::npos) << bad.out;
}

// Shards (interleaved) merged give the unsharded run: the same runs, verdicts and pixels. Two
// runs in separate processes give identical pixel hashes (determinism).
TEST(Cli, ShardsMergedEqualTheUnshardedRunAndRunsAreDeterministic) {
  TempDir dir;
  const std::string paths = "'" + kCases + "/seed' '" + kCases + "/sphere' '" + kCases + "/mutants'";
  const auto ids = [](const std::string& file) {
    std::vector<std::tuple<std::string, std::string, std::string>> out;
    const nlohmann::json j = nlohmann::json::parse(read(file));
    for (const auto& r : j["results"]) out.emplace_back(r["id"], r["verdict"], r["image_hash"]);
    std::sort(out.begin(), out.end());
    return out;
  };
  for (const char* k : {"1", "2", "3"}) {
    const Outcome r = shadecheck("run " + paths + " --no-images --shard " + k + "/3 --out '" + dir.str() + "/s" + k + "'");
    ASSERT_EQ(r.rc, 0) << r.out;
  }
  const Outcome all = shadecheck("run " + paths + " --no-images --out '" + dir.str() + "/all'");
  ASSERT_EQ(all.rc, 0) << all.out;
  const Outcome m = shadecheck("merge --out '" + dir.str() + "/merged.json' '" + dir.str() + "/s1/results.json' '" + dir.str() +
                               "/s2/results.json' '" + dir.str() + "/s3/results.json'");
  ASSERT_EQ(m.rc, 0) << m.out;
  const auto merged = ids(dir.str() + "/merged.json"), whole = ids(dir.str() + "/all/results.json");
  EXPECT_GT(whole.size(), 50u);
  EXPECT_EQ(merged, whole);
  // diff agrees: nothing changed from the unsharded run to the merged shards; and the merged
  // results go into a history as one run
  const Outcome d = shadecheck("diff '" + dir.str() + "/all/results.json' '" + dir.str() + "/merged.json'");
  EXPECT_EQ(d.rc, 0) << d.out;
  EXPECT_NE(d.out.find(fmt_count(" 0 changed, 0 added, ", whole.size(), " unchanged")), std::string::npos) << d.out;
  const std::string db = dir.str() + "/h.db";
  const Outcome rec = shadecheck("history --record '" + dir.str() + "/merged.json' --label merged --history '" + db + "'");
  EXPECT_EQ(rec.rc, 0) << rec.out;
  EXPECT_NE(rec.out.find("History: run 1 recorded from " + dir.str() + "/merged.json"), std::string::npos) << rec.out;
  EXPECT_TRUE(std::regex_search(shadecheck("history --history '" + db + "'").out, std::regex(R"(\n +1  \S+  merged )")));
  const Outcome again = shadecheck("run " + paths + " --no-images --out '" + dir.str() + "/again'");
  EXPECT_EQ(ids(dir.str() + "/again/results.json"), whole);
  // results.csv: one row per run
  const std::string csv = read(dir.str() + "/all/results.csv");
  EXPECT_EQ(csv.rfind("id,case,target,mutant,status,seconds,max_error,unit,image_hash\n", 0), 0u);
  EXPECT_NE(csv.find("\nseed.lighted_cube[rgba8],seed.lighted_cube,rgba8,,pass,"), std::string::npos) << csv;
  // Bad input
  EXPECT_EQ(shadecheck("run " + paths + " --shard 4/3").rc, 2);
  const Outcome notres = shadecheck("merge --out '" + dir.str() + "/x.json' '" + dir.write("x.json", "{}") + "'");
  EXPECT_EQ(notres.rc, 2);
  EXPECT_NE(notres.out.find("not a shadecheck results file"), std::string::npos) << notres.out;
}

// The issue's scenario, as a new user goes through it: a baseline taken from one run; the shaders
// edited to break one case, fix another and change a third a little; the next run exits 1 naming
// exactly the regression and the unexpected pass; `diff` and `history` show them, and the small
// change (still passing) shows as drift where it moved the error, and not at all where the
// pixels did not change.
TEST(Cli, BaselineDiffAndHistoryNameTheRegressionTheFixAndTheDrift) {
  TempDir dir;
  const std::string seed = read(kCases + "/seed/lighted_cube.toml");
  const std::string good = kCases + "/seed/shaders/lighted_cube.vert", bad = kCases + "/mutants/shaders/negated_light.vert";
  const auto write_case = [&](const std::string& name, const std::string& vert) {
    std::string t = seed;
    t.replace(t.find("seed.lighted_cube"), 17, name);
    t.replace(t.find("shaders/lighted_cube.vert"), 25, vert);
    t.replace(t.find("shaders/lighted_cube.frag"), 25, kCases + "/seed/shaders/lighted_cube.frag");
    dir.write("cases/" + name + ".toml", t);
  };
  // t.c's shader: the seed's, with the diffuse term scaled by 1 + 2e-6 (far inside the band)
  std::string tiny = read(good);
  tiny.replace(tiny.find("* nDotL;"), 8, "* nDotL * 1.000002;");
  const std::string tiny_vert = dir.write("tiny.vert", tiny);
  write_case("t.a", good);
  write_case("t.b", bad);
  write_case("t.c", good);
  const std::string db = dir.str() + "/history.db";
  const std::string cases = "'" + dir.str() + "/cases' --no-images --history '" + db + "'";
  const Outcome first = shadecheck("run " + cases + " --label first --out '" + dir.str() + "/run1'");
  EXPECT_EQ(first.rc, 1) << first.out;  // t.b fails, before there is a baseline
  EXPECT_NE(first.out.find("History: run 1 recorded in " + db), std::string::npos) << first.out;
  // The baseline is the first run's failures.csv, as it is
  const std::string base = dir.str() + "/run1/failures.csv";
  EXPECT_EQ(read(base), "# shadecheck failures: usable as the next --baseline\nt.b[rgba32f],fail\nt.b[rgba8],fail\n");
  const Outcome same = shadecheck("run " + cases + " --baseline '" + base + "' --out '" + dir.str() + "/run2'");
  EXPECT_EQ(same.rc, 0) << same.out;
  EXPECT_NE(same.out.find("Baseline: 0 regression(s), 0 unexpected pass(es), 0 flake(s)"), std::string::npos) << same.out;
  // Break t.a, fix t.b, change t.c a little
  write_case("t.a", bad);
  write_case("t.b", good);
  write_case("t.c", tiny_vert);
  const Outcome next = shadecheck("run " + cases + " --label third --baseline '" + base + "' --out '" + dir.str() + "/run3'");
  EXPECT_EQ(next.rc, 1) << next.out;
  for (const char* t : {"rgba32f", "rgba8"}) {
    EXPECT_NE(next.out.find(std::string("REGRESSION      t.a[") + t + "]: expected pass, now fail"), std::string::npos) << next.out;
    EXPECT_NE(next.out.find(std::string("UNEXPECTED PASS t.b[") + t + "]: expected fail, now pass"), std::string::npos) << next.out;
  }
  EXPECT_NE(next.out.find("Baseline: 2 regression(s), 2 unexpected pass(es), 0 flake(s)"), std::string::npos) << next.out;
  EXPECT_EQ(next.out.find("REGRESSION      t.c"), std::string::npos) << next.out;

  // diff: from the history (latest~1 = run 2; the latest against the run before it on the same
  // driver; the first run by its label) and from the two runs' --out folders alike
  for (const std::string& args : {std::string("latest~1 latest"), std::string("latest"), std::string("first label:third"),
                                  "'" + dir.str() + "/run2' '" + dir.str() + "/run3'"}) {
    const Outcome d = shadecheck("diff " + args + " --history '" + db + "'");
    EXPECT_EQ(d.rc, 1) << d.out;  // a regression
    for (const char* t : {"rgba32f", "rgba8"}) {
      EXPECT_NE(d.out.find(std::string("REGRESSION      t.a[") + t + "] pass -> fail"), std::string::npos) << d.out;
      EXPECT_NE(d.out.find(std::string("FIX             t.b[") + t + "] fail -> pass"), std::string::npos) << d.out;
    }
    EXPECT_TRUE(std::regex_search(d.out, std::regex(R"(DRIFT +t\.c\[rgba32f\] pass: max error .* \(x[0-9.]+, worse\))")))
        << d.out;
    EXPECT_EQ(d.out.find("t.c[rgba8]"), std::string::npos) << d.out;  // same pixels: unchanged, not listed
    EXPECT_NE(d.out.find("Diff: 2 regression(s), 0 missing, 2 fix(es), 1 drift (factor 2), 0 changed, 0 added, 1 unchanged"),
              std::string::npos)
        << d.out;
  }
  // The same as JSON, for bots
  const Outcome dj = shadecheck("diff latest~1 latest --json '" + dir.str() + "/diff.json' --history '" + db + "'");
  EXPECT_EQ(dj.rc, 1) << dj.out;
  const nlohmann::json j = nlohmann::json::parse(read(dir.str() + "/diff.json"));
  EXPECT_EQ(j["schema"], "shadecheck.diff");
  EXPECT_EQ(j["counts"]["regression"], 2);
  EXPECT_EQ(j["counts"]["fix"], 2);
  EXPECT_EQ(j["counts"]["drift"], 1);
  EXPECT_EQ(j["b"]["label"], "third");
  EXPECT_TRUE(j["regressed"].get<bool>());
  EXPECT_EQ(j["lines"].size(), 6u);
  // With a factor the change does not reach, it is only "changed": the pixel hash moved
  const Outcome loose = shadecheck("diff latest~1 latest --factor 1000 --history '" + db + "'");
  EXPECT_TRUE(std::regex_search(loose.out, std::regex(R"(CHANGED +t\.c\[rgba32f\] pass: pixels differ)"))) << loose.out;
  // Run 1 to run 2 changed nothing
  const Outcome calm = shadecheck("diff 1 2 --history '" + db + "'");
  EXPECT_EQ(calm.rc, 0) << calm.out;
  EXPECT_NE(calm.out.find("Diff: 0 regression(s), 0 missing, 0 fix(es), 0 drift (factor 2), 0 changed, 0 added, 6 unchanged"),
            std::string::npos)
      << calm.out;

  // history: the runs, and t.c's trend with the change in its pixels
  const Outcome runs = shadecheck("history --history '" + db + "'");
  EXPECT_EQ(runs.rc, 0) << runs.out;
  EXPECT_TRUE(std::regex_search(runs.out, std::regex(R"(\n +3  \S+  third +osmesa .* +4 +2 +0 )"))) << runs.out;
  EXPECT_NE(runs.out.find("3 run(s) shown"), std::string::npos) << runs.out;
  const Outcome trend = shadecheck("history t.c --history '" + db + "'");
  EXPECT_EQ(trend.rc, 0) << trend.out;
  EXPECT_NE(trend.out.find("t.c[rgba32f]"), std::string::npos) << trend.out;
  EXPECT_NE(trend.out.find("(max error, 3 runs; pixels changed 1 time(s))"), std::string::npos) << trend.out;
  EXPECT_NE(trend.out.find("(max error, 3 runs; pixels changed 0 time(s))"), std::string::npos) << trend.out;  // rgba8
  EXPECT_TRUE(std::regex_search(trend.out, std::regex(R"(run +3 .* third .* pass .* \(changed\))"))) << trend.out;
  // report.html of run 3: a sparkline per run, over the three runs
  const std::string html = read(dir.str() + "/run3/report.html");
  EXPECT_NE(html.find("shadecheck run 3 (third)"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("3 runs</small>"), std::string::npos);
  EXPECT_NE(html.find("run 3 (third): pass, max error"), std::string::npos);

  // A run the baseline expects that is gone is missing; a known flake is not a regression
  const std::string base2 = dir.write("baseline2.csv", "t.gone[rgba8],fail\n");
  const std::string flakes = dir.write("flakes.txt", "# known flaky\nt.a*\n");
  const Outcome missing = shadecheck("run " + cases + " --target rgba8 --baseline '" + base2 + "' --flakes '" + flakes +
                                     "' --out '" + dir.str() + "/run4'");
  EXPECT_EQ(missing.rc, 1) << missing.out;
  EXPECT_NE(missing.out.find("REGRESSION      t.gone[rgba8]: expected fail, now missing"), std::string::npos) << missing.out;
  EXPECT_NE(missing.out.find("FLAKE           t.a[rgba8]: fail (a known flake)"), std::string::npos) << missing.out;
  EXPECT_EQ(missing.out.find("REGRESSION      t.a"), std::string::npos) << missing.out;
  // The flake is kept, not hidden: in results.json and in the history
  const nlohmann::json r4 = nlohmann::json::parse(read(dir.str() + "/run4/results.json"));
  EXPECT_EQ(r4["baseline"]["flakes"], nlohmann::json::array({"t.a[rgba8]: fail (a known flake)"}));
  EXPECT_EQ(r4["baseline"]["regressions"], nlohmann::json::array({"t.gone[rgba8]: expected fail, now missing"}));
  EXPECT_EQ(r4["baseline"]["exit_code"], 1);
  EXPECT_TRUE(std::regex_search(shadecheck("history 't.a[rgba8]' --history '" + db + "'").out,
                                std::regex(R"(run +4 .* fail .*\(flake\))")));
  // diff of that run (rgba8 only) against run 3: the rgba32f runs are missing
  const Outcome gone = shadecheck("diff latest~1 latest --history '" + db + "'");
  EXPECT_EQ(gone.rc, 1) << gone.out;
  EXPECT_NE(gone.out.find("MISSING         t.a[rgba32f] in A (fail), not run in B"), std::string::npos) << gone.out;
  // A malformed baseline names its line
  const Outcome badfile = shadecheck("run " + cases + " --baseline '" + dir.write("b.csv", "t.a[rgba8],broken\n") + "'");
  EXPECT_EQ(badfile.rc, 2);
  EXPECT_NE(badfile.out.find("b.csv:1: unknown status 'broken'"), std::string::npos) << badfile.out;
}

// Two runs at once into one history: both recorded, whole.
TEST(Cli, TwoRunsAtOnceAreBothRecorded) {
  TempDir dir;
  const std::string db = dir.str() + "/h.db";
  const std::string one = "'" SHADECHECK_BINARY "' run '" + kCases + "/seed' --no-images --history '" + db + "'";
  const std::string two = "'" SHADECHECK_BINARY "' run '" + kCases + "/sphere' --no-images --history '" + db + "'";
  FILE* p = popen(("(" + one + " & " + two + " & wait) >/dev/null 2>&1; echo done").c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[16] = {};
  (void)!fread(buf, 1, sizeof buf - 1, p);
  pclose(p);
  const Outcome runs = shadecheck("history --history '" + db + "'");
  EXPECT_EQ(runs.rc, 0) << runs.out;
  EXPECT_NE(runs.out.find("2 run(s) shown"), std::string::npos) << runs.out;
  // Each run holds all of its own results: seed has 4 runs, sphere more
  const Outcome seed = shadecheck("history 'seed.*' --history '" + db + "'");
  EXPECT_EQ(std::count(seed.out.begin(), seed.out.end(), '\n'), 4 * 2) << seed.out;  // 4 ids, 1 run each
  const Outcome sphere = shadecheck("diff 1 2 --history '" + db + "'");
  EXPECT_NE(sphere.out.find(" 0 unchanged"), std::string::npos) << sphere.out;  // different cases: missing and added
}

// Bad input to history and diff: exit 2 with the file named.
TEST(Cli, HistoryAndDiffRefuseWhatTheyCannotRead) {
  TempDir dir;
  const std::string db = dir.str() + "/h.db";
  const Outcome none = shadecheck("history --history '" + db + "'");
  EXPECT_EQ(none.rc, 2);
  EXPECT_NE(none.out.find(db + ": no history here yet"), std::string::npos) << none.out;
  const std::string junk = dir.write("junk.db", std::string(4096, 'x'));
  const Outcome notdb = shadecheck("history --history '" + junk + "'");
  EXPECT_EQ(notdb.rc, 2);
  EXPECT_NE(notdb.out.find(junk + ": not an SQLite database"), std::string::npos) << notdb.out;
  const Outcome run = shadecheck("run '" + kCases + "/seed' --no-images --target rgba8 --history '" + db + "'");
  ASSERT_EQ(run.rc, 0) << run.out;
  const Outcome norun = shadecheck("diff 1 7 --history '" + db + "'");
  EXPECT_EQ(norun.rc, 2);
  EXPECT_NE(norun.out.find(db + ": no run 7 in the history"), std::string::npos) << norun.out;
  const Outcome few = shadecheck("diff latest~3 latest --history '" + db + "'");
  EXPECT_EQ(few.rc, 2);
  EXPECT_NE(few.out.find("fewer than 4 runs"), std::string::npos) << few.out;
  const Outcome word = shadecheck("diff yesterday latest --history '" + db + "'");
  EXPECT_EQ(word.rc, 2);
  EXPECT_NE(word.out.find(db + ": no run labelled 'yesterday'"), std::string::npos) << word.out;
  const Outcome nohistory = shadecheck("diff yesterday latest --history '" + dir.str() + "/none.db'");
  EXPECT_EQ(nohistory.rc, 2);
  EXPECT_NE(nohistory.out.find("yesterday: neither a results.json file (or a folder with one) nor a run of a history"),
            std::string::npos)
      << nohistory.out;
  const Outcome alone = shadecheck("diff latest --history '" + db + "'");
  EXPECT_EQ(alone.rc, 2);
  EXPECT_NE(alone.out.find("no run before run 1 on the same backend, context and renderer"), std::string::npos) << alone.out;
  const Outcome emptydir = shadecheck("diff '" + dir.str() + "' latest --history '" + db + "'");
  EXPECT_EQ(emptydir.rc, 2);
  EXPECT_NE(emptydir.out.find(dir.str() + ": a folder without a results.json"), std::string::npos) << emptydir.out;
  const Outcome nomatch = shadecheck("history 'nothing.*' --history '" + db + "'");
  EXPECT_EQ(nomatch.rc, 2);
  EXPECT_NE(nomatch.out.find("no run of the history matches 'nothing.*'"), std::string::npos) << nomatch.out;
  const Outcome badjson = shadecheck("diff '" + dir.write("r.json", "{\"schema\": \"other\"}") + "' latest --history '" + db + "'");
  EXPECT_EQ(badjson.rc, 2);
  EXPECT_NE(badjson.out.find("r.json: not a shadecheck results file"), std::string::npos) << badjson.out;
  const Outcome factor = shadecheck("diff 1 1 --factor 0.5 --history '" + db + "'");
  EXPECT_EQ(factor.rc, 2) << factor.out;
  // A history that cannot be written: exit 2, named, and the results are there all the same
  const Outcome nohist = shadecheck("run '" + kCases + "/seed' --no-images --target rgba8 --out '" + dir.str() +
                                    "/kept' --history '" + junk + "'");
  EXPECT_EQ(nohist.rc, 2) << nohist.out;
  EXPECT_NE(nohist.out.find("the run is not recorded in the history: " + junk + ": not an SQLite database"),
            std::string::npos)
      << nohist.out;
  EXPECT_TRUE(fs::exists(dir.str() + "/kept/results.json"));
  EXPECT_TRUE(fs::exists(dir.str() + "/kept/report.html"));
  // Pruning keeps the newest runs; keeping none is refused
  ASSERT_EQ(shadecheck("run '" + kCases + "/seed' --no-images --target rgba8 --history '" + db + "'").rc, 0);
  const Outcome pruned = shadecheck("history --keep 1 --history '" + db + "'");
  EXPECT_EQ(pruned.rc, 0) << pruned.out;
  EXPECT_NE(pruned.out.find("History: 1 run(s) deleted, the newest 1 kept"), std::string::npos) << pruned.out;
  EXPECT_NE(shadecheck("history --history '" + db + "'").out.find("1 run(s) shown"), std::string::npos);
  EXPECT_EQ(shadecheck("history --keep 0 --history '" + db + "'").rc, 2);
}

TEST(Cli, MissingCaseFileExits2) {
  const Outcome r = shadecheck("run /nonexistent/case.toml");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("ERROR  /nonexistent/case.toml: no such case file or folder"), std::string::npos) << r.out;
}

TEST(Cli, SyntaxErrorExits2NamingFileAndLine) {
  TempDir dir;
  const std::string path = dir.write("bad.toml", "[case]\nname = \"x\"\n[mesh\n");
  const Outcome r = shadecheck("run '" + path + "'");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find(path + ":3: syntax error"), std::string::npos) << r.out;
}

TEST(Cli, ShaderThatDoesNotCompileExits2WithTheDriverLog) {
  TempDir dir;
  std::string vert = shadecheck::testing::kCubeVert;
  vert.replace(vert.find("max(dot"), 7, "max(dto");
  dir.write("cube.vert", vert);
  dir.write("cube.frag", shadecheck::testing::kCubeFrag);
  const std::string path = dir.write("case.toml", shadecheck::testing::case_text());
  const Outcome r = shadecheck("run '" + path + "' --target rgba8");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("COMPILE-ERROR   t.cube[rgba8]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(dir.str() + "/cube.vert:11:"), std::string::npos) << r.out;  // the driver's log, our file
  EXPECT_NE(r.out.find("dto"), std::string::npos) << r.out;
}

// A two-light case given to a single-light profile's shader: not-applicable with the reason (it
// read as the case's error before; the renderer's own check of what a case cannot supply is
// RendererTest.UniformTheCaseCannotSupplyIsAnErrorOfTheCase)
TEST(Cli, ATwoLightCaseIsNotApplicableToASingleLightProfile) {
  TempDir dir;
  std::string vert = shadecheck::testing::kCubeVert;
  vert.replace(vert.find("uniform vec3 u_LightDirection;"), 30,
               "uniform vec3 u_LightDirection;\nuniform vec3 u_EyePosition;");
  vert.replace(vert.find("v_Color = vec4("), 15, "v_Color = vec4(u_EyePosition * 0.0 + ");
  dir.write("cube.vert", vert);
  dir.write("cube.frag", shadecheck::testing::kCubeFrag);
  // A two-light case: u_LightColor cannot describe it
  const std::string path = dir.write(
      "case.toml", shadecheck::testing::case_text() +
                       "\n[[light]]\ntype = \"directional\"\ndirection = [0, 1, 0]\ndiffuse = [0.5, 0.5, 0.5]\n");
  const Outcome r = shadecheck("run '" + path + "' --target rgba8");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("profile webgl-guide takes single-light cases in this shader (it declares no array of lights); the case has 2 lights"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("cannot supply"), std::string::npos) << r.out;
}

TEST(Cli, NoUsableOsMesaExits2) {
  const Outcome r = shadecheck("run '" + kCases + "/seed'", "SHADECHECK_OSMESA_LIBRARY=/nonexistent/libOSMesa.so.8");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("shadecheck: osmesa: cannot load /nonexistent/libOSMesa.so.8"), std::string::npos) << r.out;
}

TEST(Cli, AFilterThatMatchesNothingExits2) {
  const Outcome r = shadecheck("run '" + kCases + "' --filter 'seed.lighted_cueb'");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("matches --filter 'seed.lighted_cueb'"), std::string::npos) << r.out;
}

TEST(Cli, FilterRunsOnlyMatchingCases) {
  const Outcome r = shadecheck("run '" + kCases + "' --filter 'seed.*' --no-images --target rgba8");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("Summary: 2 pass, 0 warn, 0 fail"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("sphere."), std::string::npos) << r.out;
}

TEST(Cli, UnknownOptionExits2) {
  const Outcome r = shadecheck("run --frobnicate");
  EXPECT_EQ(r.rc, 2) << r.out;
}

}  // namespace

namespace {
// A shader for a point light given a case with a directional one (and the reverse) is
// not-applicable, with the reason: not a case-error, which would blame the teacher
TEST(Cli, ALightKindTheShaderCannotTakeIsNotApplicable) {
  shadecheck::testing::TempDir dir;
  const std::string corpus = kCases + "/../tests/data/corpus";
  const std::string a = dir.write(
      "a.toml", "[assignment]\ntitle = \"kinds\"\nprofile = \"webgl-guide\"\ncases_dir = \"" + kCases +
                    "\"\n[[case]]\nname = \"sphere.diffuse_per_fragment\"\npoints = 1\n"
                    "[[case]]\nname = \"books.guide_point_lighted_sphere_per_fragment\"\npoints = 1\n");
  const Outcome point = shadecheck("grade --assignment '" + a + "' '" + corpus + "/guide-ch08-point-per-fragment/good_book' --out '" +
                                   dir.str() + "/g1' --no-images");
  EXPECT_EQ(point.rc, 0) << point.out;
  EXPECT_NE(point.out.find("not-applicable sphere.diffuse_per_fragment"), std::string::npos) << point.out;
  EXPECT_NE(point.out.find("the shader takes a point light (u_LightPosition) and the case's light is directional"),
            std::string::npos)
      << point.out;
  EXPECT_NE(point.out.find("pass           books.guide_point_lighted_sphere_per_fragment"), std::string::npos) << point.out;
  EXPECT_EQ(point.out.find("case-error"), std::string::npos) << point.out;
  const Outcome directional = shadecheck("grade --assignment '" + a + "' '" + corpus +
                                         "/guide-ch08-directional-per-vertex/good_book' --out '" + dir.str() + "/g2' --no-images");
  EXPECT_NE(directional.out.find("the shader takes a directional light (u_LightDirection) and the case's light is a point light"),
            std::string::npos)
      << directional.out;
  EXPECT_EQ(directional.out.find("case-error"), std::string::npos) << directional.out;
}
}  // namespace

namespace {
// `check`: a developer's own shader pair over the library, through a built-in profile or a
// profile file; passes where right, fails where wrong, bad input is exit 2 with the file
TEST(Cli, CheckRunsOwnShadersOverTheCasesTheyCanExpress) {
  const std::string corpus = kCases + "/../tests/data/corpus/guide-phong-point-per-fragment";
  const std::string model = " --profile webgl-guide --specular phong --frequency per-fragment --filter 'sphere.*point*'";
  const Outcome good = shadecheck("check '" + corpus + "/good_lab/shader.vert' '" + corpus + "/good_lab/shader.frag'" + model +
                                  " --cases '" + kCases + "'");
  EXPECT_EQ(good.rc, 0) << good.out;
  EXPECT_NE(good.out.find("pass            sphere.phong_point_per_fragment"), std::string::npos) << good.out;
  EXPECT_NE(good.out.find("Check: "), std::string::npos) << good.out;
  EXPECT_NE(good.out.find(" 0 fail,"), std::string::npos) << good.out;
  const Outcome wrong = shadecheck("check '" + corpus + "/wrong_view_reversed/shader.vert' '" + corpus +
                                   "/wrong_view_reversed/shader.frag'" + model + " --cases '" + kCases + "'");
  EXPECT_EQ(wrong.rc, 1) << wrong.out;
  EXPECT_NE(wrong.out.find("fail            sphere.phong_point_per_fragment"), std::string::npos) << wrong.out;
  // A user profile from its file: the course's own names
  const std::string data = kCases + "/../tests/data/grading";
  const Outcome course = shadecheck("check '" + data + "/course_submissions/good_course_names/lab8.vert' '" + data +
                                    "/course_submissions/good_course_names/lab8.frag' --profile '" + data +
                                    "/course_profile.toml' --specular phong --frequency per-fragment --filter "
                                    "'sphere.phong_point_per_fragment' --cases '" + kCases + "'");
  EXPECT_EQ(course.rc, 0) << course.out;
  EXPECT_NE(course.out.find("pass            sphere.phong_point_per_fragment"), std::string::npos) << course.out;
  // Bad input
  const Outcome missing = shadecheck("check /nonexistent.vert '" + corpus + "/good_lab/shader.frag'");
  EXPECT_EQ(missing.rc, 2) << missing.out;
  EXPECT_NE(missing.out.find("/nonexistent.vert: no such shader file"), std::string::npos) << missing.out;
  shadecheck::testing::TempDir dir;
  const std::string broken = dir.write("broken.frag", "precision highp float;\nvoid main() { gl_FragColor = oops; }\n");
  const Outcome bad = shadecheck("check '" + corpus + "/good_lab/shader.vert' '" + broken + "' --profile webgl-guide --cases '" +
                                 kCases + "/seed'");
  EXPECT_EQ(bad.rc, 2) << bad.out;
  EXPECT_NE(bad.out.find("broken.frag:2"), std::string::npos) << bad.out;
  const Outcome noprof = shadecheck("check '" + corpus + "/good_lab/shader.vert' '" + broken + "' --profile nosuch");
  EXPECT_EQ(noprof.rc, 2) << noprof.out;
  EXPECT_NE(noprof.out.find("nosuch: neither a built-in profile"), std::string::npos) << noprof.out;
}
}  // namespace

namespace {
// A profile's [pin]: the mode uniform set to the exercise graded; pinned to the wrong exercise,
// the same shader fails
TEST(Cli, PinnedModeUniformsChooseWhatTheShaderDraws) {
  const std::string d = kCases + "/../tests/data/profiles/modes";
  const std::string shaders = " '" + d + "/modes.vert' '" + d + "/modes.frag' --frequency per-vertex --filter 'seed.*' --cases '" +
                              kCases + "'";
  const Outcome lit = shadecheck("check" + shaders + " --profile '" + d + "/modes_profile.toml'");
  EXPECT_EQ(lit.rc, 0) << lit.out;
  EXPECT_NE(lit.out.find("pass            seed.lighted_cube_ambient"), std::string::npos) << lit.out;
  const Outcome flat = shadecheck("check" + shaders + " --profile '" + d + "/modes_flat_profile.toml'");
  EXPECT_EQ(flat.rc, 1) << flat.out;
  EXPECT_NE(flat.out.find("fail            seed.lighted_cube_ambient"), std::string::npos) << flat.out;
}
}  // namespace

namespace {
// The Guide's chapter 7 matrices apart (u_ViewMatrix, u_ProjMatrix): a shader that builds its
// MVP itself passes; the same with model and view swapped fails
TEST(Cli, ChapterSevenMatricesApartBuildTheMvpInTheShader) {
  const std::string d = kCases + "/../tests/data/profiles/ch07";
  const std::string rest = " '" + d + "/lighted_cube.frag' --profile webgl-guide --filter 'books.guide_lighted_translated_rotated_cube' "
                           "--cases '" + kCases + "'";
  const Outcome good = shadecheck("check '" + d + "/lighted_cube.vert'" + rest);
  EXPECT_EQ(good.rc, 0) << good.out;
  EXPECT_NE(good.out.find("pass            books.guide_lighted_translated_rotated_cube"), std::string::npos) << good.out;
  const Outcome wrong = shadecheck("check '" + d + "/wrong_order.vert'" + rest);
  EXPECT_EQ(wrong.rc, 1) << wrong.out;
}
}  // namespace

namespace {
// The reference cache: a second run of unchanged cases takes its expected images from it, with
// the same verdicts and image hashes; a corrupt entry and a foreign one are ignored with a note
// and recomputed; --no-cache and --no-history use none
TEST(Cli, TheReferenceCacheServesASecondRunAndNeverTrustsABadEntry) {
  TempDir dir;
  const std::string hist = dir.str() + "/h/history.db", cache = dir.str() + "/h/reference-cache";
  const std::string run = "run '" + kCases + "/seed' --history '" + hist + "' --target rgba8";
  const Outcome first = shadecheck(run + " --out '" + dir.str() + "/a' --images all");
  ASSERT_EQ(first.rc, 0) << first.out;
  EXPECT_EQ(first.out.find("from the reference cache"), std::string::npos) << first.out;
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(cache)) entries.push_back(e.path());
  ASSERT_EQ(entries.size(), 2u);
  const Outcome second = shadecheck(run + " --out '" + dir.str() + "/b' --images all");
  ASSERT_EQ(second.rc, 0) << second.out;
  EXPECT_NE(second.out.find("(2 expected images from the reference cache)"), std::string::npos) << second.out;
  const nlohmann::json a = nlohmann::json::parse(read(dir.str() + "/a/results.json"));
  const nlohmann::json b = nlohmann::json::parse(read(dir.str() + "/b/results.json"));
  ASSERT_EQ(a["results"].size(), b["results"].size());
  for (std::size_t i = 0; i < a["results"].size(); ++i) {
    EXPECT_EQ(a["results"][i]["verdict"], b["results"][i]["verdict"]);
    EXPECT_EQ(a["results"][i]["image_hash"], b["results"][i]["image_hash"]);
    EXPECT_EQ(a["results"][i]["metrics"].dump(), b["results"][i]["metrics"].dump());
  }
  EXPECT_EQ(b["results"][0]["reference_cached"], true);
  // The images of the second run (its expected images read from the cache, their background
  // written only for the images) are the first's, byte for byte
  std::size_t images = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir.str() + "/a")) {
    const std::string ext = e.path().extension().string();
    if (ext != ".png" && ext != ".exr") continue;
    const fs::path other = fs::path(dir.str() + "/b") / fs::relative(e.path(), dir.str() + "/a");
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_TRUE(read(e.path().string()) == read(other.string())) << other;
    ++images;
  }
  EXPECT_GE(images, 8u);
  // One entry corrupted (a byte of its data flipped), the other replaced by the first's
  std::string bytes = read(entries[0].string());
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
  dir.write("h/reference-cache/" + entries[0].filename().string(), bytes);
  fs::copy_file(entries[0], entries[1], fs::copy_options::overwrite_existing);
  const Outcome third = shadecheck(run);
  EXPECT_EQ(third.rc, 0) << third.out;
  EXPECT_NE(third.out.find("ignored (its key is another's)"), std::string::npos) << third.out;
  EXPECT_NE(third.out.find("ignored (its checksum does not match)"), std::string::npos) << third.out;
  EXPECT_EQ(third.out.find("from the reference cache"), std::string::npos) << third.out;
  // Recomputed and stored again: the next run takes both from the cache
  const Outcome fourth = shadecheck(run);
  EXPECT_NE(fourth.out.find("(2 expected images from the reference cache)"), std::string::npos) << fourth.out;
  const Outcome none = shadecheck(run + " --no-cache");
  EXPECT_EQ(none.out.find("from the reference cache"), std::string::npos) << none.out;
}
}  // namespace
