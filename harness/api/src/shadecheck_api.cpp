#include "shadecheck/shadecheck.h"

#include <fmt/format.h>

#include "shadecheck/backend.h"
#include "shadecheck/case_file.h"
#include "shadecheck/errors.h"
#include "shadecheck/golden.h"
#include "shadecheck/profile.h"
#include "shadecheck/reference/raster.h"
#include "shadecheck/renderer.h"
#include "shadecheck/runner.h"

namespace shadecheck {

CheckResult check_shader(const std::string& case_file, const std::string& vertex_path, const std::string& fragment_path,
                         const CheckOptions& options) {
  CheckResult out;
  try {
    Suite suite;
    load_file(case_file, suite);
    if (suite.cases.empty()) throw InputError(case_file, 0, "not a case file");
    CaseSpec c = suite.cases.front();
    c.vertex = read_shader_file(vertex_path);
    c.fragment = read_shader_file(fragment_path);
    if (!options.profile.empty()) c.profile = resolve_profile(options.profile);
    std::unique_ptr<Backend> backend = open_backend(options.backend, {});
    Renderer renderer(*backend);
    // The expected image run and grade judge against (the profile's frame, the case's precision)
    ref::Expected ex = expected_image(c, false, false, renderer.vertex_snap_px(), true);
    const CaseResult r = run_case(renderer, c, ex, nullptr, options.target, {}, nullptr);
    out.verdict = r.verdict;
    out.ok = r.verdict == Verdict::pass || r.verdict == Verdict::warn || r.verdict == Verdict::undefined_only;
    out.max_error = r.cmp.max_error;
    out.message = fmt::format("{} on {} [{}]: {}", verdict_name(r.verdict), c.name, target_name(options.target), r.reason);
    if (!r.log.empty()) out.message += "\n" + r.log;
  } catch (const std::exception& e) {
    out.ok = false;
    out.verdict = Verdict::case_error;
    out.message = e.what();
  }
  return out;
}

}  // namespace shadecheck
