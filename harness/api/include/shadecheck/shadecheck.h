// The public C++ API: check a shader against a case from a user's own tests.
//
//   #include <shadecheck/shadecheck.h>
//   TEST(MyShaders, PhongConforms) {
//     const auto r = shadecheck::check_shader("cases/sphere/phong_directional.toml", "my.vert", "my.frag", "native");
//     EXPECT_TRUE(r.ok) << r.message;
//   }
#pragma once

#include <string>

#include "shadecheck/compare.h"

namespace shadecheck {

struct CheckOptions {
  std::string profile;            // empty: the case's own profile; a built-in's name, or a profile
                                  // file (.toml, docs/profiles.md), loaded once per process
  std::string backend = "osmesa"; // or "egl"
  Target target = Target::rgba32f;
};

struct CheckResult {
  bool ok = false;          // pass, warn or undefined-only
  Verdict verdict = Verdict::fail;
  std::string message;      // one readable paragraph: verdict, reason, worst pixel, band
  double max_error = 0.0;
};

// Runs the case (the first in `case_file`) with the given shaders. Bad input (a missing file, a
// shader that does not compile) is a result with ok = false and the message, never an exception.
CheckResult check_shader(const std::string& case_file, const std::string& vertex_path, const std::string& fragment_path,
                         const CheckOptions& options = {});

}  // namespace shadecheck
