// The util layer: names, output paths and text made safe (what keeps untrusted input harmless).
#include <gtest/gtest.h>

#include <functional>
#include <set>

#include "shadecheck/safety.h"
#include "test_util.h"

namespace shadecheck {
namespace {

using testing::error_of;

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

}  // namespace
}  // namespace shadecheck
