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

}  // namespace
}  // namespace shadecheck
