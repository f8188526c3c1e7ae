// Helpers for tests that need real files: a fresh temporary folder per test.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <string>

namespace shadecheck::testing {

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("shadecheck_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  [[nodiscard]] std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// A minimal valid case (the seed's Lighted Cube scene) with `extra` appended; shaders named
// relative to the case file.
// What `f` throws, as text ("no error" where it throws nothing): for asserting exact messages
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

inline std::string case_text(const std::string& vertex = "cube.vert", const std::string& extra = "") {
  return "[case]\nname = \"t.cube\"\n\n[shader]\nprofile = \"webgl-guide\"\nvertex = \"" + vertex +
         "\"\nfragment = \"cube.frag\"\n\n[image]\nwidth = 64\nheight = 64\n\n[mesh]\nkind = \"cube\"\n"
         "color = [1.0, 0.0, 0.0]\n\n[camera]\neye = [3.0, 3.0, 7.0]\n\n[material]\nbase = \"vertex\"\n\n"
         "[[light]]\ntype = \"directional\"\ndirection = [0.5, 3.0, 4.0]\ndiffuse = [1.0, 1.0, 1.0]\n" +
         extra;
}

// A case whose fragment shader spins until far past any timeout (the result is used, so the
// compiler cannot drop the loop)
inline const char* kLoopingFrag = R"(#ifdef GL_ES
precision highp float;
#endif
varying vec4 v_Color;
#define STEP spin = fract(spin * 1.61803 + 0.31831) + sin(spin) * cos(spin * 1.7) + pow(abs(spin) + 1.0, 0.37);
void main() {
  float spin = v_Color.r + 0.5;
  for (int i = 0; i < 100000000; i++) {
    if (spin < -1.0) break;
    STEP STEP STEP STEP STEP STEP STEP STEP STEP STEP STEP STEP STEP STEP STEP STEP
  }
  gl_FragColor = v_Color * step(-2.0, spin);
}
)";

inline const char* kCubeVert = R"(attribute vec4 a_Position;
attribute vec4 a_Color;
attribute vec4 a_Normal;
uniform mat4 u_MvpMatrix;
uniform vec3 u_LightColor;
uniform vec3 u_LightDirection;
varying vec4 v_Color;
void main() {
  gl_Position = u_MvpMatrix * a_Position;
  vec3 normal = normalize(a_Normal.xyz);
  float nDotL = max(dot(u_LightDirection, normal), 0.0);
  v_Color = vec4(u_LightColor * a_Color.rgb * nDotL, a_Color.a);
}
)";

inline const char* kCubeFrag = R"(#ifdef GL_ES
precision mediump float;
#endif
varying vec4 v_Color;
void main() { gl_FragColor = v_Color; }
)";

}  // namespace shadecheck::testing
