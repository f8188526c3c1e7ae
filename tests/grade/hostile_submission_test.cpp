// Hostile submissions and assignments at the grade layer's edges: each test reproduces a defect
// found before the fix (a stack overflow in the extractor, a link followed to /etc/passwd, an
// assignment value that crashed or became a silent default).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "shadecheck/grade.h"
#include "shadecheck/submission.h"
#include "test_util.h"

namespace shadecheck {
namespace {

namespace fs = std::filesystem;
using testing::error_of;
using testing::TempDir;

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
  // [assignment.constants]: each value of its shape, each key known
  const auto constants = [&](const std::string& line) {
    return assignment_error(dir, "[assignment.constants]\n" + line + "\n[[case]]\nname = \"x\"\n");
  };
  EXPECT_EQ(constants("ks = [0.5, 0.5]"), "a.toml:4: 'ks' must be an array of 3 numbers (r, g, b)");
  EXPECT_EQ(constants("ks = [0.5, \"a\", 0.5]"), "a.toml:4: 'ks' must be an array of 3 numbers (r, g, b)");
  EXPECT_EQ(constants("specular_light = [1, 1, -1]"), "a.toml:4: 'specular_light' components must lie in [0, 1e6]");
  EXPECT_EQ(constants("shininess = -3"), "a.toml:4: 'shininess' must lie in [0, 1e6]");
  EXPECT_EQ(constants("shininess = \"32\""), "a.toml:4: 'shininess' must be a number");
  EXPECT_EQ(constants("kss = [1, 1, 1]"),
            "a.toml:4: unknown key 'kss' in [assignment.constants] (known: ks, specular_light, ambient_light, shininess)");
  EXPECT_EQ(assignment_error(dir, "constants = 3\n[[case]]\nname = \"x\"\n"),
            "a.toml:3: 'constants' must be a table: [assignment.constants]");
  EXPECT_EQ(constants("ks = [0.5, 0.5, 0.5]\nshininess = 32"), "no error");
}

}  // namespace
}  // namespace shadecheck
