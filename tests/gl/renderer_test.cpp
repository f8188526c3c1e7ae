// The GL side on a real OSMesa context: compile and link errors with the shader's file and line,
// interface errors with the nearest names, uniforms the case cannot supply.
#include <gtest/gtest.h>

#include "shadecheck/case_file.h"
#include "shadecheck/renderer.h"
#include "shadecheck/runner.h"
#include "test_util.h"

namespace shadecheck {
namespace {

using testing::TempDir;

class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { backend_ = open_osmesa({}).release(); }
  static void TearDownTestSuite() {
    delete backend_;
    backend_ = nullptr;
  }
  static Backend* backend_;
};
Backend* RendererTest::backend_ = nullptr;

TEST(InfoLog, RewritesMesaLineNumbersToTheShaderFile) {
  EXPECT_EQ(rewrite_info_log("0:12(5): error: `foo' undeclared\n", "s.vert"), "s.vert:12:5: error: `foo' undeclared\n");
}

TEST(GlslVersion, ReadsTheDirective) {
  EXPECT_EQ(glsl_version_of("#version 300 es\nvoid main(){}").number, 300);
  EXPECT_TRUE(glsl_version_of("  #version 300 es\n").es);
  EXPECT_TRUE(glsl_version_of("#version 100\n").es);
  EXPECT_FALSE(glsl_version_of("void main(){}").declared);
}

TEST_F(RendererTest, ReportsTheDriver) {
  EXPECT_EQ(backend_->info().backend, "osmesa");
  EXPECT_NE(backend_->info().renderer.find("llvmpipe"), std::string::npos) << backend_->info().renderer;
  EXPECT_FALSE(backend_->info().mesa_version.empty()) << backend_->info().version;
}

TEST_F(RendererTest, CompileErrorNamesTheShaderFileAndLine) {
  Renderer r(*backend_);
  const ShaderFile vs{"student/cube.vert", "attribute vec4 a_Position;\nvoid main() {\n  gl_Position = a_Positon;\n}\n"};
  const ShaderFile fs{"student/cube.frag", testing::kCubeFrag};
  try {
    r.program(vs, fs);
    FAIL() << "compiled";
  } catch (const ShaderError& e) {
    EXPECT_EQ(e.kind(), ShaderError::Kind::compile);
    EXPECT_EQ(e.diagnostic().file, "student/cube.vert");
    EXPECT_EQ(e.diagnostic().line, 3);
    EXPECT_NE(e.log().find("student/cube.vert:3:"), std::string::npos) << e.log();
    EXPECT_NE(e.log().find("a_Positon"), std::string::npos) << e.log();
  }
}

TEST_F(RendererTest, LinkErrorIsReported) {
  Renderer r(*backend_);
  const ShaderFile vs{"a.vert", "attribute vec4 a_Position;\nvoid main() { gl_Position = a_Position; }\n"};
  const ShaderFile fs{"a.frag", "varying vec4 v_Missing;\nvoid main() { gl_FragColor = v_Missing; }\n"};
  try {
    r.program(vs, fs);
    FAIL() << "linked";
  } catch (const ShaderError& e) {
    EXPECT_EQ(e.kind(), ShaderError::Kind::link);
    EXPECT_NE(std::string(e.what()).find("does not link"), std::string::npos) << e.what();
  }
}

Suite load_cube(const TempDir& dir, const std::string& vert) {
  dir.write("cube.vert", vert);
  dir.write("cube.frag", testing::kCubeFrag);
  Suite s;
  load_file(dir.write("case.toml", testing::case_text()), s);
  return s;
}

// Checks the interface of the seed cube case with vertex shader `vert`; returns what was thrown.
struct Thrown {
  bool shader_error = false;  // a ShaderError (blames the shader), or another InputError
  ShaderError::Kind kind = ShaderError::Kind::compile;
  Diagnostic diag;
};
Thrown check_cube_interface(Backend& backend, const std::string& vert) {
  TempDir dir;
  const Suite s = load_cube(dir, vert);
  Renderer r(backend);
  const Program& prog = r.program(s.cases[0].vertex, s.cases[0].fragment);
  Thrown t;
  try {
    r.check_interface(prog, *builtin_profile("webgl-guide"), s.cases[0].scene, s.cases[0].file);
    ADD_FAILURE() << "the interface was accepted";
  } catch (const ShaderError& e) {
    t = {true, e.kind(), e.diagnostic()};
  } catch (const InputError& e) {
    t = {false, ShaderError::Kind::compile, e.diagnostic()};
  }
  return t;
}

TEST_F(RendererTest, MisspeltUniformIsAnInterfaceErrorWithTheNearestNames) {
  std::string vert = testing::kCubeVert;
  for (std::size_t p; (p = vert.find("u_LightColor")) != std::string::npos;) vert.replace(p, 12, "u_LigthColor");
  const Thrown t = check_cube_interface(*backend_, vert);
  EXPECT_TRUE(t.shader_error);
  EXPECT_EQ(t.kind, ShaderError::Kind::interface);
  EXPECT_EQ(t.diag.line, 5);
  EXPECT_EQ(t.diag.message,
            "uniform 'u_LigthColor' is not part of profile webgl-guide (nearest known names: u_LightColor, "
            "u_LightDirection, u_LightPosition)");
}

TEST_F(RendererTest, WrongTypeIsAnInterfaceError) {
  std::string vert = testing::kCubeVert;
  vert.replace(vert.find("uniform vec3 u_LightDirection"), 29, "uniform vec4 u_LightDirection");
  vert.replace(vert.find("dot(u_LightDirection, normal)"), 29, "dot(u_LightDirection.xyz, normal)");
  const Thrown t = check_cube_interface(*backend_, vert);
  EXPECT_TRUE(t.shader_error);
  EXPECT_EQ(t.kind, ShaderError::Kind::interface);
  EXPECT_EQ(t.diag.message,
            "uniform 'u_LightDirection' is declared vec4; profile webgl-guide gives it as vec3 (world-space unit "
            "vector toward a directional light)");
}

TEST_F(RendererTest, UniformTheCaseCannotSupplyIsAnErrorOfTheCase) {
  std::string vert = testing::kCubeVert;
  vert.replace(vert.find("uniform vec3 u_LightDirection;"), 30,
               "uniform vec3 u_LightDirection;\nuniform vec3 u_LightPosition;");
  vert.replace(vert.find("v_Color = vec4("), 15, "if (u_LightPosition.x > 1e30) nDotL = 0.0;\n  v_Color = vec4(");
  const Thrown t = check_cube_interface(*backend_, vert);
  EXPECT_FALSE(t.shader_error) << "blamed the shader: " << t.diag.str();
  EXPECT_EQ(t.diag.file.substr(t.diag.file.size() - 9), "case.toml");
  EXPECT_NE(t.diag.message.find("the case cannot supply uniform 'u_LightPosition'"), std::string::npos) << t.diag.message;
  EXPECT_NE(t.diag.message.find("the case's light is directional; it has no position"), std::string::npos);
}

TEST_F(RendererTest, GoldenCubeMatchesTheReference) {
  TempDir dir;
  const Suite s = load_cube(dir, testing::kCubeVert);
  Renderer r(*backend_);
  ref::Expected ex = ref::render(s.cases[0].scene);
  for (Target t : {Target::rgba32f, Target::rgba8}) {
    const CaseResult res = run_case(r, s.cases[0], ex, nullptr, t, "", nullptr);
    EXPECT_EQ(res.verdict, Verdict::pass) << res.reason;
    EXPECT_LE(res.cmp.max_error, t == Target::rgba8 ? 1.0 : 1e-5);
    EXPECT_GT(res.cmp.compared, 1000u);
  }
}

TEST(Backend, MissingOsMesaLibraryIsAClearEnvironmentError) {
  BackendOptions opt;
  opt.library = "/nonexistent/libOSMesa.so.8";
  try {
    open_osmesa(opt);
    FAIL() << "opened";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("osmesa: cannot load /nonexistent/libOSMesa.so.8"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace shadecheck
