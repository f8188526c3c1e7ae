// For the end-to-end tests: the shadecheck binary in a child process, as a user runs it.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace shadecheck::testing {

struct Outcome {
  int rc = -1;  // the exit code; -1 where the child did not exit (a signal) or did not start
  std::string out;  // stdout and stderr together
};

// Runs `env shadecheck args` through the shell.
inline Outcome shadecheck(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + " '" SHADECHECK_BINARY "' " + args + " 2>&1";
  Outcome r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace shadecheck::testing
