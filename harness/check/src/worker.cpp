#include "worker.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

#include "shadecheck/process.h"
#include "shadecheck/webgl_backend.h"

namespace shadecheck::detail {

namespace {
// What a worker sends of a result (the parent knows the case, target, tolerance and ids itself)
nlohmann::json num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}
double num_of(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  if (j == "inf") return HUGE_VAL;
  if (j == "-inf") return -HUGE_VAL;
  if (j == "nan" || j.is_null()) return std::nan("");
  throw std::runtime_error("not a number");
}
nlohmann::json pixel_wire(const PixelError& p) {
  return {p.x, p.y, p.channel, num(p.expected), num(p.actual), num(p.error), num(p.band_lo), num(p.band_hi), num(p.excess)};
}
PixelError pixel_of(const nlohmann::json& j) {
  PixelError p;
  p.x = j.at(0).get<int>(), p.y = j.at(1).get<int>(), p.channel = std::clamp(j.at(2).get<int>(), 0, 3);
  p.expected = num_of(j.at(3)), p.actual = num_of(j.at(4)), p.error = num_of(j.at(5));
  p.band_lo = num_of(j.at(6)), p.band_hi = num_of(j.at(7)), p.excess = num_of(j.at(8));
  return p;
}
}  // namespace

nlohmann::json wire(const CaseResult& r, std::size_t job) {
  nlohmann::json j{{"job", job},
                   {"verdict", static_cast<int>(r.verdict)},
                   {"reason", r.reason},
                   {"log", r.log},
                   {"shader_hash", r.shader_hash},
                   {"vertex", r.vertex_path},
                   {"fragment", r.fragment_path},
                   {"time", {r.time.reference, r.time.compile, r.time.draw, r.time.compare, r.time.write}},
                   {"images", r.images},
                   {"image_hash", r.image_hash},
                   {"write_error", r.write_error},
                   {"cached", r.reference_cached}};
  if (r.has_compare) {
    const CompareResult& m = r.cmp;
    nlohmann::json worst = nlohmann::json::array();
    for (const PixelError& p : m.worst_pixels) worst.push_back(pixel_wire(p));
    j["cmp"] = {{"verdict", static_cast<int>(m.verdict)},
                {"reason", m.reason},
                {"unit", m.unit},
                {"counts", {m.full, m.partial, m.none, m.compared, m.undefined, m.over_fail, m.over_warn, m.nonfinite, m.missing, m.extra}},
                {"values", {num(m.max_error), num(m.mean_error), num(m.rms_error), num(m.psnr_db), num(m.max_band_width),
                            num(m.mean_band_width), num(m.max_excess), num(m.max_band_use), num(m.over_fail_percent)}},
                {"worst", pixel_wire(m.worst)},
                {"worst_pixels", worst}};
  }
  return j;
}
// Fills `r` (whose ids the parent set) from a worker's record; throws on a malformed one.
void unwire(const nlohmann::json& j, CaseResult& r) {
  const int v = j.at("verdict").get<int>();
  if (v < 0 || v > static_cast<int>(Verdict::timeout)) throw std::runtime_error("no such verdict");
  r.verdict = static_cast<Verdict>(v);
  r.reason = j.at("reason").get<std::string>();
  r.log = j.at("log").get<std::string>();
  r.shader_hash = j.at("shader_hash").get<std::string>();
  r.vertex_path = j.at("vertex").get<std::string>();
  r.fragment_path = j.at("fragment").get<std::string>();
  const nlohmann::json& t = j.at("time");
  r.time = {t.at(0).get<double>(), t.at(1).get<double>(), t.at(2).get<double>(), t.at(3).get<double>(), t.at(4).get<double>()};
  r.images = j.at("images").get<std::vector<std::string>>();
  r.image_hash = j.at("image_hash").get<std::string>();
  r.write_error = j.at("write_error").get<std::string>();
  r.reference_cached = j.value("cached", false);
  if (!j.contains("cmp")) return;
  const nlohmann::json& c = j.at("cmp");
  CompareResult& m = r.cmp;
  r.has_compare = true;
  m.verdict = static_cast<Verdict>(std::clamp(c.at("verdict").get<int>(), 0, static_cast<int>(Verdict::timeout)));
  m.reason = c.at("reason").get<std::string>();
  m.unit = c.at("unit").get<std::string>();
  const nlohmann::json& n = c.at("counts");
  std::size_t* counts[] = {&m.full, &m.partial, &m.none, &m.compared, &m.undefined, &m.over_fail, &m.over_warn, &m.nonfinite, &m.missing, &m.extra};
  for (std::size_t k = 0; k < std::size(counts); ++k) *counts[k] = n.at(k).get<std::size_t>();
  const nlohmann::json& x = c.at("values");
  double* values[] = {&m.max_error, &m.mean_error, &m.rms_error, &m.psnr_db, &m.max_band_width, &m.mean_band_width, &m.max_excess, &m.max_band_use, &m.over_fail_percent};
  for (std::size_t k = 0; k < std::size(values); ++k) *values[k] = num_of(x.at(k));
  m.worst = pixel_of(c.at("worst"));
  for (const nlohmann::json& p : c.at("worst_pixels")) m.worst_pixels.push_back(pixel_of(p));
}

std::string dump_line(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n"; }

namespace {
bool write_line(int fd, const std::string& line) {
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = write(fd, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

nlohmann::json driver_wire(const DriverInfo& d) {
  return {d.backend, d.context, d.vendor, d.renderer, d.version, d.glsl_version, d.mesa_version};
}
DriverInfo driver_of(const nlohmann::json& j) {
  return {j.at(0).get<std::string>(), j.at(1).get<std::string>(), j.at(2).get<std::string>(), j.at(3).get<std::string>(),
          j.at(4).get<std::string>(), j.at(5).get<std::string>(), j.at(6).get<std::string>()};
}

// The worker: opens the backend, says which driver it has, runs jobs from `first`, one line each.
[[noreturn]] void worker(const Suite& suite, const std::vector<Job>& jobs, std::size_t first, const RunOptions& opt, int fd,
                         pid_t parent) {
  // A group of its own, which the runner kills whole: a browser it started (the browser backend)
  // and that browser's helpers go with it, whatever they are stuck in
  setpgid(0, 0);
  die_with_parent(parent);
  signal(SIGINT, SIG_IGN);  // the parent decides what an interruption means
  signal(SIGTERM, SIG_DFL);
  signal(SIGPIPE, SIG_IGN);
  try {
    std::unique_ptr<Backend> backend;
    try {
      backend = open_any_backend(opt.backend, opt.backend_options);
    } catch (const std::exception& e) {
      write_line(fd, dump_line({{"error", e.what()}}));
      _exit(3);
    }
    if (!write_line(fd, dump_line({{"driver", driver_wire(backend->info())}}))) _exit(5);
    Renderer renderer(*backend);
    RunOptions local = opt;
    local.stop = nullptr;
    run_jobs(suite, jobs, first, renderer, local,
             [&](std::size_t k, const CaseResult& r) { return write_line(fd, dump_line(wire(r, k))); });
  } catch (const std::exception& e) {
    write_line(fd, dump_line({{"error", e.what()}}));
    _exit(3);
  }
  close(fd);
  _exit(0);
}

}  // namespace shadecheck::detail
