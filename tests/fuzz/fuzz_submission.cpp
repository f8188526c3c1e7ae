// libFuzzer target: the shader extractor for submitted .js / .html text (string concatenations,
// template literals, <script type="x-shader/..."> tags). Plain scanning: no input may recurse.
#include <cstddef>
#include <cstdint>
#include <string>

#include "shadecheck/errors.h"
#include "shadecheck/submission.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const shadecheck::Extracted e = shadecheck::extract_shaders(text, "input.js");
    if (e.vertex.text.size() > text.size() || e.fragment.text.size() > text.size()) __builtin_trap();
  } catch (const shadecheck::InputError&) {
  }
  return 0;
}
