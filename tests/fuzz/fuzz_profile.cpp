// libFuzzer target: the user profile parser (TOML -> Profile: names -> model quantities, aliases).
#include <cstddef>
#include <cstdint>
#include <string>

#include "shadecheck/errors.h"
#include "shadecheck/profile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const shadecheck::Profile p = shadecheck::parse_profile_text(text, "input.toml");
    // What it returns is usable: a name, and every alias names one of its entries
    if (p.name.empty()) __builtin_trap();
    for (const auto& [alias, canonical] : p.aliases)
      if (!p.find(alias)) __builtin_trap();
  } catch (const shadecheck::InputError&) {
  }
  return 0;
}
