#include "shadecheck/process.h"

#include <fcntl.h>
#include <malloc.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <utility>

#include "shadecheck/errors.h"

namespace shadecheck {

namespace fs = std::filesystem;

void die_with_parent(pid_t parent) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(1);  // the parent ended between fork() and prctl()
}

void keep_freed_memory() {
  // Blocks up to glibc's largest mmap threshold (32 MiB: a 1024x1024 image's array) come from
  // the heap, and the heap's top is not trimmed below 1 GiB of free memory
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

namespace {
void write_all(int fd, const std::string& text, const std::string& path) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw EnvironmentError("cannot write " + path + ": " + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
}
void make_parent(const std::string& path) {
  const fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw EnvironmentError("cannot make the folder " + dir.string() + ": " + ec.message());
}
}  // namespace

void write_file_atomic(const std::string& path, const std::string& text) {
  make_parent(path);
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw EnvironmentError("cannot write " + path + ": " + std::strerror(errno));
  try {
    write_all(fd, text, path);
  } catch (...) {
    close(fd);
    unlink(tmp.c_str());
    throw;
  }
  close(fd);
  if (rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    unlink(tmp.c_str());
    throw EnvironmentError("cannot write " + path + ": " + std::strerror(e));
  }
}

Journal::Journal(const std::string& path) : path_(path) {
  make_parent(path);
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw EnvironmentError("cannot write " + path + ": " + std::strerror(errno));
}
Journal::Journal(Journal&& o) noexcept : fd_(std::exchange(o.fd_, -1)), path_(std::move(o.path_)) {}
Journal& Journal::operator=(Journal&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) close(fd_);
    fd_ = std::exchange(o.fd_, -1);
    path_ = std::move(o.path_);
  }
  return *this;
}
Journal::~Journal() {
  if (fd_ >= 0) close(fd_);
}
void Journal::append(const std::string& line) {
  if (fd_ < 0) return;
  write_all(fd_, line + "\n", path_);
}

}  // namespace shadecheck
