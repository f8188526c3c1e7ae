#include "shadecheck/grade.h"

#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "shadecheck/backend.h"
#include "shadecheck/browser.h"
#include "shadecheck/case_file.h"
#include "shadecheck/errors.h"
#include "shadecheck/profile.h"
#include "shadecheck/reference/mistakes.h"
#include "shadecheck/reference/raster.h"
#include "shadecheck/renderer.h"
#include "shadecheck/report.h"
#include "shadecheck/runner.h"
#include "shadecheck/precision.h"
#include "shadecheck/process.h"
#include "feedback.h"
#include "page_grade.h"
#include "shadecheck/safety.h"
#include "shadecheck/submission.h"

namespace shadecheck {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

namespace {

// A double that may be NaN or infinite (a shader's output can be): JSON has no such numbers, so
// those travel as strings.
nlohmann::json number_json(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}
nlohmann::json to_json(const CaseGrade& g) {
  return {{"name", g.name},     {"points", g.points},         {"max_points", g.max_points},      {"verdict", g.verdict},
          {"reason", g.reason}, {"attribution", g.attribution}, {"log", g.log},                  {"max_error", number_json(g.max_error)},
          {"images", g.images}, {"seconds", g.seconds},       {"mistake", g.mistake},            {"worst", g.worst},
          {"summary", g.summary}, {"where", g.where},         {"fix", g.fix},                    {"mistake_names", g.mistake_names},
          {"scene_findings", g.scene_findings}, {"drawing", g.drawing}};
}
// What a child sends as one line; a line that is not such a record is a message of its own,
// never an exception in the parent.
std::optional<CaseGrade> from_json(const std::string& line, std::string& why) {
  nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    why = "not JSON";
    return std::nullopt;
  }
  CaseGrade g;
  const auto text = [&](const char* k, std::string& out) {
    if (!j.contains(k)) return true;
    if (!j[k].is_string()) return false;
    out = j[k].get<std::string>();
    return true;
  };
  const auto number = [&](const char* k, double& out) {
    if (!j.contains(k)) return true;
    const nlohmann::json& v = j[k];
    if (v.is_number()) out = v.get<double>();
    else if (v == "nan") out = std::nan("");
    else if (v == "inf") out = HUGE_VAL;
    else if (v == "-inf") out = -HUGE_VAL;
    else if (v.is_null()) out = std::nan("");
    else return false;
    return true;
  };
  const auto texts = [&](const char* k, std::vector<std::string>& out) {
    if (!j.contains(k)) return true;
    if (!j[k].is_array()) return false;
    for (const auto& e : j[k]) {
      if (!e.is_string()) return false;
      out.push_back(e.get<std::string>());
    }
    return true;
  };
  const bool ok = text("name", g.name) && text("verdict", g.verdict) && text("reason", g.reason) &&
                  text("attribution", g.attribution) && text("log", g.log) && text("mistake", g.mistake) &&
                  text("summary", g.summary) && text("where", g.where) && text("fix", g.fix) &&
                  texts("mistake_names", g.mistake_names) && texts("scene_findings", g.scene_findings) && text("drawing", g.drawing) &&
                  number("points", g.points) && number("max_points", g.max_points) && number("max_error", g.max_error) &&
                  number("seconds", g.seconds) && texts("images", g.images) && texts("worst", g.worst);
  if (!ok || g.verdict.empty() || !std::isfinite(g.points) || !std::isfinite(g.max_points)) {
    why = "a record with missing or mistyped fields";
    return std::nullopt;
  }
  return g;
}
std::string line_of_json(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

// The context a submission's shaders are written for (precision.h); OSMesa makes desktop ones only
ContextApi grading_api(const Assignment& a, const GradeOptions& opt, const Submission& sub) {
  if (opt.backend != "egl") return ContextApi::gl_compat;
  return context_for_shaders(a.profile, sub.vertex, sub.fragment);
}

// "your fragment shader computes in mediump (shader.frag:2: precision mediump float;)", where a
// stage does and the context honours precision qualifiers (ES); empty otherwise
std::string mediump_stage(const Assignment& a, const GradeOptions& opt, const Submission& sub) {
  const ContextApi api = grading_api(a, opt, sub);
  if (api != ContextApi::gles2 && api != ContextApi::gles3) return {};
  for (const bool fragment : {true, false}) {
    const ShaderFile& f = fragment ? sub.fragment : sub.vertex;
    const DeclaredPrecision p = declared_precision(f, fragment);
    if (p.mediump)
      return fmt::format("your {} shader computes in mediump ({}:{}: {})", fragment ? "fragment" : "vertex", f.path, p.line,
                         p.what);
  }
  return {};
}

// In the child: grade cases [first, end) and write one JSON line per case as each finishes.
[[noreturn]] void child(const Assignment& a, const std::vector<CaseSpec>& cases, const Submission& sub, std::size_t first,
                        int fd, const GradeOptions& opt, const std::string& sub_dir, pid_t parent) {
  die_with_parent(parent);
  const rlim_t limit = static_cast<rlim_t>(a.memory_mb * 1024.0 * 1024.0);
  const rlimit rl{limit, limit};
  setrlimit(RLIMIT_AS, &rl);
  int rc = 0;
  std::size_t k = first;
  try {
    // Textbook shaders in the context they are written for: webgl-guide is GLSL ES 1.00 (GLES 2),
    // icg GLSL ES 3.00 (GLES 3)
    BackendOptions bo;
    bo.api = grading_api(a, opt, sub);
    const std::string mediump = mediump_stage(a, opt, sub);
    std::unique_ptr<Backend> backend;
    try {
      backend = open_backend(opt.backend, bo);
    } catch (const std::exception& e) {  // no context: the machine's fault, not the shader's
      const std::string why = a.memory_mb < 1e6 ? fmt::format("{} (the child's address space is limited to memory_mb = {:g} MiB)",
                                                              e.what(), a.memory_mb)
                                                : std::string(e.what());
      const std::string line = line_of_json({{"error", why}});
      (void)!write(fd, line.data(), line.size());
      _exit(3);
    }
    Renderer renderer(*backend);
    for (; k < cases.size(); ++k) {
      const auto t0 = Clock::now();
      CaseSpec c = cases[k];
      c.vertex = sub.vertex;
      c.fragment = sub.fragment;
      c.profile = a.profile;
      if (a.highp_required && !mediump.empty()) {
        CaseGrade g;
        g.name = c.name;
        g.max_points = a.cases[k].points;
        g.verdict = "fail";
        g.reason = "the assignment requires highp, and " + mediump;
        g.seconds = since(t0);
        const std::string line = line_of_json(to_json(g));
        if (write(fd, line.data(), line.size()) < 0) break;
        continue;
      }
      ref::Expected ex = expected_image(c, !mediump.empty());
      const std::string img_dir = opt.images ? sub_dir : std::string();
      CaseResult r = run_case(renderer, c, ex, nullptr, a.target, img_dir, opt.images ? ImageWriter(write_case_images) : ImageWriter(), true);
      CaseGrade g;
      g.name = c.name;
      g.max_points = a.cases[k].points;
      g.verdict = verdict_name(r.verdict);
      g.reason = r.reason;
      g.log = r.log;
      g.images = r.images;
      const bool ok = r.verdict == Verdict::pass || r.verdict == Verdict::warn || r.verdict == Verdict::undefined_only;
      if (r.has_compare) describe_drawing(c.scene, ex, r.cmp, r.actual, a.target, builtin_profile(a.profile)->eye_space(), ok, g);
      if (!r.term_left_out.empty()) {
        // the term's uniform is declared and unused: the shader leaves the term out
        for (ref::Mistake m : ref::all_mistakes())
          if (r.term_left_out == ref::mistake_name(m)) {
            g.mistake = ref::mistake_description(m);
            g.fix = ref::mistake_fix(m);
            g.mistake_names = {r.term_left_out};
          }
      }
      if (g.summary.empty()) g.summary = ok ? student_pass(r.verdict) : g.reason;
      g.points = ok ? g.max_points : 0.0;
      g.seconds = since(t0);
      const std::string line = line_of_json(to_json(g));
      if (write(fd, line.data(), line.size()) < 0) break;
    }
  } catch (const std::exception& e) {
    // The case's run failed inside the driver or for want of memory: a crash of this case; the
    // parent starts a fresh process for the rest
    CaseGrade g;
    g.name = cases[k].name;
    g.max_points = a.cases[k].points;
    g.verdict = "crash";
    g.reason = std::string("the run failed: ") + e.what();
    const std::string line = line_of_json(to_json(g));
    (void)!write(fd, line.data(), line.size());
    rc = 4;
  }
  close(fd);
  _exit(rc);
}

// A compile or interface error that every case got is said once, for the submission
void say_once(SubmissionGrade& g) {
  if (g.cases.size() < 2 || !g.message.empty()) return;
  const CaseGrade& first = g.cases.front();
  if (first.verdict != "compile-error" && first.verdict != "interface-error") return;
  for (const CaseGrade& c : g.cases)
    if (c.verdict != first.verdict || c.reason != first.reason) return;
  g.message = first.reason;
  g.log = first.log;
  for (CaseGrade& c : g.cases) {
    c.reason = first.verdict == "compile-error" ? "the shaders do not compile (the error is above, once for every case)"
                                                : "the shaders' interface does not fit the profile (above, once for every case)";
    c.summary = c.reason;
    c.log.clear();
  }
}

// Written whole or not at all (a temporary beside it, renamed over it)
void write_file(const std::string& path, const std::string& text) { write_file_atomic(path, text); }

// Each named mistake once for the submission, with the cases it shows in: cases that name a
// mistake in common are one finding, naming what all of them name (reflect(l, n) and a reversed
// v draw the same highlight; a case without one names the missing term as well)
void collect_findings(SubmissionGrade& g) {
  for (const CaseGrade& c : g.cases) {
    if (c.mistake_names.empty() || c.points >= c.max_points) continue;
    const auto shared = [&](const Finding& f) {
      return std::any_of(f.names.begin(), f.names.end(), [&](const std::string& n) {
        return std::find(c.mistake_names.begin(), c.mistake_names.end(), n) != c.mistake_names.end();
      });
    };
    auto it = std::find_if(g.findings.begin(), g.findings.end(), shared);
    if (it == g.findings.end()) {
      it = g.findings.insert(g.findings.end(), Finding{c.mistake_names, {}, c.fix, {}});
    } else {
      std::vector<std::string> both;
      for (const std::string& n : it->names)
        if (std::find(c.mistake_names.begin(), c.mistake_names.end(), n) != c.mistake_names.end()) both.push_back(n);
      it->names = both;
    }
    it->cases.push_back(c.name);
  }
  for (Finding& f : g.findings) {
    const std::vector<ref::Mistake> all = ref::all_mistakes();
    for (const std::string& n : f.names)
      for (ref::Mistake m : all)
        if (n == ref::mistake_name(m)) {
          if (f.what.empty()) f.fix = ref::mistake_fix(m);
          f.what += std::string(f.what.empty() ? "" : "; or, the same image: ") + ref::mistake_description(m);
        }
  }
}

std::string verdict_word(const CaseGrade& c) {
  if (c.verdict == "pass" || c.verdict == "undefined-only") return "correct";
  if (c.verdict == "warn") return "correct (quality warning)";
  if (c.verdict == "fail") return "wrong";
  return c.verdict;
}

// What a student reads about one case: what is wrong, where, what to change; a mistake already
// said for the submission is referred to, not repeated
std::string student_line(const CaseGrade& c) {
  if (!c.drawing.empty()) return c.summary;  // a whole page: its scene and its drawing, said apart
  if (!c.mistake.empty() && c.points < c.max_points) return "your image shows the known mistake named at the top";
  return c.summary.empty() ? c.reason : c.summary;
}
std::string student_text(const CaseGrade& c) {
  std::string out = verdict_word(c) + ": " + student_line(c);
  for (const std::string& f : c.scene_findings) out += "\nYour program's scene: " + f;
  if (!c.where.empty()) out += "\nWhere: " + c.where;
  return out;
}

// The course staff's view of a case: the comparator's reason, the terms, the worst pixels
std::string staff_text(const CaseGrade& c) {
  std::string out;
  if (!c.reason.empty() && c.reason != c.summary) out += "Comparator: " + c.reason + "\n";
  if (!c.attribution.empty()) out += "Terms: " + c.attribution + "\n";
  if (c.points < c.max_points && !c.worst.empty()) {
    out += "Worst pixels (image coordinates, origin top-left):\n";
    for (const std::string& w : c.worst) out += "  " + w + "\n";
  }
  return out;
}

std::string findings_text(const SubmissionGrade& g) {
  std::string out;
  for (const Finding& f : g.findings) {
    out += fmt::format("Your images look like a known mistake ({} of {} cases): {}.", f.cases.size(), g.cases.size(), f.what);
    if (!f.fix.empty()) out += " What to change: " + f.fix + ".";
    out += "\n";
  }
  return out;
}

// The whole grade, for scripts (every field of every case; findings by the catalogue's names)
nlohmann::json grade_json(const SubmissionGrade& g) {
  nlohmann::json cases = nlohmann::json::array(), findings = nlohmann::json::array();
  for (const CaseGrade& c : g.cases) cases.push_back(to_json(c));
  for (const Finding& f : g.findings) findings.push_back({{"names", f.names}, {"what", f.what}, {"fix", f.fix}, {"cases", f.cases}});
  return {{"schema", "shadecheck.grade"}, {"schema_version", 1},
          {"name", g.name},       {"path", g.path},   {"status", g.status}, {"message", g.message},
          {"score", g.score},     {"max_score", g.max_score}, {"notes", g.notes}, {"findings", findings},
          {"cases", cases},       {"seconds", g.seconds}};
}

// Gradescope's autograder results.json
nlohmann::json gradescope(const SubmissionGrade& g) {
  nlohmann::json tests = nlohmann::json::array();
  for (const CaseGrade& c : g.cases) {
    std::string out = student_text(c);
    if (const std::string staff = staff_text(c); !staff.empty()) out += "\n\nDetails:\n" + staff;
    if (!c.log.empty()) out += "\n" + c.log;
    tests.push_back({{"name", c.name},
                     {"score", c.points},
                     {"max_score", c.max_points},
                     {"status", c.points >= c.max_points ? "passed" : "failed"},
                     {"output", out},
                     {"visibility", "visible"}});
  }
  std::string output = g.status == "graded" ? fmt::format("{:g} of {:g} points", g.score, g.max_score) : g.message;
  if (const std::string f = findings_text(g); !f.empty()) output += "\n" + f;
  if (g.status == "graded" && !g.message.empty()) output += "\n" + g.message;
  if (!g.log.empty()) output += "\n" + g.log;
  for (const std::string& n : g.notes) output += "\nNote: " + n;
  return {{"score", g.score},
          {"execution_time", static_cast<int>(std::ceil(g.seconds))},
          {"output", output},
          {"visibility", "visible"},
          {"stdout_visibility", "hidden"},
          {"tests", tests}};
}

// The error map's colours (report.cpp's write_case_images), said beside every error map
std::string heat_legend(Target t) {
  const std::string unit = t == Target::rgba8 ? "1 LSB (1/255)" : "1e-5";
  return "<div class=\"legend\"><b>Error map:</b> "
         "<span class=\"sw\" style=\"background:#000\"></span> exact "
         "<span class=\"sw\" style=\"background:linear-gradient(90deg,#00f,#0f0)\"></span> off by up to " + unit +
         " <span class=\"sw\" style=\"background:linear-gradient(90deg,#ff0,#f00)\"></span> more than " + unit +
         " (red: ten times or more) "
         "<span class=\"sw\" style=\"background:#f0f\"></span> left open by GLSL (not compared) "
         "<span class=\"sw\" style=\"background:#595959\"></span> edge pixel (not compared) "
         "<span class=\"sw\" style=\"background:#141414\"></span> background</div>";
}

std::string html_report(const Assignment& a, const SubmissionGrade& g, const Submission* sub) {
  std::string h = "<!doctype html><meta charset=\"utf-8\"><title>" + html_escape(a.title + ": " + g.name) + "</title>\n";
  h += "<style>body{font-family:sans-serif;max-width:1100px;margin:auto;padding:0 12px}img{width:256px;"
       "image-rendering:pixelated;margin-right:6px}pre{background:#f4f4f4;padding:8px;overflow:auto}.pass{color:#070}"
       ".fail{color:#a00}.finding{background:#fff4e0;border-left:4px solid #e90;padding:6px 10px;margin:8px 0}"
       ".legend{font-size:90%;margin:4px 0 10px}.sw{display:inline-block;width:28px;height:12px;border:1px solid #888;"
       "vertical-align:middle;margin:0 3px 0 10px}details{margin:6px 0 14px}summary{cursor:pointer;color:#555}"
       "figure{display:inline-block;margin:0 8px 0 0}.ln{color:#999;user-select:none}</style>\n";
  h += "<h1>" + html_escape(a.title) + "</h1><h2>" + html_escape(g.name) + ": " +
       fmt::format("{:g} / {:g}", g.score, g.max_score) + "</h2>\n";
  for (const Finding& f : g.findings) {
    h += "<div class=\"finding\"><b>" + fmt::format("Your images look like a known mistake ({} of {} cases):", f.cases.size(),
                                                      g.cases.size()) +
         "</b> " + html_escape(f.what) + ".";
    if (!f.fix.empty()) h += "<br><b>What to change:</b> " + html_escape(f.fix) + ".";
    h += "</div>\n";
  }
  if (g.status == "graded" && g.score >= g.max_score && !g.cases.empty())
    h += "<p class=\"pass\"><b>Every case is correct.</b></p>\n";
  if (!g.message.empty()) h += "<p class=\"fail\">" + html_escape(g.message) + "</p>\n";
  if (!g.log.empty()) h += "<pre>" + html_escape(g.log) + "</pre>\n";
  for (const std::string& n : g.notes) h += "<p><i>Note:</i> " + html_escape(n) + "</p>\n";
  for (const CaseGrade& c : g.cases) {
    const bool ok = c.points >= c.max_points;
    h += "<h3 class=\"" + std::string(ok ? "pass" : "fail") + "\">" + html_escape(c.name) + ": " + html_escape(verdict_word(c)) +
         fmt::format(" ({:g} / {:g})", c.points, c.max_points) + "</h3>\n";
    h += "<p>" + html_escape(student_line(c)) + "</p>\n";
    if (!c.scene_findings.empty()) {
      h += "<p><b>Your program's scene, against the assignment's:</b></p><ul>";
      for (const std::string& f : c.scene_findings) h += "<li>" + html_escape(f) + "</li>";
      h += "</ul>\n";
    }
    if (!c.drawing.empty()) h += "<p><b>The drawing:</b> " + html_escape(c.drawing) + "</p>\n";
    if (!c.where.empty()) h += "<p><b>Where:</b> " + html_escape(c.where) + "</p>\n";
    std::string imgs;
    bool heat = false;
    for (const std::string& f : c.images) {
      if (f.size() <= 4 || f.compare(f.size() - 4, 4, ".png") != 0) continue;
      const std::string stem = fs::path(f).stem().string();
      if (stem == "coverage") continue;  // the staff's: which pixels are compared
      const std::string caption = stem == "expected" ? "expected" : stem == "actual" ? "yours" : stem == "error" ? "error map" : stem;
      heat = heat || stem == "error";
      imgs += "<figure><img src=\"" + html_escape(f) + "\" alt=\"" + html_escape(caption) + "\"><figcaption>" +
              html_escape(caption) + "</figcaption></figure>";
    }
    if (!imgs.empty()) h += "<div>" + imgs + "</div>\n";
    if (heat) h += heat_legend(a.runtime == "browser" ? Target::rgba8 : a.target) + "\n";  // a page: its 8-bit canvas
    const std::string staff = staff_text(c);
    if (!staff.empty() || !c.log.empty())
      h += "<details><summary>Details (the comparator's numbers)</summary><pre>" + html_escape(staff + c.log) + "</pre></details>\n";
  }
  if (sub) {
    // With the file's own line numbers, which the compile errors and reasons name
    const auto listing = [](const ShaderFile& f) {
      std::string out;
      std::istringstream in(f.text);
      int n = 0;
      for (std::string line; std::getline(in, line);) {
        ++n;
        out += fmt::format("<span class=\"ln\">{:>4}</span>  ", f.lines.to_file(n)) + html_escape(line) + "\n";
      }
      return out;
    };
    h += "<h3>Your vertex shader (" + html_escape(sub->vertex.path) + ")</h3><pre>" + listing(sub->vertex) + "</pre>\n";
    h += "<h3>Your fragment shader (" + html_escape(sub->fragment.path) + ")</h3><pre>" + listing(sub->fragment) + "</pre>\n";
  }
  return h;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

// Runs the cases of one submission in child processes: one for all while nothing goes wrong; a
// case that times out or crashes its child gets that verdict, and a fresh child takes the rest.
void run_isolated(const Assignment& a, const std::vector<CaseSpec>& cases, const Submission& sub, const GradeOptions& opt,
                  const std::string& sub_dir, SubmissionGrade& g) {
  std::size_t next = 0;
  while (next < cases.size()) {
    int fds[2];
    if (pipe(fds) != 0) throw EnvironmentError("cannot make a pipe for a child process");
    std::cout.flush();
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw EnvironmentError("cannot fork a child process");
    if (pid == 0) {
      close(fds[0]);
      child(a, cases, sub, next, fds[1], opt, sub_dir, parent);
    }
    close(fds[1]);
    std::string buf;
    bool restart = false;
    // The first case of a child also pays for the context and the compile; allow it 2 s more
    double budget = a.timeout_seconds + 2.0;
    auto started = Clock::now();
    while (next < cases.size() && !restart) {
      pollfd pfd{fds[0], POLLIN, 0};
      const double left = budget - since(started);
      const int ready = left > 0.0 ? poll(&pfd, 1, static_cast<int>(left * 1000.0)) : 0;
      if (ready == 0) {  // timeout: this case hangs
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
        close(fds[0]);
        CaseGrade c;
        c.name = cases[next].name;
        c.max_points = a.cases[next].points;
        c.verdict = "timeout";
        c.reason = fmt::format("no result within {:g} s: the shader hangs or is far too slow (killed)", a.timeout_seconds);
        c.seconds = since(started);
        g.cases.push_back(c);
        ++next;
        restart = true;
        break;
      }
      std::array<char, 4096> chunk{};
      const ssize_t n = read(fds[0], chunk.data(), chunk.size());
      if (n <= 0) {  // the child ended: done, or crashed
        int status = 0;
        waitpid(pid, &status, 0);
        // Status 4: the child reported its failed case itself and ended; the rest goes on
        const bool reported = WIFEXITED(status) && WEXITSTATUS(status) == 4;
        if (next < cases.size() && !reported) {
          CaseGrade c;
          c.name = cases[next].name;
          c.max_points = a.cases[next].points;
          c.verdict = "crash";
          c.reason = WIFSIGNALED(status)
                         ? fmt::format("the process running it died of signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)))
                         : fmt::format("the process running it exited with status {}", WEXITSTATUS(status));
          g.cases.push_back(c);
          ++next;
        }
        restart = true;
        close(fds[0]);
        break;
      }
      buf.append(chunk.data(), static_cast<std::size_t>(n));
      for (std::size_t nl = buf.find('\n'); nl != std::string::npos && next < cases.size(); nl = buf.find('\n')) {
        const std::string line = buf.substr(0, nl);
        buf.erase(0, nl + 1);
        const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
        if (j.is_object() && j.contains("error") && j["error"].is_string()) {
          // the child could not run at all (no context): the environment's fault
          kill(pid, SIGKILL);
          waitpid(pid, nullptr, 0);
          close(fds[0]);
          throw EnvironmentError(j["error"].get<std::string>());
        }
        std::string why;
        std::optional<CaseGrade> c = from_json(line, why);
        if (!c) {  // validated, never trusted: a garbled record is this case's crash
          c = CaseGrade{};
          c->verdict = "crash";
          c->reason = "the process grading it sent an unreadable result (" + why + ")";
        }
        // The parent's own names and points, whatever the child said
        c->name = cases[next].name;
        c->max_points = a.cases[next].points;
        c->points = std::clamp(c->points, 0.0, c->max_points);
        g.cases.push_back(*c);
        ++next;
        budget = a.timeout_seconds;
        started = Clock::now();
      }
    }
    // A child that timed out or ended has been reaped and its pipe closed above
    if (!restart) {
      close(fds[0]);
      waitpid(pid, nullptr, 0);
    }
  }
}

}  // namespace

std::vector<SubmissionGrade> grade(const Assignment& a, const std::vector<std::string>& paths, const GradeOptions& opt) {
  // The assignment's cases, from the library, with the model it requires and its constants
  const std::vector<CaseSpec> cases = assignment_cases(a);
  std::vector<std::string> subs;
  const bool browser = (opt.runtime.empty() ? a.runtime : opt.runtime) == "browser";
  for (const std::string& p : paths)
    for (const std::string& s : list_submissions(p, opt.single)) {
      // A batch of pages beside the book's lib/ (batch/alice, batch/bob, batch/lib): the pages'
      // library, served to each, not a submission
      if (browser && fs::path(s).filename() == "lib" && fs::is_directory(s)) continue;
      subs.push_back(s);
    }
  std::vector<SubmissionGrade> grades;
  if (browser) (void)find_chromium(opt.chromium);  // no browser: exit 2 with the package's name, before any grade
  // Folder names unique in the batch and safe (bob.js, bob.html and a folder bob are three
  // submissions: bob, bob-2, bob-3); the gradebook's own file name is taken
  std::set<std::string> taken{"gradebook.csv"};
  const auto gradebook = [&] {
    std::string csv = "submission,score,max_score,status";
    for (const CaseSpec& c : cases) csv += "," + csv_field(c.name);
    csv += "\n";
    for (const SubmissionGrade& g : grades) {
      csv += fmt::format("{},{:g},{:g},{}", csv_field(g.name), g.score, g.max_score, g.status);
      for (const CaseGrade& c : g.cases) csv += fmt::format(",{:g}", c.points);
      csv += "\n";
    }
    write_file(opt.out_dir + "/gradebook.csv", csv);
  };
  for (const std::string& path : subs) {
    const auto t0 = Clock::now();
    SubmissionGrade g;
    g.path = path;
    g.name = unique_folder_name(fs::path(path).stem().string(), taken);
    for (const AssignmentCase& ac : a.cases) g.max_score += ac.points;
    std::optional<Submission> sub;
    const std::string sub_dir = confined_path(opt.out_dir, g.name);
    if (browser) {
      grade_page(a, cases, path, opt, sub_dir, g, sub);
    } else try {
      sub = load_submission(path);
      g.notes = sub->notes;
      if (const std::string m = mediump_stage(a, opt, *sub); !m.empty())
        g.notes.push_back(m + (a.highp_required ? ": the assignment requires highp"
                                                : ": it is compared within what mediump allows (relative error 2^-10 per "
                                                  "operation, ESSL 3.20 section 4.7.3), not highp's"));
    } catch (const InputError& e) {
      g.status = std::string(e.what()).find("no shaders") != std::string::npos ? "no-shaders" : "input-error";
      g.message = e.what();
      for (std::size_t k = 0; k < cases.size(); ++k)
      {
        CaseGrade c;
        c.name = cases[k].name;
        c.max_points = a.cases[k].points;
        c.verdict = g.status;
        c.reason = "not graded: the submission's shaders were not found (why is said above, once)";
        g.cases.push_back(c);
      }
    }
    if (sub && !browser) run_isolated(a, cases, *sub, opt, sub_dir, g);
    say_once(g);
    collect_findings(g);
    for (const CaseGrade& c : g.cases) g.score += c.points;
    g.seconds = since(t0);
    // On disk the moment it exists: a killed batch keeps every finished submission
    write_file(sub_dir + "/results.json", gradescope(g).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    write_file(sub_dir + "/report.html", utf8_clean(html_report(a, g, sub ? &*sub : nullptr)));
    write_file(sub_dir + "/grade.json", grade_json(g).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    grades.push_back(std::move(g));
    gradebook();
  }
  if (grades.empty()) gradebook();
  return grades;
}

}  // namespace shadecheck
