// Grading what students actually hand in: every common layout of shader files and pages, graded
// alone and in a batch with the same scores; line numbers true through concatenations; statuses
// of their own for NaN, pow of a negative base and a crashing child; a killed grader keeps what
// it finished; Gradescope's results.json against its documented schema; 200 submissions with no
// process or descriptor left behind. The submissions are written here, in the conventions of the
// WebGL Programming Guide (attribute / varying, '...\n' + concatenations) and of course code.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "test_util.h"

namespace {

using shadecheck::testing::Outcome;
using shadecheck::testing::read;
using shadecheck::testing::shadecheck;
using shadecheck::testing::TempDir;
namespace fs = std::filesystem;

const std::string kSrc = SHADECHECK_SOURCE_DIR;

// The Lighted Cube with ambient light, per vertex (the seed lecture's second program), as lines
const std::vector<std::string> kVert = {
    "attribute vec4 a_Position;",
    "attribute vec4 a_Color;",
    "attribute vec4 a_Normal;",
    "uniform mat4 u_MvpMatrix;",
    "uniform vec3 u_LightColor;",
    "uniform vec3 u_LightDirection;",
    "uniform vec3 u_AmbientLight;",
    "varying vec4 v_Color;",
    "void main() {",
    "  gl_Position = u_MvpMatrix * a_Position;",
    "  vec3 normal = normalize(a_Normal.xyz);",
    "  float nDotL = max(dot(u_LightDirection, normal), 0.0);",
    "  vec3 diffuse = u_LightColor * a_Color.rgb * nDotL;",
    "  vec3 ambient = u_AmbientLight * a_Color.rgb;",
    "  v_Color = vec4(diffuse + ambient, a_Color.a);",
    "}"};
const std::vector<std::string> kFrag = {"#ifdef GL_ES", "precision mediump float;", "#endif", "varying vec4 v_Color;",
                                        "void main() {", "  gl_FragColor = v_Color;", "}"};

std::string lines(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& l : v) out += l + "\n";
  return out;
}
// The book's style: one '...\n' + piece a line, with comments between some pieces
std::string concatenated(const std::string& name, const std::vector<std::string>& v) {
  std::string out = "var " + name + " =\n";
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k == 3) out += "  // the uniforms\n";
    out += "  '" + v[k] + "\\n'" + (k + 1 < v.size() ? " +\n" : ";\n");
  }
  return out;
}
std::string template_literal(const std::string& decl, const std::vector<std::string>& v) {
  return decl + " = `" + lines(v) + "`;\n";
}
std::string joined(const std::string& name, const std::vector<std::string>& v) {
  std::string out = "const " + name + " = [\n";
  for (const std::string& l : v) out += "  '" + l + "',\n";
  return out + "].join('\\n');\n";
}

// The white-ambient mistake (the ambient term ignores the base colour)
std::vector<std::string> wrong_vert() {
  std::vector<std::string> v = kVert;
  v[13] = "  vec3 ambient = u_AmbientLight;";
  return v;
}

// Writes one submission in layout `k` into `dir` (a folder); returns the layout's name
std::string write_layout(const TempDir& t, const std::string& dir, int k, const std::vector<std::string>& vert) {
  const std::string vs = lines(vert), fs = lines(kFrag);
  switch (k) {
    case 0: t.write(dir + "/vertex.glsl", vs), t.write(dir + "/fragment.glsl", fs); return "vertex.glsl + fragment.glsl";
    case 1: t.write(dir + "/shader.vert.glsl", vs), t.write(dir + "/shader.frag.glsl", fs); return "shader.vert.glsl";
    case 2: t.write(dir + "/vs.glsl", vs), t.write(dir + "/fs.glsl", fs); return "vs.glsl + fs.glsl";
    case 3: t.write(dir + "/phong.vsh", vs), t.write(dir + "/phong.fsh", fs); return ".vsh + .fsh";
    case 4: t.write(dir + "/a.glsl", fs), t.write(dir + "/b.glsl", vs); return "stage by content (a.glsl, b.glsl)";
    case 5:
      t.write(dir + "/src/shaders/lighting.vert", vs), t.write(dir + "/src/shaders/lighting.frag", fs), t.write(dir + "/README.md", "x");
      return "nested src/shaders/";
    case 6:
      t.write(dir + "/main.js", "// Lab 8\n" + concatenated("vertShader", vert) + "\n" + concatenated("fragShader", kFrag) +
                                    "function main() { var gl = getWebGLContext(canvas); }\n");
      return "vertShader / fragShader concatenations";
    case 7:
      t.write(dir + "/asg5.js", template_literal("var ASG5_VSHADER", vert) + template_literal("var ASG5_FSHADER", kFrag));
      return "ASG5_VSHADER template literals";
    case 8:
      t.write(dir + "/src/shaders.ts", "export " + template_literal("const vertexSrc: string", vert) + "export " +
                                           template_literal("const fragmentSrc: string", kFrag));
      return ".ts template literals";
    case 9:
      t.write(dir + "/src/Cube.tsx",
              "import React from 'react';\n" + template_literal("const VS", vert) + template_literal("const FS", kFrag) +
                  "export default function Cube() {\n  return <canvas width={400} height={400} />;\n}\n");
      return ".tsx component";
    case 10: t.write(dir + "/shaders.js", joined("vs", vert) + joined("fs", kFrag)); return "['...'].join('\\n')";
    case 11:
      t.write(dir + "/index.html", "<!DOCTYPE html>\n<html><head>\n<script id=\"vshader\" type=\"x-shader/x-vertex\">\n" + vs +
                                       "</script>\n<script type=\"x-shader/x-fragment\">\n" + fs +
                                       "</script>\n<script src=\"../lib/cuon-utils.js\"></script>\n</head><body "
                                       "onload=\"main()\"><canvas id=\"webgl\"></canvas></body></html>\n");
      return "<script type=x-shader/...>";
    case 12:
      t.write(dir + "/page.html", "<html><body>\n<script type=\"text/glsl\" id=\"vs\">\n" + vs +
                                      "</script>\n<script type='notjs'>\n" + fs + "</script>\n</body></html>\n");
      return "<script type=text/glsl and notjs>";
    default: return "";
  }
}
constexpr int kLayouts = 13;

std::string fmt_name(int k, int wrong) { return (wrong ? "wrong_" : "good_") + std::to_string(k); }

std::string assignment(const TempDir& t, double timeout = 5.0) {
  return t.write("assignment.toml", "[assignment]\ntitle = \"Lighted cube\"\nprofile = \"webgl-guide\"\ncases_dir = \"" + kSrc +
                                        "/cases\"\ntimeout = " + std::to_string(timeout) +
                                        "\n\n[[case]]\nname = \"seed.lighted_cube_ambient\"\npoints = 4\n");
}

// submission -> score, from a gradebook
std::map<std::string, double> scores(const std::string& gradebook) {
  std::map<std::string, double> out;
  std::istringstream in(read(gradebook));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto a = line.find(','), b = line.find(',', a + 1);
    out[line.substr(0, a)] = std::stod(line.substr(a + 1, b - a - 1));
  }
  return out;
}

TEST(Intake, EveryLayoutGradedAloneAndInABatchOfThirtyNineAlike) {
  TempDir t;
  const std::string a = assignment(t);
  std::map<std::string, double> alone;
  for (int k = 0; k < kLayouts; ++k) {
    for (int wrong = 0; wrong < 2; ++wrong) {
      const std::string name = fmt_name(k, wrong);
      const std::string layout = write_layout(t, "batch/" + name, k, wrong ? wrong_vert() : kVert);
      if (wrong && k % 4 != 0) {  // a wrong one in a third of the layouts
        fs::remove_all(t.str() + "/batch/" + name);
        continue;
      }
      const Outcome r = shadecheck("grade --assignment '" + a + "' '" + t.str() + "/batch/" + name + "' --no-images --out '" +
                                   t.str() + "/alone/" + name + "'");
      ASSERT_EQ(r.rc, 0) << layout << "\n" << r.out;
      const std::map<std::string, double> s = scores(t.str() + "/alone/" + name + "/gradebook.csv");
      ASSERT_EQ(s.size(), 1u) << layout << "\n" << r.out;  // one folder given: one submission, never 0
      EXPECT_EQ(s.begin()->first, name) << layout;
      EXPECT_EQ(s.begin()->second, wrong ? 0.0 : 4.0) << layout << "\n" << r.out;
      alone[name] = s.begin()->second;
    }
  }
  // The same submissions three times over in one batch: 39 folders and more
  for (int copy = 1; copy < 3; ++copy)
    for (const auto& [name, score] : alone) fs::copy(t.str() + "/batch/" + name, t.str() + "/batch/" + name + "_copy" + std::to_string(copy), fs::copy_options::recursive);
  const Outcome r = shadecheck("grade --assignment '" + a + "' '" + t.str() + "/batch' --no-images --out '" + t.str() + "/all'");
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::map<std::string, double> batch = scores(t.str() + "/all/gradebook.csv");
  EXPECT_GE(batch.size(), 39u);
  EXPECT_EQ(batch.size(), 3 * alone.size());
  for (const auto& [name, score] : batch) {
    const std::string base = name.substr(0, name.find("_copy"));
    ASSERT_TRUE(alone.count(base)) << name;
    EXPECT_EQ(score, alone.at(base)) << name;
  }
}

}  // namespace

namespace {

const std::string kRef = kSrc + "/tests/data/grading/submissions/good_reference/";

// A copy of the corpus's correct per-fragment Phong submission with one edit of its fragment shader
void edited_reference(const TempDir& t, const std::string& dir, const std::string& find, const std::string& replace) {
  std::string frag = read(kRef + "shader.frag");
  if (!find.empty()) {
    const auto at = frag.find(find);
    ASSERT_NE(at, std::string::npos) << find;
    frag.replace(at, find.size(), replace);
  }
  t.write(dir + "/shader.vert", read(kRef + "shader.vert"));
  t.write(dir + "/shader.frag", frag);
}

std::string lab8(const TempDir& t, const std::string& extra = "") {
  return t.write("lab8.toml", "[assignment]\ntitle = \"Lab 8\"\nprofile = \"webgl-guide\"\nspecular = \"phong\"\nfrequency = "
                              "\"per-fragment\"\ncases_dir = \"" + kSrc + "/cases\"\ntimeout = 5\n" + extra +
                              "\n[[case]]\nname = \"sphere.phong_point_per_fragment\"\npoints = 3\n"
                              "\n[[case]]\nname = \"sphere.quadratic_attenuation\"\npoints = 2\n");
}

const char* kCrash =
    "#define A(x) (sin(x) * (x) + cos(x))\n#define B(x) A(A(A(A(x))))\n#define C(x) B(B(B(B(x))))\nvoid main() {\n  float boom = C(C(v_Position.x));";

TEST(IntakeFaults, NanPowOfANegativeBaseAndACrashingChildGetTheirOwnStatusesAndTheBatchGoesOn) {
  TempDir t;
  edited_reference(t, "batch/a_good", "", "");
  edited_reference(t, "batch/b_nan", "gl_FragColor = vec4(", "gl_FragColor = vec4(sqrt(u_Shininess - 1e9) + ");
  edited_reference(t, "batch/c_pow", "pow(max(dot(r, v), 0.0), u_Shininess)", "pow(dot(r, v), u_Shininess)");
  // Mesa's compiler dies (SIGSEGV) on this nesting: a real crash of the child
  edited_reference(t, "batch/d_crash", "void main() {", kCrash);
  edited_reference(t, "batch/e_good", "", "");
  const Outcome r = shadecheck("grade --assignment '" + lab8(t) + "' '" + t.str() + "/batch' --no-images --out '" + t.str() + "/g'");
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::map<std::string, double> s = scores(t.str() + "/g/gradebook.csv");
  EXPECT_EQ(s.at("a_good"), 5.0) << r.out;
  EXPECT_EQ(s.at("e_good"), 5.0) << r.out;
  EXPECT_EQ(s.at("b_nan"), 0.0);
  EXPECT_LT(s.at("c_pow"), 5.0);
  EXPECT_EQ(s.at("d_crash"), 0.0);
  const std::string nan = read(t.str() + "/g/b_nan/results.json"), pow = read(t.str() + "/g/c_pow/results.json"),
                    crash = read(t.str() + "/g/d_crash/results.json");
  EXPECT_NE(nan.find("your shader outputs NaN at "), std::string::npos) << nan;
  EXPECT_NE(nan.find(", yours NaN"), std::string::npos) << nan;  // not "-nan"
  EXPECT_NE(pow.find("pow() of a negative number: is r.v (or n.h) clamped at 0"), std::string::npos) << pow;
  EXPECT_NE(crash.find("crash: the process running it died of signal 11 (Segmentation fault)"), std::string::npos) << crash;
}

TEST(IntakeFaults, KillNineOfTheGraderMidBatchLeavesTheFinishedSubmissionsOnDisk) {
  TempDir t;
  for (int k = 0; k < 12; ++k) edited_reference(t, "batch/s" + std::to_string(10 + k), "", "");
  const std::string out = t.str() + "/g";
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string cmd = "exec '" SHADECHECK_BINARY "' grade --assignment '" + lab8(t) + "' '" + t.str() +
                            "/batch' --no-images --out '" + out + "' > /dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), nullptr);
    _exit(127);
  }
  // Kill once the gradebook lists the fourth submission: its row is written after its results.json,
  // so waiting for the results alone races the row
  const auto listed = [&] { return fs::exists(out + "/gradebook.csv") && read(out + "/gradebook.csv").find("\ns13,") != std::string::npos; };
  const auto t0 = std::chrono::steady_clock::now();
  while (!listed() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  ASSERT_TRUE(listed()) << "the grader never listed s13";
  // Every finished submission has its results and the gradebook lists it; none is half-written
  const std::map<std::string, double> s = scores(out + "/gradebook.csv");
  EXPECT_GE(s.size(), 4u);
  EXPECT_LT(s.size(), 12u);
  for (const auto& [name, score] : s) {
    EXPECT_EQ(score, 5.0) << name;
    const nlohmann::json j = nlohmann::json::parse(read(out + "/" + name + "/results.json"));
    EXPECT_EQ(j["score"], 5.0) << name;
  }
}

// Gradescope's documented results.json (gradescope-autograders.readthedocs.io, "Autograder
// Specifications": the top-level keys, the tests' keys, the visibility and format values),
// written here as a JSON Schema and checked with python3-jsonschema.
const char* kGradescopeSchema = R"({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object",
  "additionalProperties": false,
  "anyOf": [{"required": ["score"]}, {"required": ["tests"]}],
  "properties": {
    "score": {"type": "number"},
    "execution_time": {"type": "integer", "minimum": 0},
    "output": {"type": "string"},
    "output_format": {"enum": ["text", "html", "simple_format", "md", "ansi"]},
    "test_output_format": {"enum": ["text", "html", "simple_format", "md", "ansi"]},
    "test_name_format": {"enum": ["text", "html", "simple_format", "md", "ansi"]},
    "visibility": {"enum": ["hidden", "after_due_date", "after_published", "visible"]},
    "stdout_visibility": {"enum": ["hidden", "after_due_date", "after_published", "visible"]},
    "extra_data": {"type": "object"},
    "tests": {"type": "array", "items": {
      "type": "object",
      "additionalProperties": false,
      "properties": {
        "score": {"type": "number"},
        "max_score": {"type": "number"},
        "status": {"enum": ["passed", "failed"]},
        "name": {"type": "string"},
        "name_format": {"enum": ["text", "html", "simple_format", "md", "ansi"]},
        "number": {"type": "string"},
        "output": {"type": "string"},
        "output_format": {"enum": ["text", "html", "simple_format", "md", "ansi"]},
        "tags": {"type": "array", "items": {"type": "string"}},
        "visibility": {"enum": ["hidden", "after_due_date", "after_published", "visible"]},
        "extra_data": {"type": "object"}
      }
    }},
    "leaderboard": {"type": "array", "items": {"type": "object", "required": ["name", "value"]}}
  }
})";

std::string schema_check(const TempDir& t, const std::string& results) {
  const std::string schema = t.write("gradescope.schema.json", kGradescopeSchema);
  FILE* p = popen(("/usr/bin/python3 -c 'import json, sys, jsonschema; jsonschema.validate(json.load(open(sys.argv[1])), "
                   "json.load(open(sys.argv[2]))); print(\"valid\")' '" + results + "' '" + schema + "' 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n;
  while (p && (n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  if (p) pclose(p);
  return out;
}

TEST(Gradescope, ResultsWhereGradescopeReadsThemAndAsItsSchemaSays) {
  TempDir t;
  edited_reference(t, "correct", "", "");
  edited_reference(t, "wrong", "max(nDotL, 0.0)", "nDotL");
  edited_reference(t, "broken", "vec3 ambient = ", "vec3 ambient = oops + ");
  fs::create_directories(t.str() + "/empty");
  // The schema test can fail: a results.json with a bad status is refused
  t.write("bad.json", R"({"score": 1, "tests": [{"name": "x", "status": "ok"}]})");
  EXPECT_EQ(schema_check(t, t.str() + "/bad.json").find("valid\n"), std::string::npos);
  const std::map<std::string, double> expected{{"correct", 5.0}, {"wrong", 0.0}, {"broken", 0.0}, {"empty", 0.0}};
  for (const auto& [name, score] : expected) {
    const std::string results = t.str() + "/results-" + name;
    const Outcome r = shadecheck("grade --assignment '" + lab8(t) + "' --gradescope '" + t.str() + "/" + name + "' --out '" +
                                 results + "' --no-images");
    ASSERT_EQ(r.rc, 0) << r.out;
    ASSERT_TRUE(fs::exists(results + "/results.json")) << name;
    EXPECT_EQ(schema_check(t, results + "/results.json"), "valid\n") << name;
    const nlohmann::json j = nlohmann::json::parse(read(results + "/results.json"));
    EXPECT_EQ(j["score"].get<double>(), score) << name;
    EXPECT_EQ(j["tests"].size(), 2u) << name;
  }
  const nlohmann::json broken = nlohmann::json::parse(read(t.str() + "/results-broken/results.json"));
  // The compile error once, for the submission; the cases point to it
  EXPECT_NE(broken["output"].get<std::string>().find("shader.frag:"), std::string::npos) << broken.dump(2);
  EXPECT_EQ(broken["tests"][1]["output"].get<std::string>().find("shader.frag:"), std::string::npos) << broken.dump(2);
  // A broken autograder still leaves a results.json that says so
  const Outcome bad = shadecheck("grade --assignment '" + t.write("bad.toml", "[assignment]\n") + "' --gradescope '" + t.str() +
                                 "/correct' --out '" + t.str() + "/results-bad'");
  EXPECT_EQ(bad.rc, 2);
  EXPECT_EQ(schema_check(t, t.str() + "/results-bad/results.json"), "valid\n");
}

TEST(Reasons, TrueToTheSourceOnceEachAndRelativeToTheSubmission) {
  TempDir t;
  // The specular uniform declared, but its value never reaches the output: the compiler drops it
  edited_reference(t, "batch/unused", "specular = u_SpecularLight * pow(", "specular = vec3(1.0) * pow(");
  // Two misspelt uniforms: both named
  edited_reference(t, "batch/misspelt", "", "");
  std::string frag = read(t.str() + "/batch/misspelt/shader.frag");
  for (auto at = frag.find("u_Shininess"); at != std::string::npos; at = frag.find("u_Shininess")) frag.replace(at, 11, "u_Shinyness");
  frag.replace(frag.find("uniform vec3 u_EyePosition;"), 27, "uniform vec3 u_EyePos;");
  frag.replace(frag.find("normalize(u_EyePosition"), 23, "normalize(u_EyePos");
  t.write("batch/misspelt/shader.frag", frag);
  // Comment-only lines between the book's pieces: the driver's line is the file's own
  std::string js = "var VSHADER_SOURCE =\n" + [] {
    std::string v;
    std::istringstream in(read(kRef + "shader.vert"));
    for (std::string l; std::getline(in, l);) v += "  '" + l + "\\n' +\n  // a comment line\n";
    return v;
  }() + "  '';\nvar FSHADER_SOURCE =\n";
  {
    std::istringstream in(read(kRef + "shader.frag"));
    int n = 0;
    for (std::string l; std::getline(in, l); ++n) {
      if (n == 5) l += " oops";  // a syntax error in the fragment shader's 6th line
      js += "  '" + l + "\\n' +\n\n  // explained\n";
    }
  }
  js += "  '';\n";
  t.write("batch/lines/main.js", js);
  const Outcome r = shadecheck("grade --assignment '" + lab8(t) + "' '" + t.str() + "/batch' --no-images --out '" + t.str() + "/g'");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("u_SpecularLight is declared at shader.frag:7, but the output does not depend on it (the compiler "
                       "removed it as unused), so a specular term is missing from the image"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("uniform 'u_Shinyness' is not part of profile webgl-guide"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("and shader.frag:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("uniform 'u_EyePos' is not part of profile webgl-guide"), std::string::npos) << r.out;
  // Two file lines per vertex line, the two lines between the shaders, then three per fragment
  // line: its 6th line stands on line 2 V + 4 + 3 * 5 of the file
  const std::string vert = read(kRef + "shader.vert");
  const int vert_lines = static_cast<int>(std::count(vert.begin(), vert.end(), '\n'));
  const int expected = 2 * vert_lines + 2 + 2 + 3 * 5;
  EXPECT_NE(r.out.find("main.js:" + std::to_string(expected) + ": fragment shader does not compile"), std::string::npos)
      << expected << "\n" << r.out;
  // Said once for the submission, not once per case
  const nlohmann::json lines = nlohmann::json::parse(read(t.str() + "/g/lines/results.json"));
  std::size_t mentions = 0;
  for (std::size_t at = lines.dump().find("does not compile:"); at != std::string::npos; at = lines.dump().find("does not compile:", at + 1)) ++mentions;
  EXPECT_EQ(mentions, 1u) << lines.dump(2);
  // No path of the grader's machine in what the student reads
  EXPECT_EQ(r.out.find(t.str() + "/batch/"), std::string::npos) << r.out;
}

TEST(Intake, TwoHundredSubmissionsLeaveNoProcessAndNoDescriptorBehind) {
  TempDir t;
  for (int k = 0; k < 200; ++k) t.write("batch/s" + std::to_string(1000 + k) + "/main.js", concatenated("VSHADER_SOURCE", kVert) + concatenated("FSHADER_SOURCE", kFrag));
  const Outcome r = shadecheck("grade --assignment '" + assignment(t) + "' '" + t.str() + "/batch' --no-images --out '" +
                               t.str() + "/g'");
  ASSERT_EQ(r.rc, 0) << r.out.substr(r.out.size() > 2000 ? r.out.size() - 2000 : 0);
  EXPECT_NE(r.out.find("Graded 200 submission(s) in "), std::string::npos);
  EXPECT_NE(r.out.find(" s per submission)"), std::string::npos);
  const auto at = r.out.find("Processes: 0 child process(es) left; file descriptors: ");
  ASSERT_NE(at, std::string::npos) << r.out.substr(r.out.size() - 500);
  int start = -1, end = -2;
  std::sscanf(r.out.c_str() + at, "Processes: 0 child process(es) left; file descriptors: %d open at the start, %d at the end", &start, &end);
  EXPECT_EQ(start, end) << r.out.substr(at);
  const std::map<std::string, double> s = scores(t.str() + "/g/gradebook.csv");
  ASSERT_EQ(s.size(), 200u);
  for (const auto& [name, score] : s) EXPECT_EQ(score, 4.0) << name;
}

}  // namespace

namespace {

// The Guide's per-fragment program with `precision mediump float` (PointLightedCube_perFragment's
// convention): judged as declared on EGL (GLES 2), where llvmpipe really computes it in fp16
TEST(Precision, MediumpShadersAreJudgedAsDeclaredAndMistakesStillLosePoints) {
  TempDir t;
  const std::string med = "precision mediump float;";
  edited_reference(t, "batch/a_mediump", "precision highp float;", med);
  const auto variant = [&](const std::string& name, const std::string& find, const std::string& replace) {
    edited_reference(t, "batch/" + name, find, replace);
    std::string f = read(t.str() + "/batch/" + name + "/shader.frag");
    f.replace(f.find("precision highp float;"), 22, med);
    t.write("batch/" + name + "/shader.frag", f);
  };
  variant("b_unclamped", "max(nDotL, 0.0)", "nDotL");
  variant("c_reversed", "vec3 l = toLight / d;", "vec3 l = -toLight / d;");
  variant("e_not_renormalised", "vec3 normal = normalize(v_Normal);", "vec3 normal = v_Normal;");
  variant("d_rounded", "gl_FragColor = vec4(ambient + f * (diffuse + specular), v_Color.a);",
          "gl_FragColor = vec4(floor((ambient + f * (diffuse + specular)) * 64.0) / 64.0, v_Color.a);");
  // Lab 8 and a low-poly sphere, where an unrenormalised normal is 10% short: more than even
  // mediump's band allows (on the finer spheres, mediump's few percent hide it)
  const std::string low_poly = "\n[[case]]\nname = \"sphere.low_poly_point_per_fragment\"\npoints = 1\n";
  std::string lab = read(lab8(t));
  const std::string assignment = t.write("lab8_low_poly.toml", lab + low_poly);
  const Outcome r = shadecheck("grade --assignment '" + assignment + "' '" + t.str() + "/batch' --no-images --out '" + t.str() + "/g'");
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::map<std::string, double> s = scores(t.str() + "/g/gradebook.csv");
  EXPECT_EQ(s.at("a_mediump"), 6.0) << r.out;  // 0 of 5 before: judged by highp's bands
  EXPECT_LT(s.at("b_unclamped"), 6.0);
  EXPECT_LT(s.at("c_reversed"), 6.0);
  EXPECT_LT(s.at("d_rounded"), 6.0);  // rounded far beyond what mediump allows
  EXPECT_LT(s.at("e_not_renormalised"), 6.0) << r.out;
  EXPECT_NE(r.out.find("note: your fragment shader computes in mediump (shader.frag:2: precision mediump float;): it is "
                       "compared within what mediump allows"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("looks like: n.l is not clamped at 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("looks like: the light direction is negated"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("looks like: the interpolated normal is not renormalised"), std::string::npos) << r.out;
  // A teacher who wants highp says so
  const Outcome h = shadecheck("grade --assignment '" + lab8(t, "precision = \"highp-required\"") + "' '" + t.str() +
                               "/batch/a_mediump' --no-images --out '" + t.str() + "/h'");
  ASSERT_EQ(h.rc, 0) << h.out;
  EXPECT_EQ(scores(t.str() + "/h/gradebook.csv").at("a_mediump"), 0.0) << h.out;
  EXPECT_NE(h.out.find("the assignment requires highp, and your fragment shader computes in mediump (shader.frag:2"),
            std::string::npos)
      << h.out;
  // A desktop context ignores precision qualifiers: no mediump there
  const Outcome d = shadecheck("grade --backend osmesa --assignment '" + lab8(t) + "' '" + t.str() +
                               "/batch/a_mediump' --no-images --out '" + t.str() + "/d'");
  EXPECT_EQ(d.out.find("computes in mediump"), std::string::npos) << d.out;
  EXPECT_EQ(scores(t.str() + "/d/gradebook.csv").at("a_mediump"), 5.0) << d.out;
}

}  // namespace

namespace {

// The context follows the shader's dialect, not the profile's name
TEST(Dialect, TheContextIsTheOneTheShadersAreWrittenFor) {
  TempDir t;
  // A course's own names (a user profile) with an unguarded precision statement: ESSL 1.00, so
  // GLES 2 (in a desktop context, as before, line 1 did not compile)
  const std::string course = kSrc + "/tests/data/grading/course_submissions/good_course_names/";
  std::string frag = read(course + "lab8.frag");
  frag.replace(frag.find("#ifdef GL_ES\nprecision highp float;\n#endif\n"), 43, "precision highp float;\n");
  t.write("unguarded/lab8.frag", frag);
  t.write("unguarded/lab8.vert", read(course + "lab8.vert"));
  const Outcome u = shadecheck("grade --assignment '" + kSrc + "/tests/data/grading/assignment_course.toml' '" + t.str() +
                               "/unguarded' --no-images --out '" + t.str() + "/u'");
  ASSERT_EQ(u.rc, 0) << u.out;
  EXPECT_EQ(scores(t.str() + "/u/gradebook.csv").at("unguarded"), 14.0) << u.out;
  // The Guide's names written in GLSL ES 3.00 (in / out, #version 300 es): GLES 3, not GLES 2
  std::string vs = "#version 300 es\n" + read(kRef + "shader.vert"), fs = read(kRef + "shader.frag");
  for (auto at = vs.find("attribute "); at != std::string::npos; at = vs.find("attribute ")) vs.replace(at, 10, "in ");
  for (auto at = vs.find("varying "); at != std::string::npos; at = vs.find("varying ")) vs.replace(at, 8, "out ");
  for (auto at = fs.find("varying "); at != std::string::npos; at = fs.find("varying ")) fs.replace(at, 8, "in ");
  fs.replace(fs.find("gl_FragColor"), 12, "fragColor");
  fs = "#version 300 es\n" + fs;
  fs.insert(fs.find("void main()"), "out vec4 fragColor;\n");
  t.write("es3/shader.vert", vs);
  t.write("es3/shader.frag", fs);
  const Outcome e = shadecheck("grade --assignment '" + lab8(t) + "' '" + t.str() + "/es3' --no-images --out '" + t.str() + "/e'");
  ASSERT_EQ(e.rc, 0) << e.out;
  EXPECT_EQ(scores(t.str() + "/e/gradebook.csv").at("es3"), 5.0) << e.out;
}

}  // namespace
