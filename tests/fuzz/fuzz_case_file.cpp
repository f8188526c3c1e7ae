// libFuzzer target: the case-file loader (TOML -> CaseSpec / MutantSpec). Bad input must end in
// InputError (file:line and a message), never a crash, a hang or an unbounded allocation.
#include <cstddef>
#include <cstdint>
#include <string>

#include "shadecheck/case_file.h"
#include "shadecheck/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  shadecheck::Suite suite;
  try {
    // Relative shader and mesh paths resolve under the library, so the corpus's own references work
    shadecheck::load_text(text, SHADECHECK_SOURCE_DIR "/cases/fuzz/input.toml", suite);
  } catch (const shadecheck::InputError& e) {
    if (e.diagnostic().message.empty()) __builtin_trap();  // every error says what is wrong
  }
  return 0;
}
