// Hostile input at the loaders' edges (issue: nothing a case, a submission or a fault does loses a
// result, escapes --out, or kills the batch). Each test reproduces a defect found before the fix:
// a crash, an out-of-bounds read, a path outside the output folder, a silent default.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "shadecheck/case_file.h"
#include "shadecheck/errors.h"
#include "shadecheck/grade.h"
#include "shadecheck/safety.h"
#include "shadecheck/submission.h"
#include "test_util.h"

namespace shadecheck {
namespace {

using testing::case_text;
using testing::TempDir;
namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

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

TEST(Safety, OutputPathsStayUnderTheOutputFolder) {
  EXPECT_EQ(confined_path("out", "seed.cube/rgba8"), "out/seed.cube/rgba8");
  for (const char* bad : {"..", "../x", "a/../../x", "/etc/passwd", "a//b", "./a", ""})
    EXPECT_NE(error_of([&] { confined_path("out", bad); }).find("refusing to write"), std::string::npos) << bad;
  EXPECT_NE(error_of([&] { confined_path("out", std::string(300, 'a')); }).find("longer than 255 bytes"), std::string::npos);
  EXPECT_NE(error_of([&] { confined_path("out", std::string("a\0b", 3)); }).find("NUL"), std::string::npos);
}

TEST(Safety, SubmissionFolderNamesAreSafeAndUniqueInTheBatch) {
  std::set<std::string> taken{"gradebook.csv"};
  EXPECT_EQ(unique_folder_name("bob", taken), "bob");
  EXPECT_EQ(unique_folder_name("bob", taken), "bob-2");  // bob.js, bob.html, a folder bob: three rows
  EXPECT_EQ(unique_folder_name("bob", taken), "bob-3");
  EXPECT_EQ(unique_folder_name("..", taken), "_.");  // "...js" once wrote into the parent of --out
  EXPECT_EQ(unique_folder_name("", taken), "submission");
  EXPECT_EQ(unique_folder_name("a/b c\xff", taken), "a_b_c_");
  EXPECT_EQ(unique_folder_name("gradebook.csv", taken), "gradebook.csv-2");
}

TEST(Safety, TextIsMadeValidUtf8AndHarmlessOnATerminal) {
  EXPECT_EQ(utf8_clean("ok \xc3\xa9"), "ok \xc3\xa9");
  EXPECT_EQ(utf8_clean("bad \xff\xc0\xaf end"), "bad \xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD end");  // overlong '/' too
  EXPECT_EQ(terminal_safe("#error \x1b[2J\x1b]0;pwned\x07 x\n"), "#error \\x1b[2J\\x1b]0;pwned\\x07 x\n");
  EXPECT_EQ(terminal_safe("csi \xc2\x9b" "31m"), "csi \\u009b31m");
}

TEST(HostileSubmission, LongTagsAndLongWhitespaceDoNotOverflowTheStack) {
  // Before: std::regex's recursive matcher overflowed the stack on these (SIGSEGV, the batch lost)
  const std::string tag = "<script " + std::string(40000, 'a') + " type=\"x-shader/x-vertex\">void main(){}</script>";
  EXPECT_NE(error_of([&] { extract_shaders(tag, "page.html"); }).find("a vertex shader but no fragment shader"), std::string::npos);
  const std::string js = "var VSHADER_SOURCE =" + std::string(40000, ' ') + "'void main(){}';\nvar FSHADER_SOURCE = 'void main() { gl_FragColor = vec4(1.0); }';\n";
  const Extracted e = extract_shaders(js, "main.js");
  EXPECT_EQ(e.vertex.text, "void main(){}");
  EXPECT_EQ(e.fragment.text, "void main() { gl_FragColor = vec4(1.0); }");
  EXPECT_NE(error_of([&] { extract_shaders(std::string(1 << 20, '<'), "x.html"); }).find("no shaders"), std::string::npos);
}

TEST(HostileSubmission, ASymlinkedFileIsNeverFollowed) {
  TempDir dir;
  fs::create_directories(dir.str() + "/eve");
  ASSERT_EQ(symlink("/etc/passwd", (dir.str() + "/eve/shader.vert").c_str()), 0);
  dir.write("eve/shader.frag", "void main() {}\n");
  const std::string e = error_of([&] { load_submission(dir.str() + "/eve"); });
  EXPECT_NE(e.find("symbolic links are not followed: shader.vert"), std::string::npos) << e;
  EXPECT_EQ(e.find("root:"), std::string::npos);
  ASSERT_EQ(symlink("/etc/passwd", (dir.str() + "/mallory.js").c_str()), 0);
  EXPECT_NE(error_of([&] { load_submission(dir.str() + "/mallory.js"); }).find("a symbolic link"), std::string::npos);
  // A link inside a batch is listed, so that it gets a status of its own
  for (const char* who : {"ann", "ben"}) {
    dir.write(std::string(who) + "/shader.vert", "void main() { gl_Position = vec4(0.0); }\n");
    dir.write(std::string(who) + "/shader.frag", "void main() { gl_FragColor = vec4(1.0); }\n");
  }
  const std::vector<std::string> subs = list_submissions(dir.str());
  ASSERT_EQ(subs.size(), 4u);  // ann, ben, eve (no pair: its own status), the link
  EXPECT_EQ(fs::path(subs[3]).filename(), "mallory.js");
}

std::string assignment_error(const TempDir& dir, const std::string& body, const std::string& before = "") {
  const std::string path = dir.write("a.toml", before + "[assignment]\ntitle = \"t\"\n" + body);
  const std::string e = error_of([&] { load_assignment(path); });
  const auto at = e.find("a.toml");
  return at == std::string::npos ? e : e.substr(at);
}

TEST(HostileAssignment, EveryBadValueIsAnErrorWithItsLine) {
  TempDir dir;
  // Before: case = [1, 2] ended in SIGSEGV; points = "4" silently became 1 point
  EXPECT_EQ(assignment_error(dir, "", "case = [1, 2]\n"), "a.toml:1: an assignment needs [[case]] tables with 'name' and 'points'");
  EXPECT_EQ(assignment_error(dir, "[[case]]\nname = \"x\"\npoints = \"4\"\n"), "a.toml:5: 'points' must be a number");
  EXPECT_EQ(assignment_error(dir, "[[case]]\nname = \"x\"\npoints = -1\n"), "a.toml:5: 'points' must lie in [0, 1e6]");
  EXPECT_EQ(assignment_error(dir, "[[case]]\nname = 3\n"), "a.toml:4: 'name' must be a string");
  EXPECT_EQ(assignment_error(dir, "[[case]]\nname = \"x\"\npionts = 2\n"),
            "a.toml:5: unknown key 'pionts' in [[case]] (known keys: name, points)");
  const std::string mem = "'memory_mb' must lie in [1024, 1048576] MiB: a child needs about 1024 MiB of address space for "
                          "llvmpipe's context and code before any shader runs";
  for (const char* v : {"0", "-5", "512"})
    EXPECT_EQ(assignment_error(dir, std::string("memory_mb = ") + v + "\n[[case]]\nname = \"x\"\n"), "a.toml:3: " + mem) << v;
  EXPECT_EQ(assignment_error(dir, "memory_mb = inf\n[[case]]\nname = \"x\"\n"), "a.toml:3: 'memory_mb' must be finite");
  EXPECT_EQ(assignment_error(dir, "timeout = nan\n[[case]]\nname = \"x\"\n"), "a.toml:3: 'timeout' must be finite");
  EXPECT_EQ(assignment_error(dir, "timeout = 1e9\n[[case]]\nname = \"x\"\n"), "a.toml:3: 'timeout' must lie in (0, 3600] seconds");
  EXPECT_EQ(assignment_error(dir, "[[case]]\nname = \"x\"\npoints = 2.5\n"), "no error");
}

}  // namespace
}  // namespace shadecheck
