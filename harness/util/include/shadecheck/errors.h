// Errors that end a case or a run with exit code 2: bad input (a case file, a shader, a profile)
// or an unusable environment (no OSMesa, no EGL). Each names the file and line it is about.
#pragma once

#include <stdexcept>
#include <string>

namespace shadecheck {

struct Diagnostic {
  std::string file;  // empty where no file is concerned
  int line = 0;      // 0 where no line applies
  std::string message;

  // "cases/seed/cube.toml:12: unknown key 'lihgt'"
  [[nodiscard]] std::string str() const {
    std::string out;
    out.reserve(file.size() + message.size() + 16);
    out.append(file);
    if (!file.empty() && line > 0) out.append(":").append(std::to_string(line));
    if (!out.empty()) out.append(": ");
    out.append(message);
    return out;
  }
};

class InputError : public std::runtime_error {
 public:
  explicit InputError(Diagnostic d) : std::runtime_error(d.str()), diag_(std::move(d)) {}
  InputError(std::string file, int line, std::string message)
      : InputError(Diagnostic{std::move(file), line, std::move(message)}) {}
  [[nodiscard]] const Diagnostic& diagnostic() const { return diag_; }

 private:
  Diagnostic diag_;
};

class EnvironmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace shadecheck
