// Hostile case files and meshes at the check layer's edges: each test reproduces a defect found
// before the fix (a crash, an out-of-bounds read, a name that escaped --out, a silent default).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "shadecheck/case_file.h"
#include "shadecheck/errors.h"
#include "test_util.h"

namespace shadecheck {
namespace {

using testing::error_of;

using testing::case_text;
using testing::TempDir;
namespace fs = std::filesystem;

std::string case_error(const TempDir& dir, const std::string& text) {
  dir.write("cube.vert", testing::kCubeVert);
  dir.write("cube.frag", testing::kCubeFrag);
  const std::string path = dir.write("case.toml", text);
  Suite suite;
  const std::string e = error_of([&] { load_file(path, suite); });
  const auto at = e.find("case.toml");
  return at == std::string::npos ? e : e.substr(at);
}

std::string with_name(const std::string& name) {
  std::string t = case_text();
  t.replace(t.find("t.cube"), 6, name);
  return t;
}

TEST(HostileCase, NamesOutsideTheDottedGrammarAreRefusedWithTheirLine) {
  TempDir dir;
  const std::string dotted = "case.toml:2: bad case 'name': a name is dotted segments: no empty segment (no leading, trailing or double dot)";
  EXPECT_EQ(case_error(dir, with_name("..")), dotted);  // once wrote images into the parent of --out
  EXPECT_EQ(case_error(dir, with_name("a..b")), dotted);
  EXPECT_EQ(case_error(dir, with_name(".hidden")), dotted);
  const std::string charset =
      "case.toml:2: bad case 'name': a name uses lowercase letters, digits, '_' and '-' in dot-separated segments (e.g. "
      "seed.lighted_cube)";
  EXPECT_EQ(case_error(dir, with_name("Seed.Cube")), charset);
  EXPECT_EQ(case_error(dir, with_name("a\\nb")), charset);  // a newline broke failures.csv as a baseline
  EXPECT_EQ(case_error(dir, with_name(std::string(200, 'a'))), "case.toml:2: bad case 'name': a name has at most 128 characters, not 200");
  EXPECT_EQ(case_error(dir, with_name("seed.lighted_cube-2")), "no error");
}

// A case may allow its tight band more than 4 first-order bounds only by saying why
TEST(HostileCase, BandRatioLimitNeedsAReasonAndASaneValue) {
  TempDir dir;
  const auto with = [](const std::string& keys) {
    std::string t = case_text();
    const auto at = t.find("\n", t.find("name = "));
    return t.insert(at + 1, keys);
  };
  EXPECT_EQ(case_error(dir, with("band_ratio_limit = 9.0\n")),
            "case.toml:3: 'band_ratio_limit' needs 'band_ratio_why': why the band may be that much wider");
  EXPECT_EQ(case_error(dir, with("band_ratio_limit = 0.5\nband_ratio_why = \"x\"\n")),
            "case.toml:3: 'band_ratio_limit' must be a number in [1, 1e6]");
  EXPECT_EQ(case_error(dir, with("band_ratio_why = \"x\"\n")), "case.toml:3: 'band_ratio_why' without 'band_ratio_limit'");
  EXPECT_EQ(case_error(dir, with("band_ratio_limit = 9.0\nband_ratio_why = \"eight lights\"\n")), "no error");
}

// The viewer is "local" or "infinite"; anything else names the key, the file and the line
TEST(HostileCase, ViewerIsLocalOrInfinite) {
  TempDir dir;
  std::string t = case_text();
  t.insert(t.find("eye = [3.0, 3.0, 7.0]\n") + 22, "viewer = \"near\"\n");
  const std::string e = case_error(dir, t);
  EXPECT_NE(e.find("case.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find("'viewer' must be one of local, infinite, not 'near'"), std::string::npos) << e;
  std::string ok = case_text();
  ok.insert(ok.find("eye = [3.0, 3.0, 7.0]\n") + 22, "viewer = \"infinite\"\n");
  EXPECT_EQ(case_error(dir, ok), "no error");
}

TEST(HostileCase, MutantNamesFollowTheSameGrammar) {
  TempDir dir;
  const std::string path = dir.write("m.toml", "[mutant]\nname = \"../../evil\"\nmistake = \"x\"\ncases = [\"*\"]\n");
  Suite suite;
  const std::string e = error_of([&] { load_file(path, suite); });
  EXPECT_EQ(e.substr(e.find("m.toml")), "m.toml:2: bad mutant 'name': a name is dotted segments: no empty segment (no leading, trailing or double dot)");
}

TEST(HostileCase, TargetsNamedTwiceAreRefused) {
  TempDir dir;
  std::string t = case_text();
  t.insert(t.find("\n\n[shader]"), "\ntargets = [\"rgba8\", \"rgba8\"]");
  EXPECT_EQ(case_error(dir, t), "case.toml:3: 'targets' names \"rgba8\" twice");
}

TEST(HostileCase, NegativeWarnAndHardFailAreRefused) {
  TempDir dir;
  for (const char* key : {"warn", "hard_fail"}) {
    const std::string t = case_text("cube.vert", std::string("\n[tolerance.rgba8]\nfail = 1.0\n") + key + " = -1.0\n");
    EXPECT_EQ(case_error(dir, t), "case.toml:28: thresholds ('fail', 'warn', 'hard_fail') must be >= 0 and 'fail_percent' within [0, 100]") << key;
  }
}

TEST(HostileCase, AnImageOverTheMemoryBudgetIsRefusedNamingTheEstimateAndTheLimit) {
  TempDir dir;
  setenv("SHADECHECK_MEMORY_MB", "100", 1);
  std::string t = case_text();
  t.replace(t.find("width = 64\nheight = 64"), 22, "width = 1024\nheight = 1024");
  const std::string e = case_error(dir, t);
  unsetenv("SHADECHECK_MEMORY_MB");
  EXPECT_EQ(e, "case.toml:9: [image] 1024 x 1024 needs about 0.3 GB for the reference and the comparison (320 bytes a pixel), over "
               "the memory budget of 0.1 GB (half of this machine's memory or address-space limit; SHADECHECK_MEMORY_MB sets it)");
  EXPECT_EQ(case_error(dir, t), "no error");  // the machine's own budget takes it
}

TEST(HostileCase, GeneratedMeshesAreBoundedInVertices) {
  TempDir dir;
  std::string t = case_text();
  t.replace(t.find("kind = \"cube\""), 13, "kind = \"sphere\"\nstacks = 4096\nslices = 4096");
  EXPECT_EQ(case_error(dir, t), "case.toml:13: a mesh of stacks x slices (4096 x 4096) has more than 4194304 vertices");
}

TEST(HostileObj, FaceIndicesOutOfRangeAreInputErrorsNotCrashes) {
  // Before: 19 of 1200 fuzzed meshes ended in SIGSEGV, a negative index read outside the array
  const std::string three = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_EQ(error_of([&] { parse_obj_text(three + "f 1 2 9\n", "m.obj"); }),
            "m.obj: mesh 'm.obj': shape '' has a face with vertex index 9 (1-based), but the file has 3 vertices");
  EXPECT_NE(error_of([&] { parse_obj_text(three + "f -1 -2 -7\n", "m.obj"); }).find("but the file has 3 vertices"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { parse_obj_text(three + "vn 0 0 1\nf 1//1 2//1 3//4\n", "m.obj"); }),
            "m.obj: mesh 'm.obj': shape '' has a face with normal index 4 (1-based), but the file has 1 normals");
  EXPECT_EQ(error_of([&] { parse_obj_text("v 0 0 1e999\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "m.obj"); }),
            "m.obj: mesh 'm.obj' has a vertex that is not finite");
  EXPECT_EQ(parse_obj_text(three + "f -3 -2 -1\n", "m.obj").indices.size(), 3u);  // relative indices stay valid
}

TEST(HostileCase, ALoopingLinkAmongTheCaseFilesIsNamedAndTheRestIsListed) {
  TempDir dir;
  dir.write("good.toml", "x");
  ASSERT_EQ(symlink("loop.toml", (dir.str() + "/loop.toml").c_str()), 0);
  std::vector<std::string> errors;
  const std::vector<std::string> files = list_case_files({dir.str()}, &errors);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(fs::path(files[0]).filename(), "good.toml");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("loop.toml: cannot read the case file: Too many levels of symbolic links"), std::string::npos) << errors[0];
}

}  // namespace
}  // namespace shadecheck
