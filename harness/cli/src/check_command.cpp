// shadecheck check: a renderer developer's own shader pair over the library's cases, through a
// profile (a built-in one or a profile file), with the verdict of every case it can express.

#include <fmt/format.h>

#include "commands.h"
#include "shadecheck/backend.h"
#include "shadecheck/case_file.h"
#include "shadecheck/precision.h"
#include "shadecheck/profile.h"
#include "shadecheck/renderer.h"
#include "shadecheck/runner.h"
#include "shadecheck/safety.h"

namespace shadecheck::cli {

struct CheckCommand {
  std::string profile = "native", vertex, fragment, backend = "egl", target = "rgba32f", filter = "*";
  std::string specular, frequency, gate;  // empty: each case's own
  std::vector<std::string> cases = {"cases"};

  CLI::App* add(CLI::App& app) {
    CLI::App* c = app.add_subcommand("check", "Run your own shader pair over the library cases its interface can express");
    c->add_option("vertex", vertex, "the vertex shader file")->required();
    c->add_option("fragment", fragment, "the fragment shader file")->required();
    c->add_option("--profile", profile, "a built-in profile (webgl-guide, icg, learnopengl, native) or a profile file (.toml)")
        ->capture_default_str();
    c->add_option("--cases", cases, "case files or folders")->capture_default_str();
    c->add_option("--filter", filter, "only the cases whose name matches this glob")->capture_default_str();
    c->add_option("--backend", backend, "GL backend: egl (the context the shaders' dialect asks for) or osmesa")
        ->check(CLI::IsMember({"osmesa", "egl"}))
        ->capture_default_str();
    c->add_option("--target", target, "rgba32f or rgba8")->check(CLI::IsMember({"rgba32f", "rgba8"}))->capture_default_str();
    c->add_option("--specular", specular, "judge every case with this specular model (phong or blinn), as an assignment does")
        ->check(CLI::IsMember({"phong", "blinn"}));
    c->add_option("--frequency", frequency, "judge every case lit at this frequency (per-vertex or per-fragment)")
        ->check(CLI::IsMember({"per-vertex", "per-fragment"}));
    c->add_option("--specular-gate", gate,
                  "judge every case with this specular gate: n.l (the lecture's: no highlight where l.n <= 0) or none "
                  "(a renderer that does not test it, as LearnOpenGL)")
        ->check(CLI::IsMember({"n.l", "none"}));
    return c;
  }

  int execute() {
    if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", "2", 1);
    return guarded([&] {
      // A profile by name, or from its file (which registers it)
      const std::string name = resolve_profile(profile);
      const ShaderFile vs = read_shader_file(vertex), fs = read_shader_file(fragment);
      const Suite suite = load_suite(cases);
      BackendOptions bo;
      bo.api = backend == "egl" ? context_for_shaders(name, vs, fs) : ContextApi::gl_compat;
      const bool es = bo.api == ContextApi::gles2 || bo.api == ContextApi::gles3;
      const bool mediump = es && (declared_precision(vs, false).mediump || declared_precision(fs, true).mediump);
      std::unique_ptr<Backend> gl = open_backend(backend, bo);
      Renderer renderer(*gl);
      const Target t = target == "rgba8" ? Target::rgba8 : Target::rgba32f;
      int pass = 0, fail = 0, na = 0, other = 0;
      for (CaseSpec c : suite.cases) {
        if (!glob_match(filter, c.name)) continue;
        c.vertex = vs;
        c.fragment = fs;
        c.profile = name;
        if (!specular.empty()) c.scene.specular_model = specular == "phong" ? ref::SpecularModel::phong : ref::SpecularModel::blinn;
        if (!frequency.empty())
          c.scene.frequency = frequency == "per-vertex" ? ref::Frequency::per_vertex : ref::Frequency::per_fragment;
        if (!gate.empty()) c.scene.specular_gated = gate == "n.l";
        ref::Expected ex = expected_image(c, mediump, false, renderer.vertex_snap_px(), true);
        const CaseResult r = run_case(renderer, c, ex, nullptr, t, {}, nullptr);
        // A shader that does not compile or does not fit the profile does so on every case: once
        if (r.verdict == Verdict::compile_error || r.verdict == Verdict::interface_error) {
          std::cerr << "shadecheck: " << terminal_safe(r.reason) << "\n";
          if (!r.log.empty()) std::cerr << terminal_safe(r.log) << "\n";
          return 2;
        }
        std::cout << fmt::format("{:<15} {:<44} {}\n", verdict_name(r.verdict), c.name, terminal_safe(r.reason));
        switch (r.verdict) {
          case Verdict::pass:
          case Verdict::warn:
          case Verdict::undefined_only: ++pass; break;
          case Verdict::not_applicable: ++na; break;
          case Verdict::fail: ++fail; break;
          default: ++other; break;
        }
      }
      std::cout << fmt::format("Check: {} case(s) through profile {}: {} pass, {} fail, {} not applicable (the shaders' "
                               "interface cannot express them), {} other (case errors, crashes)\n",
                               pass + fail + na + other, name, pass, fail, na, other);
      if (pass + fail + other == 0) {
        std::cout << "No case of the library is one these shaders can express\n";
        return 1;
      }
      return fail + other > 0 ? 1 : 0;
    });
  }
};

Command add_check(CLI::App& app) {
  auto c = std::make_shared<CheckCommand>();
  CLI::App* sub = c->add(app);
  return {sub, [c] { return c->execute(); }};
}

}  // namespace shadecheck::cli
