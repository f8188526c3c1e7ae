// libFuzzer target: the OBJ reader (tinyobjloader plus our index and value checks).
#include <cstddef>
#include <cstdint>
#include <string>

#include "shadecheck/case_file.h"
#include "shadecheck/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const shadecheck::ref::Mesh m = shadecheck::parse_obj_text(text, "input.obj");
    // What the loader returns is usable: every index names a vertex
    for (std::uint32_t i : m.indices)
      if (i >= m.positions.size() || m.positions.size() != m.normals.size()) __builtin_trap();
  } catch (const shadecheck::InputError&) {
  }
  return 0;
}
