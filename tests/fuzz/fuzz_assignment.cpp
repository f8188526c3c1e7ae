// libFuzzer target: the assignment loader (TOML -> Assignment). Every bad value ends in InputError
// with its line, never a crash or a silent default.
#include <cstddef>
#include <cstdint>
#include <string>

#include "shadecheck/errors.h"
#include "shadecheck/grade.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const shadecheck::Assignment a = shadecheck::load_assignment_text(text, SHADECHECK_SOURCE_DIR "/tests/data/grading/input.toml");
    if (a.cases.empty() || !(a.timeout_seconds > 0.0) || !(a.memory_mb >= shadecheck::kMinChildMemoryMb)) __builtin_trap();
    for (const auto& c : a.cases)
      if (!(c.points >= 0.0)) __builtin_trap();
  } catch (const shadecheck::InputError&) {
  }
  return 0;
}
