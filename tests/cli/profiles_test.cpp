// Shaders as people write them beyond the two books (issue 16): LearnOpenGL's struct uniforms and
// arrays of structs, an engine's std140 uniform blocks through a user profile, and the realistic
// profile files of docs/profiles.md, each grading a correct and a wrong shader.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "test_util.h"

namespace {

namespace fs = std::filesystem;
using shadecheck::testing::Outcome;
using shadecheck::testing::read;
using shadecheck::testing::shadecheck;
using shadecheck::testing::TempDir;

const std::string kSource = SHADECHECK_SOURCE_DIR;
const std::string kCases = kSource + "/cases";

// `check`'s verdict per case name
std::map<std::string, std::string> verdicts(const std::string& out) {
  std::map<std::string, std::string> v;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string verdict, name;
    if (words >> verdict >> name && name.find('.') != std::string::npos && line.rfind("Check:", 0) != 0) v[name] = verdict;
  }
  return v;
}
// The cases of a verdict, except those whose name has `except` (the two-sided cases fail every
// one-sided shader: the lighting is the shader's)
std::vector<std::string> with(const std::map<std::string, std::string>& v, const std::string& verdict,
                              const std::string& except = "two_sided") {
  std::vector<std::string> out;
  for (const auto& [name, x] : v)
    if (x == verdict && name.find(except) == std::string::npos) out.push_back(name);
  return out;
}
std::string check(const std::string& dir, const std::string& vs, const std::string& fs, const std::string& args) {
  const Outcome r = shadecheck("check '" + dir + "/" + vs + "' '" + dir + "/" + fs + "' " + args + " --cases '" + kCases + "'");
  EXPECT_NE(r.rc, 2) << r.out;
  return r.out;
}

TEST(Profiles, LearnOpenGLShadersPassWhatTheyCanExpressAndOneMistakeFails) {
  const std::string d = kSource + "/tests/data/profiles/learnopengl";
  const std::string lopengl = "--profile learnopengl --frequency per-fragment --specular phong";
  // Materials (struct Material, struct Light): with the ungated specular declared, every case it
  // can express passes but the two-sided ones; judged by the lecture's gate, the unlit side's
  // highlights fail it
  const auto materials = verdicts(check(d, "materials.vert", "materials.frag", lopengl + " --specular-gate none"));
  EXPECT_GE(with(materials, "pass").size(), 15u);
  EXPECT_EQ(with(materials, "fail"), std::vector<std::string>{});
  EXPECT_EQ(materials.at("books.learnopengl_materials"), "pass");
  EXPECT_EQ(materials.at("sphere.backlit_point_no_distance_term"), "pass");
  const auto gated = verdicts(check(d, "materials.vert", "materials.frag", lopengl));
  EXPECT_EQ(gated.at("sphere.backlit_point_no_distance_term"), "fail");
  EXPECT_EQ(gated.at("books.learnopengl_materials"), "pass");  // the case declares its gate itself
  // One typical mistake each
  const auto reflect = verdicts(check(d, "materials.vert", "wrong_reflect_sign.frag", lopengl + " --specular-gate none"));
  EXPECT_EQ(reflect.at("books.learnopengl_materials"), "fail");
  const auto by_model = verdicts(check(d, "wrong_normal_by_model.vert", "materials.frag", lopengl + " --specular-gate none"));
  EXPECT_EQ(by_model.at("cube.nonuniform_scale_per_fragment"), "fail");
  // Several point lights, an array of structs with a distance term of each light's own
  const auto multi = verdicts(check(d, "materials.vert", "multiple_lights.frag", lopengl + " --specular-gate none"));
  EXPECT_EQ(multi.at("books.learnopengl_multiple_point_lights"), "pass");
  EXPECT_EQ(multi.at("torus.blinn_two_lights_attenuated"), "pass");
  EXPECT_GE(with(multi, "pass").size(), 8u);
  EXPECT_EQ(with(multi, "fail"), std::vector<std::string>{});
  EXPECT_NE(multi.at("torus.eight_lights").find("not-applicable"), std::string::npos);  // 8 lights, an array of 4
  for (const char* wrong : {"wrong_specular_not_attenuated.frag", "wrong_linear_distance.frag"}) {
    const auto w = verdicts(check(d, "materials.vert", wrong, lopengl + " --specular-gate none"));
    EXPECT_EQ(w.at("books.learnopengl_multiple_point_lights"), "fail") << wrong;
  }
  // The chapter's whole shape: a directional light apart (dirLight) beside the array of point
  // lights; each of the case's lights goes where it belongs, the missing ones dark
  const auto both = verdicts(check(d, "materials.vert", "multiple_lights_dir.frag", lopengl + " --specular-gate none"));
  EXPECT_EQ(both.at("books.learnopengl_multiple_lights"), "pass");
  EXPECT_EQ(both.at("books.learnopengl_multiple_point_lights"), "pass");  // dirLight dark
  EXPECT_EQ(both.at("sphere.specular_only_blinn"), "pass");              // pointLights dark
  EXPECT_EQ(with(both, "fail"), std::vector<std::string>{});
  EXPECT_GE(with(both, "pass").size(), 20u);
  const auto dir_wrong = verdicts(check(d, "materials.vert", "wrong_dir_light_negated.frag", lopengl + " --specular-gate none"));
  EXPECT_EQ(dir_wrong.at("books.learnopengl_multiple_lights"), "fail");
  EXPECT_EQ(dir_wrong.at("books.learnopengl_multiple_point_lights"), "pass");  // no directional light there
  // Basic Lighting: the tutorial's strengths are the shader's constants, graded by the ready
  // assignment that says so
  TempDir dir;
  const Outcome basic = shadecheck("grade --assignment '" + kSource + "/assignments/learnopengl-basic-lighting.toml' '" + d +
                                   "/basic_submissions' --out '" + dir.str() + "'");
  ASSERT_EQ(basic.rc, 0) << basic.out;
  const nlohmann::json good = nlohmann::json::parse(read(dir.str() + "/good_basic/grade.json"));
  EXPECT_EQ(good["score"], good["max_score"]) << good.dump(2);
  const nlohmann::json bad = nlohmann::json::parse(read(dir.str() + "/wrong_light_negated/grade.json"));
  EXPECT_EQ(bad["score"].get<double>(), 0.0) << bad.dump(2);
  EXPECT_EQ(bad["cases"][0]["mistake_names"][0], "light_negated") << bad.dump(2);
}

TEST(Profiles, AUniformBlockShaderPassesThroughAUserProfile) {
  const std::string d = kSource + "/tests/data/profiles/ubo";
  const std::string args = "--profile '" + d + "/engine_profile.toml' --frequency per-fragment --specular phong";
  const auto good = verdicts(check(d, "forward.vert", "forward.frag", args));
  EXPECT_GE(with(good, "pass").size(), 60u);
  EXPECT_EQ(with(good, "fail"), std::vector<std::string>{});
  EXPECT_EQ(good.at("sphere.coloured_lights"), "pass");  // three lights of the array, the fourth dark
  EXPECT_EQ(good.at("cube.two_lights"), "pass");
  EXPECT_NE(good.at("torus.eight_lights").find("not-applicable"), std::string::npos);
  const auto wrong = verdicts(check(d, "forward.vert", "wrong_ungated.frag", args));
  EXPECT_EQ(wrong.at("sphere.backlit_rim"), "fail");
}

// docs/profiles.md's profile files (docs/examples/profiles/): each grades its correct shader to
// full marks and its wrong one to fewer, naming the mistake where the catalogue has it
TEST(Profiles, TheDocsProfileExamplesGradeACorrectAndAWrongShaderRight) {
  TempDir dir;
  int examples = 0;
  for (const auto& e : fs::directory_iterator(kSource + "/docs/examples/profiles")) {
    ++examples;
    const std::string name = e.path().filename().string(), out = dir.str() + "/" + name;
    const Outcome r = shadecheck("grade --assignment '" + e.path().string() + "/assignment.toml' '" + e.path().string() +
                                 "/submissions' --out '" + out + "'");
    ASSERT_EQ(r.rc, 0) << name << "\n" << r.out;
    for (const auto& s : fs::directory_iterator(e.path() / "submissions")) {
      const std::string sub = s.path().filename().string();
      const nlohmann::json g = nlohmann::json::parse(read(out + "/" + sub + "/grade.json"));
      if (sub.rfind("good_", 0) == 0) {
        EXPECT_EQ(g["score"], g["max_score"]) << name << "/" << sub << "\n" << g.dump(2);
      } else {
        EXPECT_LT(g["score"].get<double>(), g["max_score"].get<double>()) << name << "/" << sub;
        const std::string made = sub.substr(6);
        if (made != "model_view_swapped") {  // a mistake the catalogue has: named
          const auto& names = g["cases"][0]["mistake_names"];
          EXPECT_NE(std::find(names.begin(), names.end(), made), names.end()) << name << "/" << sub << ": " << names.dump();
        }
      }
    }
  }
  EXPECT_EQ(examples, 3);
}

}  // namespace
