// `shadecheck run --backend browser`: the library drawn through WebGL 2 in headless Chromium, a GL
// independent of Mesa's (ANGLE on SwiftShader), judged against the same reference; and what goes
// wrong there: a shader WebGL refuses, a shader that never ends, no browser at all.
#include <gtest/gtest.h>

#include <dirent.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "test_util.h"

namespace {

using shadecheck::testing::Outcome;
using shadecheck::testing::read;
using shadecheck::testing::shadecheck;
using shadecheck::testing::TempDir;

const std::string kCases = std::string(SHADECHECK_SOURCE_DIR) + "/cases";

// Processes whose environment carries `needle` (the test's own TMPDIR: the browsers it started)
int processes_with(const std::string& needle) {
  int n = 0;
  DIR* proc = opendir("/proc");
  if (!proc) return -1;
  while (const dirent* e = readdir(proc)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    const std::string env = read(std::string("/proc/") + e->d_name + "/environ");
    if (env.find(needle) != std::string::npos) ++n;
  }
  closedir(proc);
  return n;
}

nlohmann::json results(const TempDir& dir) { return nlohmann::json::parse(read(dir.str() + "/out/results.json")); }

// The seed's cubes and a per-fragment Phong sphere with the mutants that name them, on both
// targets. The sphere's exponent off by one is the mutant that a reference blind to
// SwiftShader's 4-bit vertex snap lets through (its bands must then allow any interpolation a
// 1/32-pixel move of each vertex gives); with the snap modelled, it is caught.
TEST(BrowserBackend, GoldenCasesPassAndEveryMutantIsCaughtOnSwiftShader) {
  TempDir dir;
  const Outcome r = shadecheck("run '" + kCases + "/seed' '" + kCases + "/sphere/phong_directional.toml' '" + kCases +
                               "/mutants' --backend browser --no-history --out '" + dir.str() + "/out'");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("| browser (WebGL 2 (HeadlessChrome/"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("SwiftShader"), std::string::npos) << r.out;
  const nlohmann::json j = results(dir);
  int own = 0, mutant_runs = 0;
  std::set<std::string> mutants;
  for (const auto& x : j["results"]) {
    const std::string id = x["id"];
    const std::size_t at = id.find('@');
    if (at == std::string::npos) {
      ++own;
      EXPECT_EQ(x["verdict"], "pass") << id << ": " << x["reason"];
    } else {
      ++mutant_runs;
      mutants.insert(id.substr(at + 1, id.find('[') - at - 1));
    }
  }
  EXPECT_EQ(own, 6);  // three cases, two targets
  EXPECT_GE(mutants.size(), 4u);
  EXPECT_TRUE(mutants.count("mutants.shininess_off_by_one")) << r.out;
  EXPECT_GE(mutant_runs, 8);
  for (const auto& m : j["mutants"]) {
    if (m["runs"].get<int>() > 0) {
      EXPECT_TRUE(m["caught"].get<bool>()) << m["name"] << " escaped on WebGL";
    }
  }
  EXPECT_NE(r.out.find("mutation score 100%"), std::string::npos) << r.out;
}

TEST(BrowserBackend, GoldenCasesPassOnAngleOverMesasEgl) {
  TempDir dir;
  const Outcome r = shadecheck("run '" + kCases + "/seed' --backend browser --browser-gl egl --no-history --out '" + dir.str() +
                               "/out'");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("llvmpipe"), std::string::npos) << r.out;
  const nlohmann::json j = results(dir);
  EXPECT_EQ(j["results"].size(), 4u);
  for (const auto& x : j["results"]) EXPECT_EQ(x["verdict"], "pass") << x["id"] << ": " << x["reason"];
}

// A shader that WebGL's compiler (ANGLE's, ESSL's rules) refuses: the verdict names the file and
// the line, and the other cases are judged
TEST(BrowserBackend, AShaderWebGlRefusesIsACompileErrorAtItsFileAndLine) {
  TempDir dir;
  dir.write("cases/cube.vert", shadecheck::testing::kCubeVert);
  dir.write("cases/cube.frag", shadecheck::testing::kCubeFrag);
  // ESSL converts no int to float implicitly
  dir.write("cases/bad.frag", "precision mediump float;\nvarying vec4 v_Color;\nvoid main() {\n  float k = 1;\n"
                              "  gl_FragColor = v_Color * k;\n}\n");
  std::string good = shadecheck::testing::case_text("cube.vert");
  dir.write("cases/good.toml", good);
  std::string bad = good;
  bad.replace(bad.find("t.cube"), 6, "t.bad");
  bad.replace(bad.find("\"cube.frag\""), 11, "\"bad.frag\"");
  dir.write("cases/bad.toml", bad);
  const Outcome r = shadecheck("run '" + dir.str() + "/cases' --backend browser --target rgba8 --no-history --out '" + dir.str() +
                               "/out'");
  EXPECT_EQ(r.rc, 2) << r.out;  // a shader that does not compile is bad input
  const nlohmann::json j = results(dir);
  ASSERT_EQ(j["results"].size(), 2u) << r.out;
  bool saw_bad = false, saw_good = false;
  for (const auto& x : j["results"]) {
    if (x["case"] == "t.bad") {
      saw_bad = true;
      EXPECT_EQ(x["verdict"], "compile-error") << x["reason"];
      EXPECT_NE(x["reason"].get<std::string>().find("bad.frag:4"), std::string::npos) << x["reason"];
    } else {
      saw_good = true;
      EXPECT_EQ(x["verdict"], "pass") << x["reason"];
    }
  }
  EXPECT_TRUE(saw_bad && saw_good) << r.out;
}

// A fragment shader that never ends: the run's worker is killed at --case-timeout, its browser
// with it, and the next case gets a fresh browser
TEST(BrowserBackend, ALoopingShaderTimesOutAndLeavesNoBrowserBehind) {
  TempDir dir;
  dir.write("cases/cube.vert", shadecheck::testing::kCubeVert);
  dir.write("cases/cube.frag", shadecheck::testing::kCubeFrag);
  dir.write("cases/loop.frag", shadecheck::testing::kLoopingFrag);
  std::string t = shadecheck::testing::case_text("cube.vert");
  for (const std::string name : {"t.a_before", "t.b_loops", "t.c_after"}) {
    std::string c = t;
    c.replace(c.find("t.cube"), 6, name);
    if (name == "t.b_loops") c.replace(c.find("\"cube.frag\""), 11, "\"loop.frag\"");
    dir.write("cases/" + name + ".toml", c);
  }
  const std::string tmp = dir.str() + "/tmp";
  std::filesystem::create_directories(tmp);
  const auto t0 = std::chrono::steady_clock::now();
  const Outcome r = shadecheck("run '" + dir.str() + "/cases' --backend browser --target rgba8 --case-timeout 5 --no-history "
                               "--out '" + dir.str() + "/out'",
                               "TMPDIR='" + tmp + "'");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("PASS            t.a_before[rgba8]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("TIMEOUT         t.b_loops[rgba8]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PASS            t.c_after[rgba8]"), std::string::npos) << r.out;
  EXPECT_LT(seconds, 90.0);
  // Chromium's helpers may take a moment to notice their browser is gone
  int left = 0;
  for (int i = 0; i < 50 && (left = processes_with("TMPDIR=" + tmp)) > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(left, 0) << "browser processes left behind";
}

TEST(BrowserBackend, NoBrowserIsExitCode2WithThePackagesName) {
  TempDir dir;
  const Outcome r = shadecheck("run '" + kCases + "/seed' --backend browser --chromium /nonexistent/chromium --no-history --out '" +
                               dir.str() + "/out'");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("chromium-headless-shell"), std::string::npos) << r.out;
  const Outcome p = shadecheck("run '" + kCases + "/seed' --backend browser --no-history --out '" + dir.str() + "/out2'",
                               "PATH=/nonexistent");
  EXPECT_EQ(p.rc, 2) << p.out;
  EXPECT_NE(p.out.find("apt-get install chromium-headless-shell"), std::string::npos) << p.out;
  const Outcome a = shadecheck("run '" + kCases + "/seed' --backend browser --api gles3 --no-history");
  EXPECT_EQ(a.rc, 2) << a.out;
  EXPECT_NE(a.out.find("always draws through WebGL 2"), std::string::npos) << a.out;
}

}  // namespace
