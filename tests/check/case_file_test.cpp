// Case files: every error names the file and the line, with the exact message.
#include <gtest/gtest.h>

#include "shadecheck/case_file.h"
#include "test_util.h"

namespace shadecheck {
namespace {

using testing::case_text;
using testing::TempDir;

std::string load_error(const TempDir& dir, const std::string& text) {
  const std::string path = dir.write("case.toml", text);
  dir.write("cube.vert", testing::kCubeVert);
  dir.write("cube.frag", testing::kCubeFrag);
  Suite suite;
  try {
    load_file(path, suite);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    return msg.substr(msg.find("case.toml"));
  }
  return "no error";
}

TEST(CaseFile, LoadsTheSeedCube) {
  TempDir dir;
  dir.write("cube.vert", testing::kCubeVert);
  dir.write("cube.frag", testing::kCubeFrag);
  Suite suite;
  load_file(dir.write("case.toml", case_text()), suite);
  ASSERT_EQ(suite.cases.size(), 1u);
  const CaseSpec& c = suite.cases[0];
  EXPECT_EQ(c.name, "t.cube");
  EXPECT_EQ(c.scene.mesh.positions.size(), 24u);
  EXPECT_EQ(c.scene.width, 64);
  ASSERT_EQ(c.scene.lights.size(), 1u);
  EXPECT_NEAR(glm::length(c.scene.lights[0].direction), 1.0, 1e-15);  // normalised on load
  EXPECT_TRUE(c.scene.material.base_from_vertex);
  EXPECT_EQ(c.tolerance(Target::rgba32f).fail, 1e-5);
  EXPECT_EQ(c.tolerance(Target::rgba8).fail, 1.0);
  EXPECT_EQ(c.file_hash.size(), 16u);
}

TEST(CaseFile, RejectsASyntaxErrorWithItsLine) {
  TempDir dir;
  EXPECT_EQ(load_error(dir, "[case]\nname = \"x\"\n\n[mesh\nkind = \"cube\"\n"),
            "case.toml:4: syntax error: Error while parsing table header: expected ']', saw '\\n'");
}

TEST(CaseFile, RejectsAnUnknownKeyWithItsLine) {
  TempDir dir;
  const std::string text = case_text("cube.vert", "lihgt = 3\n");
  EXPECT_EQ(load_error(dir, text),
            "case.toml:27: unknown key 'lihgt' in [[light]] (known keys: type, direction, position, ambient, "
            "diffuse, specular, attenuation)");
}

TEST(CaseFile, RejectsZeroAttenuation) {
  TempDir dir;
  const std::string text = case_text() + "\n[lighting]\nattenuation = [0, 0, 0]\n";
  EXPECT_EQ(load_error(dir, text),
            "case.toml:29: 'attenuation' a = b = c = 0 makes 1/(a + b d + c d^2) infinite at every distance");
}

TEST(CaseFile, RejectsNonFiniteParameters) {
  TempDir dir;
  std::string text = case_text();
  text.replace(text.find("[0.5, 3.0, 4.0]"), 15, "[0.5, nan, 4.0]");
  EXPECT_EQ(load_error(dir, text), "case.toml:25: 'direction' is nan: parameters must be finite");
}

TEST(CaseFile, RejectsAMissingShaderFile) {
  TempDir dir;
  const std::string msg = load_error(dir, case_text("nothere.vert"));
  EXPECT_EQ(msg.rfind("case.toml:6: cannot read shader 'nothere.vert' (", 0), 0u) << msg;
  EXPECT_EQ(msg.substr(msg.size() - 15), "): no such file") << msg;
}

TEST(CaseFile, RejectsAMissingTable) {
  TempDir dir;
  std::string text = case_text();
  text.erase(text.find("[camera]"), std::string("[camera]\neye = [3.0, 3.0, 7.0]\n\n").size());
  EXPECT_EQ(load_error(dir, text), "case.toml:1: missing table [camera]");
}

TEST(CaseFile, RejectsAnUnknownProfile) {
  TempDir dir;
  std::string text = case_text();
  text.replace(text.find("webgl-guide"), 11, "webgl");
  EXPECT_EQ(load_error(dir, text), "case.toml:5: unknown profile 'webgl' (known: webgl-guide, icg, learnopengl, native)");
}

TEST(CaseFile, RejectsAColourOutOfRange) {
  TempDir dir;
  std::string text = case_text();
  text.replace(text.find("color = [1.0, 0.0, 0.0]"), 23, "color = [1.5, 0.0, 0.0]");
  EXPECT_EQ(load_error(dir, text), "case.toml:15: 'color' channels must lie in [0, 1]");
}

TEST(CaseFile, AMissingFileIsAnInputError) {
  Suite suite;
  try {
    load_file("/nonexistent/case.toml", suite);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/case.toml: no such case file");
  }
}

TEST(CaseFile, GlobMatchesCaseNames) {
  EXPECT_TRUE(glob_match("seed.*", "seed.lighted_cube"));
  EXPECT_TRUE(glob_match("*cube*", "seed.lighted_cube_ambient"));
  EXPECT_FALSE(glob_match("seed.*", "cube.x"));
  EXPECT_TRUE(glob_match("seed.lighted_cub?", "seed.lighted_cube"));
}

}  // namespace
}  // namespace shadecheck
