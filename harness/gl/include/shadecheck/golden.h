// The project's golden GLSL (harness/glsl/): one source for every case, specialised with
// #defines for the case's effect set, as the reference's kernel is specialised by templates.
#pragma once

#include <string>

#include "shadecheck/reference/effects.h"
#include "shadecheck/renderer.h"

namespace shadecheck {

// The golden vertex and fragment shaders, not yet specialised (profile "native").
const ShaderFile& golden_vertex();
const ShaderFile& golden_fragment();

// "#define NUM_LIGHTS 2\n#define DIFFUSE\n..." for an effect set (docs/golden.md).
std::string effect_defines(const ref::Effects& fx);

// The shader with `defines` inserted after its #version line (or at the top), and the line map
// that keeps the driver's messages pointing at the file's own lines.
ShaderFile with_defines(const ShaderFile& shader, const std::string& defines);

}  // namespace shadecheck
