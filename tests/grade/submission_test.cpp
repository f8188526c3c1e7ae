// Shaders extracted from WebGL pages and scripts, as students hand them in.
#include <gtest/gtest.h>

#include "shadecheck/errors.h"
#include "shadecheck/submission.h"

namespace shadecheck {
namespace {

TEST(Submission, ConcatenatedStringsWithCommentsBetweenThePieces) {
  const std::string js =
      "// LightedCube.js\n"
      "var VSHADER_SOURCE =\n"
      "  'attribute vec4 a_Position;\\n' +  // the position\n"
      "  /* a block comment */\n"
      "  'void main() {\\n' +\n"
      "  \"  gl_Position = a_Position;\\n\" +\n"
      "  '}\\n';\n"
      "var FSHADER_SOURCE = 'void main() { gl_FragColor = vec4(1.0, 0.0, 0.0, 1.0); }';\n";
  const Extracted e = extract_shaders(js, "cube.js");
  EXPECT_EQ(e.vertex.text, "attribute vec4 a_Position;\nvoid main() {\n  gl_Position = a_Position;\n}\n");
  EXPECT_EQ(e.fragment.text, "void main() { gl_FragColor = vec4(1.0, 0.0, 0.0, 1.0); }");
  EXPECT_EQ(e.vertex.path, "cube.js");
  // A driver's line 1 is the file's line 3, where the vertex shader's first piece stands
  EXPECT_EQ(e.vertex.lines.to_file(1), 3);
  EXPECT_EQ(e.fragment.lines.to_file(1), 8);
}

TEST(Submission, TemplateLiteralsAndEscapedQuotes) {
  const std::string js = "const vsSource = `attribute vec4 p;\nvoid main() { gl_Position = p; }\n`;\n"
                         "const fsSource = 'void main() { /* it\\'s red */ gl_FragColor = vec4(1.0); }';\n";
  const Extracted e = extract_shaders(js, "main.js");
  EXPECT_EQ(e.vertex.text, "attribute vec4 p;\nvoid main() { gl_Position = p; }\n");
  EXPECT_EQ(e.fragment.text, "void main() { /* it's red */ gl_FragColor = vec4(1.0); }");
}

TEST(Submission, ScriptTagsOfAnHtmlPage) {
  const std::string html = "<html><head>\n<script id=\"vertex-shader\" type=\"x-shader/x-vertex\">\n"
                           "#version 300 es\nin vec4 aPosition;\nvoid main() { gl_Position = aPosition; }\n</script>\n"
                           "<script type='x-shader/x-fragment'>#version 300 es\nprecision mediump float;\n"
                           "out vec4 c;\nvoid main() { c = vec4(1.0); }\n</script></head></html>\n";
  const Extracted e = extract_shaders(html, "index.html");
  EXPECT_EQ(e.vertex.text.rfind("\n#version 300 es\nin vec4 aPosition;", 0), 0u) << e.vertex.text;
  EXPECT_NE(e.fragment.text.find("out vec4 c;"), std::string::npos);
}

TEST(Submission, AFileWithoutShadersIsAClearInputError) {
  try {
    extract_shaders("function main() { var gl = getWebGLContext(canvas); }\n", "main.js");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("main.js: no shaders in this file"), std::string::npos) << e.what();
  }
  try {
    extract_shaders("var VSHADER_SOURCE = 'void main() {}';\n", "half.js");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no fragment shader"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace shadecheck
