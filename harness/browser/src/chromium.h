// The browser's process and the two ends of the DevTools protocol's pipe, shared by the page
// capture (browser.cpp) and the WebGL backend (webgl_backend.cpp). Private to the browser layer.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "shadecheck/browser.h"
#include "shadecheck/errors.h"
#include "shadecheck/process.h"

namespace shadecheck::detail {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

// base64: the protocol carries bodies, buffers and pixels so
std::string base64_encode(const std::string& in);
std::vector<std::uint8_t> base64_decode(const std::string& in);

// A file's bytes, or nothing where it is not a readable file of at most `limit` bytes
std::string read_all(const fs::path& p, std::uintmax_t limit);

// The browser: its process and the two ends of the protocol's pipe
class Chromium {
 public:
  // `own_group`: the browser leads a process group of its own, which the destructor kills with
  // the helpers in it (a page's capture); false: it stays in its parent's group, for a parent
  // that is a worker process its runner kills with its whole group (the WebGL backend)
  Chromium(const std::string& program, const BrowserOptions& opt, bool own_group = true) : own_group_(own_group) {
    const char* tmp = std::getenv("TMPDIR");
    std::string t = std::string(tmp && *tmp ? tmp : "/tmp") + "/shadecheck-browser-XXXXXX";
    if (!mkdtemp(t.data())) throw EnvironmentError(fmt::format("cannot make a folder for the browser's profile in {}: {}",
                                                               tmp && *tmp ? tmp : "/tmp", std::strerror(errno)));
    dir_ = t;
    int to_browser[2], from_browser[2];
    if (pipe2(to_browser, O_CLOEXEC) != 0 || pipe2(from_browser, O_CLOEXEC) != 0)
      throw EnvironmentError(std::string("cannot make the browser's pipes: ") + std::strerror(errno));
    std::vector<std::string> args = {program,
                                     "--headless",
                                     "--remote-debugging-pipe",
                                     "--user-data-dir=" + dir_ + "/profile",
                                     "--no-first-run",
                                     "--no-default-browser-check",
                                     "--disable-background-networking",
                                     "--disable-component-update",
                                     "--disable-default-apps",
                                     "--disable-extensions",
                                     "--disable-sync",
                                     "--disable-breakpad",
                                     "--mute-audio",
                                     "--hide-scrollbars",
                                     // offline: nothing the page asks for leaves the machine (the harness
                                     // answers every request itself, below)
                                     "--host-resolver-rules=MAP * ~NOTFOUND",
                                     "--proxy-server=127.0.0.1:9",
                                     "--window-size=1024,1024"};
    if (opt.gl == "egl") {
      args.emplace_back("--use-angle=gl-egl");
      args.emplace_back("--use-gl=angle");
      args.emplace_back("--ignore-gpu-blocklist");  // llvmpipe is on the blocklist: without this, no WebGL at all
    } else {
      args.emplace_back("--use-angle=swiftshader");
      args.emplace_back("--enable-unsafe-swiftshader");
    }
    if (geteuid() == 0) args.emplace_back("--no-sandbox");  // Chromium refuses root with its sandbox
    args.emplace_back("about:blank");
    const std::string log = dir_ + "/stderr.txt";
    const pid_t parent = getpid();
    pid_ = fork();
    if (pid_ < 0) throw EnvironmentError(std::string("cannot start the browser: ") + std::strerror(errno));
    if (pid_ == 0) {
      if (own_group) setpgid(0, 0);
      die_with_parent(parent);
      // fd 3: what the browser reads (our commands); fd 4: what it writes
      const int in = dup(to_browser[0]), out = dup(from_browser[1]);
      dup2(in, 3);
      dup2(out, 4);
      const int devnull = open("/dev/null", O_RDONLY);
      if (devnull >= 0) dup2(devnull, 0);
      const int err = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      if (err >= 0) {
        dup2(err, 1);
        dup2(err, 2);
      }
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    if (own_group) setpgid(pid_, pid_);
    close(to_browser[0]);
    close(from_browser[1]);
    write_fd_ = to_browser[1];
    read_fd_ = from_browser[0];
    signal(SIGPIPE, SIG_IGN);
  }
  Chromium(const Chromium&) = delete;
  Chromium& operator=(const Chromium&) = delete;
  ~Chromium() {
    if (write_fd_ >= 0) close(write_fd_);
    if (read_fd_ >= 0) close(read_fd_);
    if (pid_ > 0) {
      // closing the pipe ends a well browser; a stuck one (a page looping) is killed with its children
      const auto until = Clock::now() + std::chrono::milliseconds(1500);
      int status = 0;
      while (waitpid(pid_, &status, WNOHANG) == 0) {
        if (Clock::now() > until) {
          if (own_group_) kill(-pid_, SIGKILL);
          kill(pid_, SIGKILL);
          waitpid(pid_, &status, 0);
          break;
        }
        usleep(20000);
      }
      if (own_group_) kill(-pid_, SIGKILL);  // helpers left in the group
    }
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }

  void send(const json& msg) {
    std::string text = msg.dump(-1, ' ', false, json::error_handler_t::replace);
    text.push_back('\0');
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = write(write_fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error("the browser closed its pipe");
      done += static_cast<std::size_t>(n);
    }
  }
  // The next message, or nothing by the deadline; throws when the browser has gone
  std::optional<json> receive(Clock::time_point deadline) {
    for (;;) {
      const std::size_t z = buffer_.find('\0');
      if (z != std::string::npos) {
        std::string one = buffer_.substr(0, z);
        buffer_.erase(0, z + 1);
        return json::parse(one, nullptr, false);
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) return std::nullopt;
      pollfd p{read_fd_, POLLIN, 0};
      const int r = poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) continue;
      char chunk[65536];
      const ssize_t n = read(read_fd_, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error("the browser ended" + stderr_tail());
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  [[nodiscard]] std::string stderr_tail() const {
    std::string text = read_all(dir_ + "/stderr.txt", 1 << 20);
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);)
      if (l.find("WARNING:") == std::string::npos && !l.empty()) lines.push_back(l);
    if (lines.empty()) return {};
    return ": " + lines.back();
  }

 private:
  pid_t pid_ = -1;
  bool own_group_ = true;
  int write_fd_ = -1, read_fd_ = -1;
  std::string dir_, buffer_;
};

}  // namespace shadecheck::detail
