// The public C++ API as a user's GoogleTest test would use it.
#include <gtest/gtest.h>

#include "shadecheck/shadecheck.h"

namespace {

const std::string kCases = std::string(SHADECHECK_SOURCE_DIR) + "/cases";

TEST(Api, AConformingShaderPasses) {
  const auto r = shadecheck::check_shader(kCases + "/seed/lighted_cube.toml", kCases + "/seed/shaders/lighted_cube.vert",
                                          kCases + "/seed/shaders/lighted_cube.frag");
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.verdict, shadecheck::Verdict::pass);
}

TEST(Api, AWrongShaderFailsWithAReadableMessage) {
  const auto r = shadecheck::check_shader(kCases + "/seed/lighted_cube.toml", kCases + "/mutants/shaders/negated_light.vert",
                                          kCases + "/seed/shaders/lighted_cube.frag");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message.rfind("fail on seed.lighted_cube [rgba32f]: 21872 of 21872 pixels", 0), 0u) << r.message;
  EXPECT_NE(r.message.find("beyond the loose band"), std::string::npos) << r.message;
}

// A profile file, as `check --profile FILE` takes it; loaded once, used again
TEST(Api, AProfileFileServesAsTheProfile) {
  const std::string d = std::string(SHADECHECK_SOURCE_DIR) + "/tests/data/profiles/ubo";
  shadecheck::CheckOptions o;
  o.profile = d + "/engine_profile.toml";
  for (int i = 0; i < 2; ++i) {
    const auto r = shadecheck::check_shader(kCases + "/sphere/phong_directional.toml", d + "/forward.vert", d + "/forward.frag", o);
    EXPECT_TRUE(r.ok) << r.message;
  }
  const auto w = shadecheck::check_shader(kCases + "/sphere/backlit_rim.toml", d + "/forward.vert", d + "/wrong_ungated.frag", o);
  EXPECT_FALSE(w.ok) << w.message;
  o.profile = "/nonexistent/profile.toml";
  const auto bad = shadecheck::check_shader(kCases + "/sphere/phong_directional.toml", d + "/forward.vert", d + "/forward.frag", o);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.message.find("/nonexistent/profile.toml: neither a built-in profile"), std::string::npos) << bad.message;
}

TEST(Api, BadInputIsAResultNotAnException) {
  const auto r = shadecheck::check_shader(kCases + "/seed/lighted_cube.toml", "/nonexistent.vert", "/nonexistent.frag");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("/nonexistent.vert"), std::string::npos) << r.message;
}

}  // namespace
