// The precision a stage computes in, read from its text as an ES compiler reads it.
#include <gtest/gtest.h>

#include "shadecheck/precision.h"

namespace shadecheck {
namespace {

DeclaredPrecision of(const std::string& text, bool fragment = true) { return declared_precision({"s.frag", text}, fragment); }

TEST(DeclaredPrecision, TheBooksGuardedDefaultStatement) {
  const DeclaredPrecision p = of("#ifdef GL_ES\nprecision mediump float;\n#endif\nvoid main() {}\n");
  EXPECT_TRUE(p.mediump);
  EXPECT_EQ(p.line, 2);
  EXPECT_EQ(p.what, "precision mediump float;");
  EXPECT_FALSE(of("#ifdef GL_ES\nprecision highp float;\n#endif\n").mediump);
  EXPECT_FALSE(of("#ifndef GL_ES\nprecision mediump float;\n#endif\n").mediump);  // not taken in ES
}

TEST(DeclaredPrecision, HighpWhereTheFragmentStageHasIt) {
  const std::string t = "#ifdef GL_FRAGMENT_PRECISION_HIGH\nprecision highp float;\n#else\nprecision mediump float;\n#endif\n";
  EXPECT_FALSE(of(t, true).mediump);  // llvmpipe defines GL_FRAGMENT_PRECISION_HIGH in fragment shaders
  EXPECT_TRUE(of(t, false).mediump);  // not defined in a vertex shader: the #else branch
}

TEST(DeclaredPrecision, QualifiedDeclarationsCommentsAndTheLastDefault) {
  EXPECT_TRUE(of("precision highp float;\nvarying mediump vec3 v_Normal;\n").mediump);
  EXPECT_EQ(of("precision highp float;\nvarying mediump vec3 v_Normal;\n").line, 2);
  EXPECT_FALSE(of("// precision mediump float;\n/* mediump vec3 x; */\nprecision highp float;\n").mediump);
  EXPECT_FALSE(of("precision mediump float;\nprecision highp float;\n").mediump);  // the last default counts
  EXPECT_FALSE(of("precision mediump int;\nvoid main() {}\n").mediump);              // not float
  EXPECT_FALSE(of("void main() { }\n", false).mediump);                              // ESSL: vertex floats are highp
}

}  // namespace
}  // namespace shadecheck
