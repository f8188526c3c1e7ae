// Correct shaders that compute in eye space pass every hard case they can express, on both
// targets: the bands are built from what the profile uploads (eye-space inputs for icg), and a
// world-space shader may form its vectors relative to the eye.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "test_util.h"

namespace {

namespace fs = std::filesystem;
using shadecheck::testing::Outcome;
using shadecheck::testing::read;
using shadecheck::testing::shadecheck;
using shadecheck::testing::TempDir;

const std::string kCases = SHADECHECK_SOURCE_DIR "/cases";
const std::string kData = SHADECHECK_SOURCE_DIR "/tests/data/eye_space";

// Verdict per run id of a results.json
std::map<std::string, std::string> verdicts(const std::string& results) {
  std::map<std::string, std::string> out;
  const nlohmann::json j = nlohmann::json::parse(read(results));  // named: a temporary would dangle
  for (const auto& c : j["results"])
    out[c["id"].get<std::string>()] = c["verdict"].get<std::string>() + ": " + c["reason"].get<std::string>();
  return out;
}

// The icg profile hands the shader V M, its normal matrix and the light in eye space. An
// Angel-style per-fragment shader (tests/data/eye_space) on every top-level hard case but those
// the profile or the shader cannot express: several lights or none (icg has one light), two-sided
// and per-vertex lighting (the shader is one-sided, per fragment).
TEST(EyeSpace, AnIcgEyeSpaceShaderPassesEveryHardCaseItCanExpress) {
  TempDir t;
  const std::set<std::string> cannot = {"eight_lights_saturate", "global_ambient_alone", "back_face_two_sided",
                                        "quad_highlight_per_vertex"};
  int copied = 0;
  for (const auto& e : fs::directory_iterator(kCases + "/hard")) {
    if (e.path().extension() != ".toml" || cannot.count(e.path().stem().string())) continue;
    std::string s = read(e.path().string());
    s.replace(s.find("name = \"hard."), 13, "name = \"icg.");
    s.replace(s.find("\n[mesh]"), 7,
              "\n[shader]\nprofile = \"icg\"\nvertex = \"" + kData + "/icg_phong.vert\"\nfragment = \"" + kData +
                  "/icg_phong.frag\"\n\n[mesh]");
    if (const auto f = s.find("file = \"../meshes/"); f != std::string::npos) s.replace(f, 11, "file = \"" + kCases + "/");
    t.write("cases/" + e.path().filename().string(), s);
    ++copied;
  }
  ASSERT_GE(copied, 20);
  const Outcome r = shadecheck("run '" + t.str() + "/cases' --target all --no-images --no-history --out '" + t.str() + "/out'");
  EXPECT_EQ(r.rc, 0) << r.out;
  const auto v = verdicts(t.str() + "/out/results.json");
  EXPECT_EQ(v.size(), 2u * static_cast<std::size_t>(copied)) << r.out;
  for (const auto& [id, verdict] : v) {
    const bool ok = verdict.rfind("pass", 0) == 0 || verdict.rfind("undefined-only", 0) == 0;
    EXPECT_TRUE(ok) << id << " " << verdict;
  }
  EXPECT_TRUE(v.count("icg.light_very_near[rgba32f]"));  // failed when the bands were built in world space
  EXPECT_EQ(v.at("icg.light_very_near[rgba32f]").rfind("pass", 0), 0u) << v.at("icg.light_very_near[rgba32f]");
}

// The golden shaders, edited to form the view and light vectors relative to the eye
// ((L - e) - (p - e) for L - p): a correct world-space shader, so the "mutant" must survive every
// hard case; hard.light_very_near failed it on both targets before.
TEST(EyeSpace, AWorldSpaceShaderComputingRelativeToTheEyePassesEveryHardCase) {
  TempDir t;
  const std::string m = t.write("eye_relative.toml", R"([mutant]
name = "correct.eye_relative"
mistake = "none: the view and light vectors formed relative to the eye"
cases = ["hard.*"]

[[mutant.edit]]
find = "vec3 v = normalize(u_EyePosition - p);"
replace = "vec3 v = normalize(-(p - u_EyePosition));"

[[mutant.edit]]
find = "vec3 toLight = u_LightPosition[i].xyz - p;"
replace = "vec3 toLight = (u_LightPosition[i].xyz - u_EyePosition) - (p - u_EyePosition);"
)");
  const Outcome r = shadecheck("run '" + kCases + "/hard' '" + m + "' --target all --no-images --no-history --out '" + t.str() + "/out'");
  EXPECT_EQ(r.rc, 1) << r.out;  // a mutant that survives is an exit 1: here, the point
  int runs = 0;
  for (const auto& [id, verdict] : verdicts(t.str() + "/out/results.json")) {
    if (id.find("@correct.eye_relative") == std::string::npos) continue;
    ++runs;
    const bool ok = verdict.rfind("pass", 0) == 0 || verdict.rfind("undefined-only", 0) == 0;
    EXPECT_TRUE(ok) << id << " " << verdict;
  }
  EXPECT_GE(runs, 60);
  EXPECT_NE(r.out.find("MUTANT MISSED   correct.eye_relative"), std::string::npos) << r.out;
}

}  // namespace
