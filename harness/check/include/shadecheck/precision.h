// The float precision a shader stage computes in, read from its text as an ES compiler reads it
// (GLSL ES 1.00 / 3.00, "Precision and Precision Qualifiers"): the default precision statements
// at global scope, with GL_ES defined and, in fragment shaders, GL_FRAGMENT_PRECISION_HIGH
// (llvmpipe supports highp there), and any float-typed declaration qualified mediump or lowp.
// ESSL's default for vertex floats is highp; a fragment shader without a float default is an
// error the compiler reports. Desktop GLSL ignores the qualifiers: this matters in ES contexts.
#pragma once

#include <string>

#include "shadecheck/backend.h"
#include "shadecheck/renderer.h"

namespace shadecheck {

struct DeclaredPrecision {
  bool mediump = false;  // some float computation is mediump (or lowp)
  int line = 0;          // the file's line that says so (the first)
  std::string what;      // "precision mediump float;" or "mediump vec3 ..."
};

DeclaredPrecision declared_precision(const ShaderFile& shader, bool fragment);

// The context a pair of shaders is written for, by their dialect: `#version 300 es` (or 310,
// 320) GLES 3, `#version 100` GLES 2, any other #version a desktop context; without one, the
// profile's book (webgl-guide: GLSL ES 1.00, GLES 2; icg: GLES 3), or for other profiles GLES 2
// where a stage has a precision statement (ESSL 1.00 style) and a desktop context where not.
// What EGL should open; OSMesa makes desktop contexts only.
ContextApi context_for_shaders(const std::string& profile, const ShaderFile& vertex, const ShaderFile& fragment);

}  // namespace shadecheck
