#include "shadecheck/golden.h"

#include <algorithm>
#include <regex>

namespace shadecheck {

namespace golden_text {
extern const char* const kVertex;
extern const char* const kFragment;
extern const char* const kLighting;
}  // namespace golden_text

namespace {
// The golden shaders say "#include_lighting" where the shared lighting code goes.
ShaderFile splice(const char* path, const char* text) {
  std::string s = text;
  const std::string marker = "#include_lighting\n";
  const auto at = s.find(marker);
  if (at != std::string::npos) s.replace(at, marker.size(), golden_text::kLighting);
  return {path, s};
}
int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }
}  // namespace

const ShaderFile& golden_vertex() {
  static const ShaderFile f = splice("<golden>/golden.vert", golden_text::kVertex);
  return f;
}
const ShaderFile& golden_fragment() {
  static const ShaderFile f = splice("<golden>/golden.frag", golden_text::kFragment);
  return f;
}

std::string effect_defines(const ref::Effects& fx) {
  using namespace ref;
  std::string d = "#define NUM_LIGHTS " + std::to_string(fx.light_count) + "\n";
  const std::pair<Effect, const char*> names[] = {
      {kAmbient, "AMBIENT"},         {kGlobalAmbient, "GLOBAL_AMBIENT"}, {kDiffuse, "DIFFUSE"},
      {kSpecular, "SPECULAR"},       {kBlinn, "BLINN"},                  {kDirectional, "HAS_DIRECTIONAL"},
      {kPoint, "HAS_POINT"},         {kAttenuation, "ATTENUATION"},      {kTwoSided, "TWO_SIDED"},
      {kPerFragment, "PER_FRAGMENT"}, {kVertexColor, "VERTEX_COLOR"}};
  for (const auto& [e, name] : names)
    if (fx.has(e)) d += std::string("#define ") + name + "\n";
  if (fx.infinite_viewer) d += "#define VIEWER_INFINITE\n";
  if (fx.specular_ungated) d += "#define SPECULAR_UNGATED\n";
  if (fx.per_light_attenuation) d += "#define PER_LIGHT_ATTENUATION\n";
  return d;
}

ShaderFile with_defines(const ShaderFile& shader, const std::string& defines) {
  ShaderFile out = shader;
  static const std::regex version(R"(^[ \t]*#[ \t]*version[^\n]*\n)", std::regex::multiline);
  std::smatch m;
  std::size_t at = 0;
  if (std::regex_search(shader.text, m, version)) {
    at = static_cast<std::size_t>(m.position(0) + m.length(0));
    out.lines.inserted_after = count_lines(shader.text.substr(0, at));
  }
  out.text = shader.text.substr(0, at) + defines + shader.text.substr(at);
  out.lines.inserted = shader.lines.inserted + count_lines(defines);
  return out;
}

}  // namespace shadecheck
