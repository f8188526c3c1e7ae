#include "shadecheck/report.h"

#include "shadecheck/errors.h"
#include "shadecheck/process.h"
#include "shadecheck/safety.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <pugixml.hpp>

namespace shadecheck {

namespace fs = std::filesystem;

namespace {

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

std::string error_text(const CaseResult& r) {
  if (!r.has_compare) return {};
  if (r.cmp.compared == 0) return "no compared pixels";
  static const char* ch = "RGBA";
  const PixelError& w = r.cmp.worst;
  return fmt::format("max {:.3g} {} @ ({}, {}, {})", r.cmp.max_error, r.cmp.unit, w.x, w.y, ch[w.channel]);
}

}  // namespace

std::string terminal_line(const CaseResult& r) {
  std::string status = upper(verdict_name(r.verdict));
  if (!r.mutant.empty()) {
    if (r.verdict == Verdict::fail) status = "CAUGHT";
    else if (r.verdict == Verdict::pass || r.verdict == Verdict::warn) status = "SURVIVED";
  }
  std::string line = fmt::format("{:<15} {:<66} {:<32} {:>8.1f} ms", status, r.id, error_text(r), r.time.total() * 1e3);
  if (r.verdict != Verdict::pass) line += "\n" + std::string(16, ' ') + terminal_safe(r.reason);
  if (!r.write_error.empty()) line += "\n" + std::string(16, ' ') + "images not written: " + terminal_safe(r.write_error);
  if (r.verdict == Verdict::fail && r.has_compare && r.cmp.compared > 0 && r.cmp.reason.find("@ (") == std::string::npos) {
    static const char* ch = "RGBA";
    const PixelError& w = r.cmp.worst;
    line += fmt::format("\n{}worst pixel @ ({}, {}, {}): expected {:.6g}, actual {:.6g}", std::string(16, ' '), w.x, w.y,
                        ch[w.channel], w.expected, w.actual);
  }
  if (!r.log.empty()) {
    std::string log = terminal_safe(r.log);
    while (!log.empty() && log.back() == '\n') log.pop_back();
    std::string indented;
    std::size_t start = 0;
    while (start <= log.size()) {
      const std::size_t end = log.find('\n', start);
      indented += "\n" + std::string(16, ' ') + "| " + log.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (end == std::string::npos) break;
      start = end + 1;
    }
    line += indented;
  }
  return line;
}

std::string time_line(const RunReport& rep, const std::string& images_note) {
  Timings t;
  std::size_t with_images = 0, from_cache = 0;
  for (const CaseResult& r : rep.results) {
    from_cache += r.reference_cached;
    t.reference += r.time.reference, t.compile += r.time.compile, t.draw += r.time.draw;
    t.compare += r.time.compare, t.write += r.time.write;
    with_images += !r.images.empty();
  }
  std::string s = fmt::format("Time: reference {:.2f} s{}, compile {:.2f} s, draw {:.2f} s, compare {:.2f} s, write {:.2f} s",
                              t.reference,
                              from_cache ? fmt::format(" ({} expected images from the reference cache)", from_cache) : "",
                              t.compile, t.draw, t.compare, t.write);
  if (!images_note.empty()) s += fmt::format(" (images for {} of {} runs: {})", with_images, rep.results.size(), images_note);
  return s;
}

std::string summary_line(const RunReport& rep) {
  int pass = 0, warn = 0, fail = 0, other = 0, na = 0, undef = 0;
  for (const CaseResult& r : rep.results) {
    if (!r.mutant.empty()) continue;
    switch (r.verdict) {
      case Verdict::pass: ++pass; break;
      case Verdict::warn: ++warn; break;
      case Verdict::fail: ++fail; break;
      case Verdict::not_applicable: ++na; break;
      case Verdict::undefined_only: ++undef; break;
      default: ++other; break;
    }
  }
  int run = 0, caught = 0;
  for (const MutantSummary& m : rep.mutants) {
    if (m.runs == 0) continue;
    ++run;
    if (m.caught()) ++caught;
  }
  std::string s = fmt::format("Summary: {} pass, {} warn, {} fail", pass, warn, fail);
  if (undef) s += fmt::format(", {} undefined only", undef);
  if (na) s += fmt::format(", {} not applicable", na);
  if (other) s += fmt::format(", {} errors", other);
  if (run) s += fmt::format("; mutants: {} of {} caught (mutation score {:.0f}%)", caught, run, 100.0 * caught / run);
  if (!rep.input_errors.empty()) s += fmt::format("; {} bad input file(s)", rep.input_errors.size());
  s += fmt::format("; wall time {:.2f} s", rep.wall_seconds);
  return s;
}

namespace {
nlohmann::json tolerance_json(const Tolerance& t, const std::string& unit) {
  nlohmann::json j{{"mode", tolerance_mode_name(t.mode)}, {"unit", unit}, {"fail_percent", t.fail_percent}};
  if (t.mode == ToleranceMode::threshold) j["fail"] = t.fail;
  if (std::isfinite(t.warn)) j["warn"] = t.warn;
  if (std::isfinite(t.hard_fail)) j["hard_fail"] = t.hard_fail;
  return j;
}
nlohmann::json pixel_json(const PixelError& p) {
  static const char* ch[] = {"R", "G", "B", "A"};
  return {{"x", p.x}, {"y", p.y}, {"channel", ch[p.channel]}, {"expected", p.expected}, {"actual", p.actual},
          {"error", std::isfinite(p.error) ? nlohmann::json(p.error) : nlohmann::json("inf")}};
}
double finite_or(double v, double fallback) { return std::isfinite(v) ? v : fallback; }
}  // namespace

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

nlohmann::json results_json(const RunReport& rep) {
  nlohmann::json j;
  j["schema"] = "shadecheck.results";
  j["schema_version"] = kResultsSchemaVersion;
  j["shadecheck_version"] = SHADECHECK_VERSION;
  j["producer"] = {{"backend", rep.driver.backend},     {"context", rep.driver.context},
                   {"gl_vendor", rep.driver.vendor},    {"gl_renderer", rep.driver.renderer},
                   {"gl_version", rep.driver.version},  {"glsl_version", rep.driver.glsl_version},
                   {"mesa_version", rep.driver.mesa_version}, {"cpu", rep.cpu},
                   {"lp_num_threads", rep.lp_num_threads}};
  j["wall_seconds"] = rep.wall_seconds;
  j["context_seconds"] = rep.context_seconds;
  j["load_seconds"] = rep.load_seconds;
  j["exit_code"] = rep.exit_code();
  j["input_errors"] = rep.input_errors;
  nlohmann::json cases = nlohmann::json::array();
  for (const CaseResult& r : rep.results) cases.push_back(case_json(r));
  j["results"] = std::move(cases);
  nlohmann::json mutants = nlohmann::json::array();
  for (const MutantSummary& m : rep.mutants)
    mutants.push_back({{"name", m.name}, {"mistake", m.mistake}, {"file", m.file}, {"runs", m.runs},
                       {"failed_runs", m.failed}, {"caught", m.caught()}});
  j["mutants"] = std::move(mutants);
  if (!rep.interrupted.empty()) j["interrupted"] = rep.interrupted;
  j["planned_runs"] = rep.planned;
  return j;
}

nlohmann::json case_json(const CaseResult& r) {
    nlohmann::json c{{"id", r.id},
                     {"case", r.case_name},
                     {"case_file", r.case_file},
                     {"case_hash", r.case_hash},
                     {"shader_hash", r.shader_hash},
                     {"vertex_shader", r.vertex_path},
                     {"fragment_shader", r.fragment_path},
                     {"target", target_name(r.target)},
                     {"effects", r.effects},
                     {"verdict", verdict_name(r.verdict)},
                     {"reason", r.reason},
                     {"seconds", {{"reference", r.time.reference}, {"compile", r.time.compile}, {"draw", r.time.draw},
                                  {"compare", r.time.compare}, {"write", r.time.write}}},
                     {"reference_cached", r.reference_cached},
                     {"images", r.images},
                     {"image_hash", r.image_hash}};
    if (!r.mutant.empty()) c["mutant"] = {{"name", r.mutant}, {"mistake", r.mistake}};
    if (!r.log.empty()) c["driver_log"] = r.log;
    if (r.has_compare) {
      const CompareResult& m = r.cmp;
      nlohmann::json worst = nlohmann::json::array();
      for (const PixelError& p : m.worst_pixels) worst.push_back(pixel_json(p));
      c["tolerance"] = tolerance_json(r.tolerance, m.unit);
      c["metrics"] = {{"unit", m.unit},
                      {"pixels", {{"full", m.full}, {"partial", m.partial}, {"none", m.none},
                                  {"compared", m.compared}, {"undefined", m.undefined}}},
                      {"max_error", finite_or(m.max_error, -1.0)},
                      {"mean_error", m.mean_error},
                      {"rms_error", m.rms_error},
                      {"psnr_db", std::isfinite(m.psnr_db) ? nlohmann::json(m.psnr_db) : nlohmann::json("inf")},
                      {"over_fail", m.over_fail},
                      {"over_fail_percent", m.over_fail_percent},
                      {"over_warn", m.over_warn},
                      {"max_band_width", m.max_band_width},
                      {"mean_band_width", m.mean_band_width},
                      {"max_excess", finite_or(m.max_excess, -1.0)},
                      {"max_band_use", std::isfinite(m.max_band_use) ? nlohmann::json(m.max_band_use) : nlohmann::json()},
                      {"nonfinite", m.nonfinite},
                      {"coverage_missing", m.missing},
                      {"coverage_extra", m.extra},
                      {"worst_pixels", worst}};
    }
    if (!r.write_error.empty()) c["write_error"] = r.write_error;
    return c;
}

void write_results_json(const RunReport& rep, const std::string& path, const nlohmann::json& extra) {
  nlohmann::json j = results_json(rep);
  for (const auto& [k, v] : extra.items()) j[k] = v;
  write_file_atomic(path, j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

std::string effects_matrix_markdown(const Suite& suite) {
  using namespace ref;
  std::string out = "| case | lights |";
  std::string rule = "|---|---:|";
  for (int i = 0; i < kEffectCount; ++i) {
    out += std::string(" ") + effect_name(static_cast<Effect>(1u << i)) + " |";
    rule += ":-:|";
  }
  out += " mesh | camera |\n" + rule + "---|---|\n";
  for (const CaseSpec& c : suite.cases) {
    const Effects fx = derive_effects(c.scene);
    out += fmt::format("| `{}` | {} |", c.name, fx.light_count);
    for (int i = 0; i < kEffectCount; ++i) out += fx.has(static_cast<Effect>(1u << i)) ? " x |" : "   |";
    out += fmt::format(" {} | {} |\n", c.scene.mesh.name, c.scene.camera.orthographic ? "orthographic" : "perspective");
  }
  return out;
}

std::string case_list(const Suite& suite) {
  std::string out;
  for (const CaseSpec& c : suite.cases)
    out += fmt::format("{:<44} {:<12} {}\n", c.name, c.profile, derive_effects(c.scene).describe());
  for (const MutantSpec& m : suite.mutants) out += fmt::format("{:<44} {:<12} mutant: {}\n", m.name, m.profile, m.mistake);
  return out;
}

namespace {

// A journal (results.jsonl, what `run` appends as it goes) as a results document: what a run
// that was killed left is readable by everything that reads results.json.
nlohmann::json results_of_journal(const std::string& path, std::istream& in) {
  nlohmann::json j{{"schema", "shadecheck.results"}, {"schema_version", kResultsSchemaVersion}, {"input_errors", nlohmann::json::array()},
                   {"mutants", nlohmann::json::array()}, {"journal", path}};
  nlohmann::json results = nlohmann::json::array();
  std::string line;
  bool ended = false;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    nlohmann::json e = nlohmann::json::parse(line, nullptr, false);
    if (e.is_discarded() || !e.is_object()) {
      // A line cut by the kill is the journal's last; anywhere else the file is damaged
      if (in.peek() == EOF) break;
      throw InputError(path, n, "not a journal line (JSON object)");
    }
    if (n == 1) {
      if (e.value("schema", "") != "shadecheck.journal") throw InputError(path, 1, "not a shadecheck journal");
      if (e.value("schema_version", 0) > kJournalSchemaVersion)
        throw InputError(path, 1, fmt::format("journal schema version {} is newer than this shadecheck reads ({})",
                                              e.value("schema_version", 0), kJournalSchemaVersion));
      for (const char* k : {"shadecheck_version", "selection"})
        if (e.contains(k)) j[k] = e[k];
      continue;
    }
    if (e.contains("producer")) {
      j["producer"] = e["producer"];
    } else if (e.contains("input_error") && e["input_error"].is_string()) {
      j["input_errors"].push_back(e["input_error"]);
    } else if (e.contains("end") && e["end"].is_object()) {
      ended = true;
      for (const auto& [k, v] : e["end"].items()) j[k] = v;
    } else if (e.contains("id") && e.contains("verdict")) {
      results.push_back(std::move(e));
    } else {
      throw InputError(path, n, "a journal line that is neither a producer, a result nor the end");
    }
  }
  j["results"] = std::move(results);
  if (!ended) {
    j["interrupted"] = "the journal has no end: the run was killed or is still going";
    j["exit_code"] = 2;
  }
  return j;
}

}  // namespace

nlohmann::json read_results_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "not a results file (no such regular file)");
  if (fs::file_size(path, ec) > (1u << 30)) throw InputError(path, 0, "a results file over 1 GiB");
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot read the results file");
  if (fs::path(path).extension() == ".jsonl") return results_of_journal(path, in);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, 0, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("schema", "") != "shadecheck.results")
    throw InputError(path, 0, "not a shadecheck results file (schema shadecheck.results)");
  if (j.value("schema_version", 0) > kResultsSchemaVersion)
    throw InputError(path, 0, fmt::format("results schema version {} is newer than this shadecheck reads ({})",
                                          j.value("schema_version", 0), kResultsSchemaVersion));
  return j;
}

void write_results_csv(const RunReport& rep, const std::string& path) {
  const auto field = [](const std::string& v) {
    if (v.find_first_of(",\"\n") == std::string::npos) return v;
    std::string o = "\"";
    for (char c : v) o += c == '"' ? std::string("\"\"") : std::string(1, c);
    return o + "\"";
  };
  std::string out = "id,case,target,mutant,status,seconds,max_error,unit,image_hash\n";
  for (const CaseResult& r : rep.results)
    out += fmt::format("{},{},{},{},{},{:.4f},{},{},{}\n", field(r.id), field(r.case_name), target_name(r.target),
                       field(r.mutant), verdict_name(r.verdict), r.time.total(),
                       r.has_compare ? fmt::format("{:.6g}", r.cmp.max_error) : "", r.has_compare ? r.cmp.unit : "",
                       r.image_hash);
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream f(path);
  f << out;
  if (!f) throw EnvironmentError("cannot write " + path);
}

void write_junit_xml(const RunReport& rep, const std::string& path) {
  pugi::xml_document doc;
  pugi::xml_node root = doc.append_child("testsuites");
  root.append_attribute("name") = "shadecheck";
  root.append_attribute("time") = rep.wall_seconds;
  const auto suite = [&](const char* name) {
    pugi::xml_node s = root.append_child("testsuite");
    s.append_attribute("name") = name;
    pugi::xml_node props = s.append_child("properties");
    const std::pair<const char*, std::string> p[] = {
        {"backend", rep.driver.backend}, {"context", rep.driver.context}, {"gl_renderer", rep.driver.renderer},
        {"gl_version", rep.driver.version}, {"mesa_version", rep.driver.mesa_version}, {"cpu", rep.cpu},
        {"lp_num_threads", rep.lp_num_threads}};
    for (const auto& [k, v] : p) {
      pugi::xml_node prop = props.append_child("property");
      prop.append_attribute("name") = k;
      prop.append_attribute("value") = v.c_str();
    }
    return s;
  };
  const auto count = [](pugi::xml_node s, int tests, int failures, int errors, int skipped, double time) {
    s.append_attribute("tests") = tests;
    s.append_attribute("failures") = failures;
    s.append_attribute("errors") = errors;
    s.append_attribute("skipped") = skipped;
    s.append_attribute("time") = time;
  };
  pugi::xml_node cases = suite("cases");
  int tests = 0, failures = 0, errors = 0, skipped = 0;
  double time = 0.0;
  for (const std::string& e : rep.input_errors) {
    pugi::xml_node tc = cases.append_child("testcase");
    tc.append_attribute("classname") = "input";
    tc.append_attribute("name") = e.substr(0, e.find(':')).c_str();
    tc.append_child("error").append_attribute("message") = e.c_str();
    ++tests;
    ++errors;
  }
  for (const CaseResult& r : rep.results) {
    pugi::xml_node tc = cases.append_child("testcase");
    tc.append_attribute("classname") = r.case_name.c_str();
    tc.append_attribute("name") = (std::string(target_name(r.target)) + (r.mutant.empty() ? "" : "@" + r.mutant)).c_str();
    tc.append_attribute("file") = r.case_file.c_str();
    tc.append_attribute("time") = r.time.total();
    time += r.time.total();
    ++tests;
    const std::string msg = std::string(verdict_name(r.verdict)) + ": " + r.reason;
    // A mutant's run is expected to fail: only the mutant's summary below can fail
    const bool expected_failure = !r.mutant.empty();
    switch (r.verdict) {
      case Verdict::fail:
      case Verdict::crash:
      case Verdict::timeout:
        if (!expected_failure) {
          pugi::xml_node f = tc.append_child("failure");
          f.append_attribute("message") = msg.c_str();
          f.append_attribute("type") = verdict_name(r.verdict);
          ++failures;
        } else {
          tc.append_child("system-out").text() = msg.c_str();
        }
        break;
      case Verdict::compile_error:
      case Verdict::interface_error:
      case Verdict::case_error: {
        pugi::xml_node f = tc.append_child("error");
        f.append_attribute("message") = msg.c_str();
        f.append_attribute("type") = verdict_name(r.verdict);
        if (!r.log.empty()) f.text() = r.log.c_str();
        ++errors;
        break;
      }
      case Verdict::not_applicable:
        tc.append_child("skipped").append_attribute("message") = r.reason.c_str();
        ++skipped;
        break;
      default: tc.append_child("system-out").text() = msg.c_str(); break;
    }
  }
  count(cases, tests, failures, errors, skipped, time);
  pugi::xml_node mutants = suite("mutants");
  int mt = 0, mf = 0, ms = 0;
  for (const MutantSummary& m : rep.mutants) {
    pugi::xml_node tc = mutants.append_child("testcase");
    tc.append_attribute("classname") = "mutants";
    tc.append_attribute("name") = m.name.c_str();
    tc.append_attribute("file") = m.file.c_str();
    ++mt;
    if (m.runs == 0) {
      tc.append_child("skipped").append_attribute("message") = "no case of this run applies to it";
      ++ms;
    } else if (!m.caught()) {
      tc.append_child("failure").append_attribute("message") =
          fmt::format("mutant not caught ({}): passed all {} runs", m.mistake, m.runs).c_str();
      ++mf;
    } else {
      tc.append_child("system-out").text() = fmt::format("caught ({}): failed {} of {} runs", m.mistake, m.failed, m.runs).c_str();
    }
  }
  count(mutants, mt, mf, 0, ms, 0.0);
  fs::create_directories(fs::path(path).parent_path());
  if (!doc.save_file(path.c_str(), "  ")) throw EnvironmentError("cannot write " + path);
}

void write_image(const std::string& path, int width, int height, int channels, const float* data) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw EnvironmentError("OpenImageIO cannot write " + path + ": " + OIIO::geterror());
  const bool exr = fs::path(path).extension() == ".exr";
  OIIO::ImageSpec spec(width, height, channels, exr ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, data) || !out->close())
    throw EnvironmentError("OpenImageIO cannot write " + path + ": " + out->geterror());
}

std::vector<std::string> write_case_images(const std::string& dir, const ref::Expected& ex, const Image& actual,
                                           const CompareResult& cmp, Target target, const Tolerance& tol) {
  if (!ex.unwritten_background.empty())  // a read from the cache that only a comparison may use
    throw std::logic_error("write_case_images: the expected image's background is not written (ref::write_background)");
  fs::create_directories(dir);
  const int w = ex.width, h = ex.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<std::string> written;
  const auto put = [&](const std::string& name, int channels, const std::vector<float>& data) {
    write_image(dir + "/" + name, w, h, channels, data.data());
    written.push_back(name);
  };
  std::vector<float> expected(4 * n);
  for (std::size_t i = 0; i < 4 * n; ++i) expected[i] = static_cast<float>(ex.value[i]);
  put("expected.png", 4, expected);
  put("actual.png", 4, actual.rgba);
  if (target == Target::rgba32f) {
    put("expected.exr", 4, expected);
    put("actual.exr", 4, actual.rgba);
  }
  // Heat map: black = no error; blue -> green up to the fail threshold; yellow -> red above it,
  // saturating at 10x. Partial pixels grey, background dark grey.
  std::vector<float> heat(3 * n), mask(3 * n);
  const double limit = tol.fail > 0.0 ? tol.fail : (target == Target::rgba8 ? 1.0 : 1e-5);
  for (std::size_t i = 0; i < n; ++i) {
    float* hp = &heat[3 * i];
    float* mp = &mask[3 * i];
    switch (ex.coverage[i]) {
      case ref::Coverage::none: hp[0] = hp[1] = hp[2] = 0.08f; mp[0] = mp[1] = mp[2] = 0.0f; break;
      case ref::Coverage::partial: hp[0] = hp[1] = hp[2] = 0.35f; mp[0] = mp[1] = mp[2] = 0.5f; break;
      case ref::Coverage::full: {
        mp[0] = mp[1] = mp[2] = 1.0f;
        if (!ex.undefined.empty() && ex.undefined[i]) {
          hp[0] = 1.0f; hp[1] = 0.0f; hp[2] = 1.0f;  // magenta: undefined by the specification
          mp[1] = 0.0f;
          break;
        }
        const double e = cmp.error_map.empty() ? 0.0 : static_cast<double>(cmp.error_map[i]);
        if (e <= limit) {
          const auto t = static_cast<float>(e / limit);
          hp[0] = 0.0f; hp[1] = t; hp[2] = 1.0f - t;
          if (e == 0.0) hp[2] = 0.0f;
        } else {
          const auto t = static_cast<float>(std::min(1.0, (e / limit - 1.0) / 9.0));
          hp[0] = 1.0f; hp[1] = 1.0f - t; hp[2] = 0.0f;
        }
        break;
      }
    }
  }
  put("error.png", 3, heat);
  put("coverage.png", 3, mask);
  return written;
}

}  // namespace shadecheck
