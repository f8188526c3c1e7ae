#include "shadecheck/runner.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "shadecheck/golden.h"
#include "shadecheck/profile.h"
#include "shadecheck/reference/raster.h"
#include "shadecheck/report.h"

namespace shadecheck {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool has_quantity(const Program& p, const Profile& profile, Quantity q) {
  for (const ActiveVar& v : p.uniforms)
    if (const ProfileEntry* e = profile.find(v.name); e && e->quantity == q) return true;
  return false;
}

// Where the profile and the uniforms the shader declares cannot express an effect of the case,
// the case is not applicable to the shader, for this reason (PROFILES.md).
std::string not_applicable_reason(const Program& p, const Profile& profile, const ref::Scene& s) {
  const ref::Effects fx = ref::derive_effects(s);
  if (profile.name == "native") return {};  // every quantity of the model reaches it
  const bool icg = profile.name == "icg";
  const auto has = [&](Quantity q) { return has_quantity(p, profile, q); };
  if (s.lights.size() > 1)
    return "profile " + profile.name + " takes single-light cases; the case has " + std::to_string(s.lights.size()) + " lights";
  if (!icg && !s.material.base_from_vertex && s.material.ka != s.material.kd)
    return "profile webgl-guide gives k_a = k_d = the base colour; the case's k_a and k_d differ";
  if (!icg && s.model != ref::dmat4(1.0) && !has(Quantity::model_matrix) && !has(Quantity::normal_matrix4))
    return "the shader declares neither u_ModelMatrix nor u_NormalMatrix, so it takes only scenes whose model "
           "matrix is the identity; this case's is not";
  struct Need {
    bool needed;
    Quantity webgl, icg_q;
    const char* what;
  };
  const Need needs[] = {
      {fx.has(ref::kAmbient) || fx.has(ref::kGlobalAmbient), Quantity::ambient_light, Quantity::ambient_product, "ambient light"},
      {fx.has(ref::kDiffuse), Quantity::light_color, Quantity::diffuse_product, "a diffuse light colour"},
      {fx.has(ref::kSpecular), Quantity::specular_light, Quantity::specular_product, "a specular term"},
      {fx.has(ref::kSpecular), Quantity::shininess, Quantity::shininess, "a shininess"},
      {fx.has(ref::kSpecular) && !icg, Quantity::eye_position, Quantity::eye_position, "the eye position"},
      {fx.has(ref::kPoint), Quantity::light_position, Quantity::light_position_eye, "a point light's position"},
      {fx.has(ref::kDirectional) && fx.has(ref::kDiffuse), Quantity::light_direction, Quantity::light_position_eye,
       "a directional light"},
      {fx.has(ref::kAttenuation), Quantity::attenuation, Quantity::attenuation, "a distance term"},
  };
  for (const Need& n : needs) {
    if (!n.needed) continue;
    const Quantity q = icg ? n.icg_q : n.webgl;
    if (has(q)) continue;
    std::string name;
    for (const ProfileEntry& e : profile.entries)
      if (e.quantity == q) name = e.name;
    return "the case calls for " + std::string(n.what) + " but the shader declares no " + name;
  }
  return {};
}

}  // namespace

int RunReport::exit_code() const {
  if (!input_errors.empty()) return 2;
  bool failed = false;
  for (const CaseResult& r : results) {
    switch (r.verdict) {
      case Verdict::compile_error:
      case Verdict::interface_error:
      case Verdict::case_error: return 2;
      case Verdict::fail:
      case Verdict::crash:
      case Verdict::timeout:
        if (r.mutant.empty()) failed = true;
        break;
      default: break;
    }
  }
  for (const MutantSummary& m : mutants)
    if (m.runs > 0 && !m.caught()) failed = true;
  return failed ? 1 : 0;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  return "unknown";
}

CaseResult run_case(Renderer& renderer, const CaseSpec& c, const ref::Expected& ex, const MutantSpec* mutant,
                    Target t, const std::string& out_dir, bool write_images, bool keep_actual) {
  ShaderFile vs = mutant ? mutant->vertex : c.vertex;
  ShaderFile fs = mutant ? mutant->fragment : c.fragment;
  // Shaders of the native profile (the golden ones and those derived from them) take the case's
  // effect set as #defines
  if (c.profile == "native") {
    const std::string defines =
        effect_defines(ex.effects) + (c.precision == ref::Precision::mediump ? "#define SHADECHECK_MEDIUMP\n" : "");
    vs = with_defines(vs, defines);
    fs = with_defines(fs, defines);
  }
  CaseResult r;
  if (mutant) {
    r.mutant = mutant->name;
    r.mistake = mutant->mistake;
  }
  r.case_name = c.name;
  r.case_file = c.file;
  r.case_hash = c.file_hash;
  r.shader_hash = fnv1a64_hex(vs.text + std::string(1, '\0') + fs.text);
  r.vertex_path = vs.path;
  r.fragment_path = fs.path;
  r.target = t;
  r.effects = ex.effects.describe();
  r.tolerance = c.tolerance(t);
  const std::string run_name = c.name + (mutant ? "@" + mutant->name : std::string());
  r.id = run_name + "[" + target_name(t) + "]";
  const Profile& profile = *builtin_profile(c.profile);
  try {
    const auto t0 = Clock::now();
    const Program& prog = renderer.program(vs, fs);  // compiled once per source text, then cached
    r.time.compile = since(t0);
    renderer.check_interface(prog, profile, c.scene, c.file);
    if (std::string why = not_applicable_reason(prog, profile, c.scene); !why.empty()) {
      r.verdict = Verdict::not_applicable;
      r.reason = why;
      return r;
    }
    const auto t1 = Clock::now();
    const Frame frame = renderer.draw(prog, profile, c.scene, t);
    r.time.draw = since(t1);
    const auto t2 = Clock::now();
    r.cmp = compare(ex, frame.color, frame.covered, t, r.tolerance);
    r.has_compare = true;
    r.verdict = r.cmp.verdict;
    r.reason = r.cmp.reason;
    r.time.compare = since(t2);
    if (write_images && !out_dir.empty()) {
      const auto t3 = Clock::now();
      const std::string rel = run_name + "/" + target_name(t);
      r.images = write_case_images(out_dir + "/" + rel, ex, frame.color, r.cmp, t, r.tolerance);
      for (auto& f : r.images) f = rel + "/" + f;
      r.time.write = since(t3);
    }
    if (keep_actual) r.actual = frame.color;
    r.image_hash = fnv1a64_hex(std::string(reinterpret_cast<const char*>(frame.color.rgba.data()),
                                           frame.color.rgba.size() * sizeof(float)));
  } catch (const ShaderError& e) {
    r.verdict = e.kind() == ShaderError::Kind::interface ? Verdict::interface_error : Verdict::compile_error;
    r.reason = e.what();
    r.log = e.log();
  } catch (const InputError& e) {
    r.verdict = Verdict::case_error;
    r.reason = e.what();
  }
  return r;
}

RunReport run_suite(const RunOptions& opt) {
  const auto t0 = Clock::now();
  RunReport report;
  const char* lp = std::getenv("LP_NUM_THREADS");
  report.lp_num_threads = lp ? lp : "unset";
  report.cpu = cpu_model();

  Suite suite;
  std::vector<std::string> files;
  try {
    files = list_case_files(opt.paths);
  } catch (const InputError& e) {
    report.input_errors.push_back(e.what());
  }
  for (const std::string& f : files) {
    try {
      load_file(f, suite);
    } catch (const InputError& e) {
      report.input_errors.push_back(e.what());
    }
  }

  report.load_seconds = since(t0);
  const auto tc = Clock::now();
  std::unique_ptr<Backend> backend = open_backend(opt.backend, opt.backend_options);
  report.context_seconds = since(tc);
  report.driver = backend->info();
  Renderer renderer(*backend);
  for (const MutantSpec& m : suite.mutants) report.mutants.push_back({m.name, m.mistake, m.file, 0, 0});

  std::size_t selected = 0;
  for (const CaseSpec& c : suite.cases) {
    if (!glob_match(opt.filter, c.name)) continue;
    // Interleaved shards, so that neighbouring near-duplicates spread over the machines
    if (selected++ % static_cast<std::size_t>(opt.shards) != static_cast<std::size_t>(opt.shard - 1)) continue;
    const auto tr = Clock::now();
    ref::RasterOptions ropt;
    ropt.precision = c.precision;
    const ref::Expected ex = ref::render(c.scene, ropt);
    const double ref_seconds = since(tr);
    bool first = true;  // one reference image serves every target: its time goes to the first
    for (Target t : c.targets) {
      if (std::find(opt.targets.begin(), opt.targets.end(), t) == opt.targets.end()) continue;
      CaseResult r = run_case(renderer, c, ex, nullptr, t, opt.out_dir, opt.write_images);
      r.time.reference = first ? ref_seconds : 0.0;
      first = false;
      report.results.push_back(std::move(r));
      for (std::size_t k = 0; k < suite.mutants.size(); ++k) {
        const MutantSpec& m = suite.mutants[k];
        const bool applies = m.profile == c.profile &&
                             std::any_of(m.case_patterns.begin(), m.case_patterns.end(),
                                         [&](const std::string& p) { return glob_match(p, c.name); });
        if (!applies) continue;
        CaseResult mr = run_case(renderer, c, ex, &m, t, opt.out_dir, opt.write_images);
        mr.time.reference = 0.0;  // shared with the case's own run
        if (mr.verdict != Verdict::not_applicable && mr.verdict != Verdict::compile_error &&
            mr.verdict != Verdict::interface_error && mr.verdict != Verdict::case_error) {
          ++report.mutants[k].runs;
          if (mr.verdict == Verdict::fail) ++report.mutants[k].failed;
        }
        report.results.push_back(std::move(mr));
      }
    }
  }
  // A run that checks nothing must not look like a green one
  if (report.results.empty() && report.input_errors.empty()) {
    std::string where;
    for (const auto& p : opt.paths) where += (where.empty() ? "" : ", ") + p;
    report.input_errors.push_back(suite.cases.empty() ? "no case files under " + where
                                                      : "no case under " + where + " matches --filter '" + opt.filter +
                                                            "' on the chosen targets");
  }
  report.wall_seconds = since(t0);
  return report;
}

}  // namespace shadecheck
