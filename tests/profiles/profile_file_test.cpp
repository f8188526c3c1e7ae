// User profile files: every bad value is an error with its line (the parser is also fuzzed).
#include <gtest/gtest.h>

#include "shadecheck/errors.h"
#include "shadecheck/profile.h"
#include "test_util.h"

namespace shadecheck {
namespace {

using testing::error_of;

std::string parse_error(const std::string& text) {
  return error_of([&] { parse_profile_text("[profile]\nname = \"course\"\n[names]\nuLightCol = \"light_color\"\n" + text, "p.toml"); });
}

TEST(ProfileFile, AliasesNameTheProfilesOwnEntriesAndValuesHaveTheirTypes) {
  EXPECT_EQ(parse_error(""), "no error");
  EXPECT_EQ(parse_error("[aliases]\nuLightColour = \"uLightCol\"\n"), "no error");
  // Before: an alias to a name the profile does not have, or not a string, became an empty alias
  EXPECT_EQ(parse_error("[aliases]\nuLightColour = \"uLightColor\"\n"),
            "p.toml:6: alias 'uLightColour' must name one of the profile's [names]");
  EXPECT_EQ(parse_error("[aliases]\nuX = 3\n"), "p.toml:6: alias 'uX' must name one of the profile's [names]");
  EXPECT_EQ(error_of([] { parse_profile_text("aliases = 1\n[profile]\nname = \"c\"\n[names]\n", "p.toml"); }),
            "p.toml:1: 'aliases' must be a table of alias = \"name\"");
  EXPECT_EQ(error_of([] { parse_profile_text("[profile]\nname = 7\n[names]\n", "p.toml"); }), "p.toml:2: 'name' must be a string");
  EXPECT_EQ(error_of([] { load_profile_file("/nonexistent/p.toml"); }), "/nonexistent/p.toml: no such profile file");
}

// [pin]: mode uniforms set to the profile's value, typed by it; every bad value with its line
TEST(ProfileFile, PinnedUniformsTakeTheirTypeFromTheValue) {
  const Profile p = parse_profile_text("[profile]\nname = \"modes\"\n[names]\nuLightCol = \"light_color\"\n[pin]\n"
                                       "lightingType = 1\nu_lightOn = true\nu_gain = 0.5\nu_tint = [1, 0.5, 0.25]\n",
                                       "p.toml");
  const auto pin = [&](const char* name) -> const ProfileEntry& {
    const ProfileEntry* e = p.find(name);
    EXPECT_TRUE(e != nullptr) << name;
    static const ProfileEntry none{};
    return e ? *e : none;
  };
  EXPECT_EQ(pin("lightingType").quantity, Quantity::pinned);
  EXPECT_EQ(std::string(gl_type_name(pin("lightingType").gl_type)), "int");
  EXPECT_EQ(pin("lightingType").pin, std::vector<float>{1.0f});
  EXPECT_EQ(std::string(gl_type_name(pin("u_lightOn").gl_type)), "bool");
  EXPECT_EQ(std::string(gl_type_name(pin("u_gain").gl_type)), "float");
  EXPECT_EQ(std::string(gl_type_name(pin("u_tint").gl_type)), "vec3");
  EXPECT_EQ((pin("u_tint").pin), (std::vector<float>{1.0f, 0.5f, 0.25f}));
  EXPECT_EQ(parse_error("[pin]\nmode = \"phong\"\n"),
            "p.toml:6: uniform 'mode' pinned: the value must be a boolean, an integer, a float or an array of 2-4 numbers");
  EXPECT_EQ(parse_error("[pin]\nv = [1, 2, 3, 4, 5]\n"), "p.toml:6: uniform 'v' pinned: an array must hold 2, 3 or 4 numbers (a vec2, vec3 or vec4)");
  EXPECT_EQ(parse_error("[pin]\nv = [1, \"a\"]\n"), "p.toml:6: uniform 'v' pinned: an array must hold numbers");
  EXPECT_EQ(parse_error("[pin]\nv = inf\n"), "p.toml:6: uniform 'v' pinned: values must be finite floats");
  EXPECT_EQ(parse_error("[pin]\nuLightCol = 1\n"), "p.toml:6: uniform 'uLightCol' pinned: the name is in [names] as well");
  EXPECT_EQ(error_of([] { parse_profile_text("pin = 1\n[profile]\nname = \"c\"\n[names]\n", "p.toml"); }),
            "p.toml:1: 'pin' must be a table of uniform = value");
}

}  // namespace
}  // namespace shadecheck
