// Child processes and files that survive faults: a child dies with its parent (a grader or a
// runner killed by a job runner must not leave its children spinning), and a file is written
// whole or not at all.
#pragma once

#include <sys/types.h>

#include <string>

namespace shadecheck {

// In a child just after fork(): SIGKILL when `parent` (the pid before the fork) ends, and end
// now if it already has.
void die_with_parent(pid_t parent);

// Keeps the memory of freed images in the process for the next one: a reference render holds
// some 400 bytes a pixel in fresh arrays, and allocated from new pages each time (glibc returns
// large freed blocks to the kernel at once) it spent more time in page faults than in
// rasterising (a 256x256 per-vertex case: 18 ms against 6 ms with the memory kept). Called by
// the programs' main(), not by the libraries.
void keep_freed_memory();

// Writes `text` to a temporary file beside `path`, then renames it over `path`: a reader sees
// the old file or the new one, never half of one. Creates the folder. Throws EnvironmentError.
void write_file_atomic(const std::string& path, const std::string& text);

// Appends lines to a file as they come, each with one write() to a descriptor opened O_APPEND:
// what was appended is on disk (in the kernel's cache) even if the process is killed the next
// moment.
class Journal {
 public:
  Journal() = default;
  // Creates or truncates `path` (and its folder); throws EnvironmentError naming it.
  explicit Journal(const std::string& path);
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  Journal(Journal&& other) noexcept;
  Journal& operator=(Journal&& other) noexcept;
  ~Journal();
  [[nodiscard]] bool open() const { return fd_ >= 0; }
  // One line (a newline is added); throws EnvironmentError when it cannot be written.
  void append(const std::string& line);
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace shadecheck
