// shadecheck grade: submissions as students hand them in, against an assignment (docs/grading.md).
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include <cerrno>
#include <sys/wait.h>

#include "shadecheck/grade.h"
#include "shadecheck/process.h"
#include "shadecheck/safety.h"

namespace shadecheck::cli {

namespace {
std::size_t open_descriptors() {
  std::error_code ec;
  std::size_t n = 0;
  for (std::filesystem::directory_iterator it("/proc/self/fd", ec), end; !ec && it != end; it.increment(ec)) ++n;
  return n;
}

}  // namespace

// shadecheck grade: its options, bound to the members, and what runs it
struct GradeCommand {
  std::string assignment_file;
  std::vector<std::string> submissions;
  GradeOptions gopt;
  bool grade_no_images = false, gradescope = false, check_only = false;
  CLI::Option* grade_out = nullptr;

  CLI::App* add(CLI::App& app) {
    CLI::App* grade = app.add_subcommand("grade", "Grade student submissions against an assignment");
    grade->add_option("--assignment", assignment_file, "the assignment file (docs/grading.md)")->required();
    grade->add_option("submissions", submissions,
                      "a submission (a folder at any depth, a page or script file), or a folder of folders (a batch)");
    grade_out =
        grade->add_option("--out", gopt.out_dir, "where results.json, report.html and gradebook.csv go")->capture_default_str();
    grade->add_flag("--gradescope", gradescope,
                    "Gradescope's autograder: the submission is /autograder/submission (or the one given) and "
                    "/autograder/results/results.json (or --out's) is written");
    grade->add_option("--backend", gopt.backend, "GL backend: osmesa or egl")
        ->check(CLI::IsMember({"osmesa", "egl"}))
        ->capture_default_str();
    grade->add_flag("--no-images", grade_no_images, "no images in the reports");
    grade->add_option("--runtime", gopt.runtime,
                      "gl: the submission's shaders, drawn by the harness; browser: the whole page in headless Chromium "
                      "(default: the assignment's runtime)")
        ->check(CLI::IsMember({"gl", "browser"}));
    grade->add_option("--chromium", gopt.chromium, "the browser for --runtime browser (default: chromium-headless-shell on PATH)");
    grade->add_option("--browser-gl", gopt.browser_gl, "what the browser's WebGL draws with: swiftshader or egl (Mesa, through ANGLE)")
        ->check(CLI::IsMember({"swiftshader", "egl"}))
        ->capture_default_str();
    grade->add_flag("--check", check_only,
                    "check the assignment alone: its file, its cases, and which catalogued mistakes none of its cases can "
                    "tell from a correct shader (exit 1 where some)");

    return grade;
  }

  int execute() {
    if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", "2", 1);
    gopt.images = !grade_no_images;
    if (gradescope) {
      gopt.single = true;
      if (submissions.empty()) submissions = {"/autograder/submission"};
      if (grade_out->count() == 0) gopt.out_dir = "/autograder/results";
    }
    if (check_only) {
      return guarded([&] {
        const Assignment a = load_assignment(assignment_file);
        const std::vector<CaseSpec> cases = assignment_cases(a);
        const std::vector<std::string> warnings = assignment_warnings(a, cases);
        for (const std::string& w : warnings) std::cout << "warning: " << w << "\n";
        std::cout << fmt::format("{}: {} case(s); {} catalogued mistake(s) no case can detect\n", a.file, cases.size(),
                                 warnings.size());
        return warnings.empty() ? 0 : 1;
      });
    }
    if (submissions.empty()) {
      std::cerr << "shadecheck: grade needs a submission (a folder or a file), or --gradescope\n";
      return 2;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t fds_at_start = open_descriptors();
    const int rc = guarded([&] {
      const Assignment a = load_assignment(assignment_file);
      // The author hears what the assignment cannot tell, before a batch is graded (not in the
      // students' reports; `--check` gives the same alone)
      for (const std::string& w : assignment_warnings(a, assignment_cases(a))) std::cerr << "shadecheck: warning: " << w << "\n";
      const std::vector<SubmissionGrade> grades = shadecheck::grade(a, submissions, gopt);
      if (gradescope && grades.size() == 1) {
        // Exactly where Gradescope reads it
        std::ifstream in(gopt.out_dir + "/" + grades[0].name + "/results.json", std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        write_file_atomic(gopt.out_dir + "/results.json", text.str());
      }
      for (const SubmissionGrade& g : grades) {
        // Student text (names, driver logs with a student's #error) never reaches the terminal raw
        std::cout << fmt::format("{:<32} {:>6g} / {:<6g} {}\n", g.name, g.score, g.max_score,
                                 g.status == "graded" ? fmt::format("({:.2f} s)", g.seconds)
                                                      : g.status + ": " + terminal_safe(g.message));
        if (g.status == "graded" && !g.message.empty()) std::cout << "    " << terminal_safe(g.message) << "\n";
        for (const std::string& n : g.notes) std::cout << "    note: " << terminal_safe(n) << "\n";
        for (const Finding& f : g.findings)
          std::cout << fmt::format("    mistake ({} of {} cases): {}\n        change: {}\n", f.cases.size(), g.cases.size(),
                                   f.what, f.fix);
        for (const CaseGrade& c : g.cases) {
          const bool ok = c.points >= c.max_points;
          // A failed image that matches a catalogued mistake: the mistake; otherwise the summary
          // (and a not-applicable reason that names a term left out: both)
          const bool named_fail = !ok && !c.mistake.empty() && c.verdict == "fail";
          std::cout << fmt::format("    {:<14} {:<40} {:>5g} / {:<5g} {}\n", c.verdict, c.name, c.points, c.max_points,
                                   terminal_safe(named_fail ? "looks like: " + c.mistake : c.summary));
          if (!ok && !c.mistake.empty() && !named_fail) std::cout << "                   looks like: " << c.mistake << "\n";
          if (!ok && !c.where.empty()) std::cout << "                   where: " << c.where << "\n";
          if (!ok && c.reason != c.summary) std::cout << "                   comparator: " << terminal_safe(c.reason) << "\n";
          if (!ok && !c.attribution.empty()) std::cout << "                   terms: " << c.attribution << "\n";
        }
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cout << fmt::format("Graded {} submission(s) in {:.2f} s ({:.2f} s per submission); gradebook: {}/gradebook.csv\n",
                               grades.size(), wall, grades.empty() ? 0.0 : wall / double(grades.size()), gopt.out_dir);
      // Every child reaped, every descriptor closed: said, so that a leak shows
      errno = 0;
      const bool children_left = waitpid(-1, nullptr, WNOHANG) >= 0 || errno != ECHILD;
      std::cout << fmt::format("Processes: {} child process(es) left; file descriptors: {} open at the start, {} at the end\n",
                               children_left ? "some" : "0", fds_at_start, open_descriptors());
      return 0;
    });
    if (rc == 2 && gradescope) {
      // Gradescope shows the student results.json only: a broken autograder says so there
      try {
        write_file_atomic(gopt.out_dir + "/results.json",
                          nlohmann::json{{"score", 0},
                                         {"output", "The autograder could not grade this submission (an error of the "
                                                    "assignment or the grading machine, not of your work); the course "
                                                    "staff see the details in the autograder's output."},
                                         {"tests", nlohmann::json::array()}}
                                  .dump(2) +
                              "\n");
      } catch (const std::exception& e) {
        std::cerr << "shadecheck: " << e.what() << "\n";
      }
    }
    return rc;
  }
};

Command add_grade(CLI::App& app) {
  auto c = std::make_shared<GradeCommand>();
  CLI::App* sub = c->add(app);
  return {sub, [c] { return c->execute(); }};
}

}  // namespace shadecheck::cli
