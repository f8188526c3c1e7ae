// User profile files: every bad value is an error with its line (the parser is also fuzzed).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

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

namespace shadecheck {
namespace {

// Entries with their own declaration, struct members, arrays of structs and [rules]
TEST(ProfileFile, EntriesMayDeclareTheirTypeAndNameStructMembersAndArraysOfStructs) {
  const Profile p = parse_profile_text(
      "[profile]\nname = \"engine\"\n[rules]\nspace = \"eye\"\ncontext = \"gl\"\n[names]\n"
      "uColor = { quantity = \"light_color\", type = \"vec4\" }\n\"light.position\" = \"light_position\"\n"
      "\"lights[].position\" = \"lights_position3\"\naN = { quantity = \"normal\", components = 4, w = 0 }\n",
      "p.toml");
  EXPECT_TRUE(p.eye_space());
  EXPECT_EQ(p.context, DefaultContext::gl);
  ASSERT_NE(p.find("uColor"), nullptr);
  EXPECT_EQ(std::string(gl_type_name(p.find("uColor")->gl_type)), "vec4");
  EXPECT_NE(p.find("light.position"), nullptr);
  int element = -1;
  const ProfileEntry* e = p.find("lights[3].position", &element);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(element, 3);
  EXPECT_EQ(p.find("lights[x].position"), nullptr);
  EXPECT_EQ(p.find("aN")->components, 4);
  EXPECT_EQ(p.find("aN")->w, 0.0f);
  // A vec3 colour declared vec4 gets alpha 1
  ref::Scene s;
  s.lights.push_back({});
  s.lights[0].diffuse = {0.5, 0.25, 1.0};
  EXPECT_EQ(supply_entry(*p.find("uColor"), s).data, (std::vector<float>{0.5f, 0.25f, 1.0f, 1.0f}));
  const auto err = [](const std::string& names) {
    return error_of([&] { parse_profile_text("[profile]\nname = \"c\"\n[names]\n" + names, "p.toml"); });
  };
  EXPECT_EQ(err("uPos = { quantity = \"light_position4\", type = \"vec3\" }\n"),
            "p.toml:4: 'uPos': light_position4 cannot be declared vec3 (it is a vec4)");
  EXPECT_EQ(err("uM = { quantity = \"model_matrix\", type = \"mat3\" }\n"),
            "p.toml:4: 'uM': model_matrix cannot be declared mat3 (it is a mat4)");
  EXPECT_EQ(err("\"l[].color\" = \"light_color\"\n"),
            "p.toml:4: 'l[].color': light_color is one value, not one per light; '[]' names an element of an array of lights");
  EXPECT_EQ(err("\"l[2].color\" = \"lights_diffuse\"\n").substr(0, 31), "p.toml:4: 'l[2].color' is not a");
  EXPECT_EQ(err("u = { quantity = \"shininess\", size = 2 }\n"), "p.toml:4: 'u': unknown key 'size' (quantity, type)");
  EXPECT_EQ(err("u = { type = \"vec3\" }\n").substr(0, 37), "p.toml:4: 'u' must name a quantity (a");
  EXPECT_EQ(error_of([] { parse_profile_text("[profile]\nname = \"c\"\n[rules]\nspace = \"clip\"\n[names]\n", "p.toml"); }),
            "p.toml:4: 'space' must be \"world\" or \"eye\" (where the shader's lights and positions are given)");
  EXPECT_EQ(error_of([] { parse_profile_text("[profile]\nname = \"c\"\n[rules]\nlights = 2\n[names]\n", "p.toml"); }),
            "p.toml:4: unknown rule 'lights' (known: space, context)");
  EXPECT_EQ(error_of([] { parse_profile_text("[profile]\nname = \"c\"\n[name]\nx = 1\n[names]\n", "p.toml"); }),
            "p.toml:3: unknown table 'name' (a profile file has [profile], [rules], [names], [pin] and [aliases])");
}

// The built-in profiles are the files of profiles/, parsed as a user's would be
TEST(ProfileFile, TheBuiltInProfilesAreFilesOfTheSameFormat) {
  for (const char* name : {"webgl-guide", "icg", "learnopengl"}) {
    const Profile* p = builtin_profile(name);
    ASSERT_NE(p, nullptr) << name;
    EXPECT_EQ(p->source, std::string("built in: profiles/") + name + ".toml");
    std::ifstream in(std::string(SHADECHECK_SOURCE_DIR) + "/profiles/" + name + ".toml");
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    std::string copy = text;
    copy.replace(copy.find("name = \"" + std::string(name) + "\""), 8 + std::string(name).size() + 1, "name = \"copy\"");
    const Profile c = parse_profile_text(copy, "copy.toml");
    EXPECT_EQ(c.entries.size(), p->entries.size()) << name;
    EXPECT_EQ(c.eye_space(), p->eye_space()) << name;
  }
  EXPECT_TRUE(builtin_profile("icg")->eye_space());
  EXPECT_FALSE(builtin_profile("learnopengl")->eye_space());
  EXPECT_NE(builtin_profile("learnopengl")->find("pointLights[2].constant"), nullptr);
}

}  // namespace
}  // namespace shadecheck
