#include "shadecheck/runner.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <future>
#include <iostream>
#include <map>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "shadecheck/golden.h"
#include "shadecheck/precision.h"
#include "shadecheck/profile.h"
#include "shadecheck/reference/band_lanes.h"
#include "shadecheck/reference/raster.h"
#include "shadecheck/process.h"
#include "worker.h"
#include "shadecheck/safety.h"
#include "shadecheck/webgl_backend.h"

namespace shadecheck {

using namespace detail;  // the worker and its line format (worker.h)

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The active uniform that carries the quantity (through the profile), or empty
std::string active_uniform(const Program& p, const Profile& profile, Quantity q) {
  for (const ActiveVar& v : p.uniforms)
    if (const ProfileEntry* e = profile.find(v.name); e && e->quantity == q) return v.name;
  return {};
}
bool has_quantity(const Program& p, const Profile& profile, Quantity q) { return !active_uniform(p, profile, q).empty(); }

// How many lights the shader's per-light arrays hold (0: it takes one light, not an array): the
// smallest active array, or one past the highest element of an array of structs
std::size_t light_capacity(const Program& p, const Profile& profile) {
  std::size_t capacity = 0;
  std::map<std::string, std::size_t> struct_arrays;
  for (const ActiveVar& v : p.uniforms) {
    int element = -1;
    const ProfileEntry* e = profile.find(v.name, &element);
    if (!e || !e->per_light) continue;
    if (element >= 0) {
      std::size_t& n = struct_arrays[e->name];
      n = std::max(n, static_cast<std::size_t>(element) + 1);
    } else {
      const auto n = static_cast<std::size_t>(std::max(v.size, 1));
      capacity = capacity == 0 ? n : std::min(capacity, n);
    }
  }
  for (const auto& [name, n] : struct_arrays) capacity = capacity == 0 ? n : std::min(capacity, n);
  return capacity;
}

// A case with more lights than the shader takes, or a shader for one light kind given a case of
// the other: the case is not for it. Asked before the interface is bound, where the uniform the
// case cannot supply would read as the case's error.
std::string light_kind_mismatch(const Program& p, const Profile& profile, const ref::Scene& s) {
  if (profile.name == "native") return {};
  const ref::Effects fx = ref::derive_effects(s);
  if (const std::size_t capacity = light_capacity(p, profile); capacity > 0) {
    std::vector<std::string> names;
    for (const ActiveVar& v : p.uniforms) names.push_back(v.name);
    if (lights_apart(profile, names)) {  // one directional light apart, point lights in the arrays
      std::size_t directional = 0, point = 0;
      for (const ref::Light& l : s.lights) ++(l.kind == ref::LightKind::point ? point : directional);
      if (directional > 1)
        return fmt::format("the shader takes one directional light apart ({}) and point lights in arrays; the case has {} "
                           "directional lights",
                           active_uniform(p, profile, Quantity::light_ray_direction).empty()
                               ? active_uniform(p, profile, Quantity::light_direction)
                               : active_uniform(p, profile, Quantity::light_ray_direction),
                           directional);
      if (point > capacity) return fmt::format("the shader's point-light arrays hold {} lights; the case has {}", capacity, point);
      return {};
    }
    if (s.lights.size() > capacity)
      return fmt::format("the shader's light arrays hold {} lights; the case has {}", capacity, s.lights.size());
    if (const std::string pos = active_uniform(p, profile, Quantity::lights_position3); !pos.empty() && fx.has(ref::kDirectional))
      return "the shader's lights are point lights (" + pos + ") and the case has a directional light: it has no position";
    return {};
  }
  if (s.lights.size() > 1)
    return "profile " + profile.name + " takes single-light cases in this shader (it declares no array of lights); the case has " +
           std::to_string(s.lights.size()) + " lights";
  if (const std::string pos = active_uniform(p, profile, Quantity::light_position); !pos.empty() && !fx.has(ref::kPoint))
    return "the shader takes a point light (" + pos + ") and the case's light is directional: it has no position";
  for (const Quantity q : {Quantity::light_direction, Quantity::light_ray_direction}) {
    if (const std::string dir = active_uniform(p, profile, q); !dir.empty() && !fx.has(ref::kDirectional))
      return "the shader takes a directional light (" + dir + ") and the case's light is a point light: it has no single "
             "direction";
  }
  return {};
}

// What a case may call for and the quantities that can carry it (any one of them will do)
struct Need {
  const char* what;
  bool called_for;  // whether this case calls for it
  std::vector<Quantity> any;
  const char* left_out = nullptr;  // the catalogue's mistake where its uniform is declared but unused
};

// Where the profile and the uniforms the shader declares cannot express an effect of the case,
// the case is not applicable to the shader, for this reason (PROFILES.md). The rules follow from
// the quantities the profile maps, whatever its name: products or separate colours, one light or
// an array, the frame it declares.
std::string not_applicable_reason(const Program& p, const Profile& profile, const ref::Scene& s,
                                  const std::vector<std::string>& fixed, std::string& unused) {
  const ref::Effects fx = ref::derive_effects(s);
  const auto has = [&](Quantity q) { return has_quantity(p, profile, q); };
  const auto has_any = [&](const std::vector<Quantity>& qs) { return std::any_of(qs.begin(), qs.end(), has); };
  // A profile without a view direction cannot express a viewer at infinity (its shaders aim v
  // at the eye); a native shader that ignores u_ViewDirection is judged, and fails
  if (fx.infinite_viewer && !profile.has(Quantity::view_direction))
    return "the case's viewer is at infinity (viewer = \"infinite\"): one view direction for every point, which "
           "profile " + profile.name + " has no input for (its shaders aim the view vector at the eye)";
  if (profile.name == "native") return {};  // every quantity of the model reaches it
  if (!s.material.base_from_vertex && s.material.ka != s.material.kd && !profile.has(Quantity::material_ka) &&
      !profile.has(Quantity::ambient_product))
    return "profile " + profile.name + " gives k_a = k_d = the base colour; the case's k_a and k_d differ";
  // A profile that has k_a of its own, and a shader that does not use it (LearnOpenGL's Multiple
  // Lights takes its ambient colour from material.diffuse): k_a = k_d in this shader
  if (!s.material.base_from_vertex && s.material.ka != s.material.kd && (fx.has(ref::kAmbient) || fx.has(ref::kGlobalAmbient)) &&
      !has(Quantity::material_ka) && !has(Quantity::ambient_product))
    return "the shader has no ambient reflectance of its own (it declares none of the profile's k_a: the ambient term takes "
           "the diffuse colour), so it takes cases with k_a = k_d; the case's k_a and k_d differ";
  // Names the profile gives any of these quantities, and their aliases
  const auto names_of = [&](const std::vector<Quantity>& qs) {
    std::vector<std::string> out;
    for (const ProfileEntry& e : profile.entries)
      if (std::find(qs.begin(), qs.end(), e.quantity) != qs.end()) {
        out.push_back(e.name);
        for (const auto& [alias, canonical] : profile.aliases)
          if (canonical == e.name) out.push_back(alias);
      }
    return out;
  };
  // Declared in the source but not active: the output does not depend on it (read from the text,
  // not only from GL's active uniforms, so that the reason is true)
  const auto declared_unused = [&](const std::vector<std::string>& names, std::string& where) {
    for (const ShaderFile* f : {&p.vertex, &p.fragment})
      for (const std::string& nm : names)
        if (nm.find('.') == std::string::npos)
          if (const int line = declaration_line(f->text, nm, true); line > 0) {
            where = fmt::format("{} is declared at {}:{}", nm, f->path, f->lines.to_file(line));
            return true;
          }
    return false;
  };
  if (s.model != ref::dmat4(1.0) && !has_any({Quantity::model_matrix, Quantity::normal_matrix4, Quantity::normal_matrix3,
                                               Quantity::model_view_matrix, Quantity::normal_matrix3_eye,
                                               Quantity::normal_matrix4_eye})) {
    // Declared in the text but unused: the normal is never transformed (a mistake, named)
    std::string where;
    if (declared_unused(names_of({Quantity::normal_matrix4, Quantity::normal_matrix3, Quantity::normal_matrix3_eye,
                                  Quantity::normal_matrix4_eye}), where)) {
      unused = "normal_not_transformed";
      return where + ", but the output does not depend on it (the compiler removed it as unused), so the normals are not "
                     "transformed and the shader takes only scenes whose model matrix is the identity; this case's is not";
    }
    std::string list;
    for (const std::string& n : names_of({Quantity::model_matrix, Quantity::normal_matrix4, Quantity::normal_matrix3,
                                          Quantity::model_view_matrix, Quantity::normal_matrix3_eye, Quantity::normal_matrix4_eye}))
      list += (list.empty() ? "" : " nor ") + n;
    return "the shader declares neither " + (list.empty() ? std::string("a model nor a normal matrix") : list) +
           ", so it takes only scenes whose model matrix is the identity; this case's is not";
  }
  const bool world = !profile.eye_space();
  // Per-light distance terms that differ need a uniform per light
  bool differ = false;
  if (fx.per_light_attenuation) {
    std::vector<ref::dvec3> seen;
    for (const ref::Light& l : s.lights)
      if (l.kind == ref::LightKind::point) {
        const ref::dvec3 c = ref::distance_coefficients(s, l);
        differ = differ || (!seen.empty() && c != seen.front());
        seen.push_back(c);
      }
  }
  const bool specular = fx.has(ref::kSpecular);
  const bool point = fx.has(ref::kPoint), directional = fx.has(ref::kDirectional), att = fx.has(ref::kAttenuation);
  const std::vector<Need> needs = {
      {"ambient light", fx.has(ref::kAmbient), {Quantity::ambient_light, Quantity::ambient_product, Quantity::lights_ambient}, "no_ambient"},
      {"global ambient light", fx.has(ref::kGlobalAmbient), {Quantity::ambient_light, Quantity::ambient_product, Quantity::global_ambient}, "no_ambient"},
      {"a diffuse light colour", fx.has(ref::kDiffuse), {Quantity::light_color, Quantity::diffuse_product, Quantity::lights_diffuse}},
      {"a specular term", specular, {Quantity::specular_light, Quantity::specular_product, Quantity::light_specular, Quantity::lights_specular}, "no_specular"},
      {"a specular reflectance k_s", specular, {Quantity::specular_light, Quantity::specular_product, Quantity::material_ks}, "no_specular"},
      {"a shininess", specular, {Quantity::shininess}},
      {"the eye position", specular && world, {Quantity::eye_position}},
      {"a point light's position", point, {Quantity::light_position, Quantity::light_position_eye, Quantity::light_position4,
                                           Quantity::lights_position, Quantity::lights_position3}},
      {"a directional light", directional && fx.has(ref::kDiffuse),
       {Quantity::light_direction, Quantity::light_position_eye, Quantity::light_position4, Quantity::lights_position,
        Quantity::light_ray_direction}},
      {"a distance term", att, {Quantity::attenuation, Quantity::light_constant, Quantity::light_linear, Quantity::light_quadratic,
                                Quantity::lights_attenuation, Quantity::lights_constant, Quantity::lights_linear,
                                Quantity::lights_quadratic}, "no_attenuation"},
      {"a distance term per light (the case's lights have their own, which differ)", att && differ,
       {Quantity::lights_attenuation, Quantity::lights_constant, Quantity::lights_linear, Quantity::lights_quadratic}},
  };
  for (const Need& n : needs) {
    if (!n.called_for || has_any(n.any)) continue;
    if (std::any_of(n.any.begin(), n.any.end(),
                    [&](Quantity q) { return std::find(fixed.begin(), fixed.end(), quantity_name(q)) != fixed.end(); }))
      continue;
    const std::vector<std::string> names = names_of(n.any);
    std::string where;
    if (declared_unused(names, where)) {
      if (n.left_out) unused = n.left_out;
      return fmt::format("the case calls for {}: {}, but the output does not depend on it (the compiler removed it as "
                         "unused), so {} is missing from the image",
                         n.what, where, n.what);
    }
    if (names.empty()) {  // a user profile that maps no name to the quantity
      std::string qs;
      for (Quantity q : n.any) qs += (qs.empty() ? "" : ", ") + std::string(quantity_name(q));
      return fmt::format("the case calls for {}, and profile {} maps no uniform to it (any of: {})", n.what, profile.name, qs);
    }
    std::string list;
    for (std::size_t i = 0; i < names.size() && i < 4; ++i) list += (i ? (i + 1 == names.size() || i == 3 ? " or " : ", ") : "") + names[i];
    return "the case calls for " + std::string(n.what) + " but the shader declares no " + list;
  }
  return {};
}

}  // namespace

int RunReport::exit_code() const {
  if (!input_errors.empty() || !interrupted.empty()) return 2;
  bool failed = false;
  for (const CaseResult& r : results) {
    switch (r.verdict) {
      case Verdict::compile_error:
      case Verdict::interface_error:
      case Verdict::case_error: return 2;
      default: break;
    }
    if (!r.write_error.empty()) return 2;
    switch (r.verdict) {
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

const char* image_policy_name(ImagePolicy p) {
  switch (p) {
    case ImagePolicy::failures: return "failures";
    case ImagePolicy::all: return "all";
    case ImagePolicy::none: return "none";
  }
  return "?";
}

bool wants_images(ImagePolicy policy, const CaseResult& r) {
  if (policy != ImagePolicy::failures) return policy == ImagePolicy::all;
  const bool passed = r.verdict == Verdict::pass;
  return r.mutant.empty() ? !passed : passed;  // a mutant that passes escaped: that is the one to look at
}

CaseResult run_case(Renderer& renderer, const CaseSpec& c, ref::Expected& ex, const MutantSpec* mutant,
                    Target t, const std::string& out_dir, const ImageWriter& write_images, bool keep_actual,
                    ImagePolicy images) {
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
    if (std::string why = light_kind_mismatch(prog, profile, c.scene); !why.empty()) {
      r.verdict = Verdict::not_applicable;
      r.reason = why;
      return r;
    }
    renderer.check_interface(prog, profile, c.scene, c.file);
    if (std::string why = not_applicable_reason(prog, profile, c.scene, c.fixed_in_shader, r.term_left_out); !why.empty()) {
      r.verdict = Verdict::not_applicable;
      r.reason = why;
      return r;
    }
    const auto t1 = Clock::now();
    const Frame frame = renderer.draw(prog, profile, c.scene, t);
    r.time.draw = since(t1);
    const auto t2 = Clock::now();
    // Where the image lies outside the tight band and the loose band was left to be computed on
    // demand, it is computed there, and the comparison made again
    std::vector<std::uint8_t> need_loose;
    r.cmp = compare(ex, frame.color, frame.covered, t, r.tolerance, &need_loose);
    if (!need_loose.empty()) {
      const auto tl = Clock::now();
      ref::complete_loose(c.scene, ex, need_loose);
      r.time.reference += since(tl);
      r.cmp = compare(ex, frame.color, frame.covered, t, r.tolerance);
    }
    r.has_compare = true;
    r.verdict = r.cmp.verdict;
    r.reason = r.cmp.reason;
    r.time.compare = since(t2) - r.time.reference;
    if (write_images && !out_dir.empty() && wants_images(images, r)) {
      if (!ex.unwritten_background.empty()) {  // a read from the cache left it for the images
        const auto tb = Clock::now();
        ref::write_background(ex);
        r.time.reference += since(tb);
      }
      const auto t3 = Clock::now();
      const std::string rel = run_name + "/" + target_name(t);
      try {  // a full disk or a refused path costs this run its images, not its verdict
        r.images = write_images(confined_path(out_dir, rel), ex, frame.color, r.cmp, t, r.tolerance);
        for (auto& f : r.images) f = rel + "/" + f;
      } catch (const std::exception& e) {
        r.images.clear();
        r.write_error = e.what();
      }
      r.time.write = since(t3);
    }
    // The per-pixel error map served the images; results keep only what the reports need
    std::vector<float>().swap(r.cmp.error_map);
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

namespace {

// The parent's half of a result: the ids and what the case says, whatever the worker sent
void fill_from_case(CaseResult& r, const Suite& suite, const Job& job) {
  const CaseSpec& c = suite.cases[job.c];
  const MutantSpec* m = job.mutant < 0 ? nullptr : &suite.mutants[static_cast<std::size_t>(job.mutant)];
  r.case_name = c.name;
  r.case_file = c.file;
  r.case_hash = c.file_hash;
  r.mutant = m ? m->name : std::string();
  r.mistake = m ? m->mistake : std::string();
  r.target = job.t;
  r.effects = ref::derive_effects(c.scene).describe();
  r.tolerance = c.tolerance(job.t);
  r.id = c.name + (m ? "@" + m->name : std::string()) + "[" + target_name(job.t) + "]";
  if (r.vertex_path.empty()) r.vertex_path = m ? m->vertex.path : c.vertex.path;
  if (r.fragment_path.empty()) r.fragment_path = m ? m->fragment.path : c.fragment.path;
}

}  // namespace

// Runs jobs [first, end) in this process (worker.h). `emit` gets each result as it is made.
void detail::run_jobs(const Suite& suite, const std::vector<Job>& jobs, std::size_t first, Renderer& renderer,
                      const RunOptions& opt, const std::function<bool(std::size_t, const CaseResult&)>& emit) {
  // The case's expected image, and on a GL that computes mediump in mediump, the one with
  // mediump's bands for the shaders that declare it: made once per case, kept while its runs last
  struct Slot {
    std::size_t c = SIZE_MAX;
    bool mediump = false;
    ref::Expected ex;
    std::size_t stored_made = 0;  // ex.loose_made when it was loaded or stored
  };
  Slot slots[2];
  // The loose band the case's runs computed on demand goes back into the cache with the image,
  // so that a second run of the suite computes none of it again
  const auto keep = [&](Slot& slot) {
    if (opt.reference_cache.dir.empty() || slot.c == SIZE_MAX || slot.ex.loose_made == slot.stored_made) return;
    const CaseSpec& sc = suite.cases[slot.c];
    const std::string why = store_expected(opt.reference_cache,
                                           expected_image_key(sc, slot.mediump, renderer.vertex_snap_px(), true), slot.ex,
                                           sc.scene.clear_color);
    if (!why.empty()) std::cerr << "shadecheck: note: " + terminal_safe(why) + "\n";
    slot.stored_made = slot.ex.loose_made;
  };
  const auto mediump_of = [&](const Job& job) {
    const CaseSpec& c = suite.cases[job.c];
    const MutantSpec* m = job.mutant < 0 ? nullptr : &suite.mutants[static_cast<std::size_t>(job.mutant)];
    return renderer.reduces_mediump() && (declared_precision(m ? m->vertex : c.vertex, false).mediump ||
                                          declared_precision(m ? m->fragment : c.fragment, true).mediump);
  };
  // The next case's entry, read from the cache on a thread of its own while this case's runs
  // draw and compare: a warm run's reads are memory-bound (0.5-1 ms an entry once a draw has
  // left the CPU's caches cold) and the GL leaves a core idle part of the time. Only a read: an
  // entry that is missing or unsound is computed (and its note given) on this thread, as before.
  struct Ahead {
    std::size_t c = SIZE_MAX;
    bool mediump = false;
    ref::Expected ex, spare;  // the entry; the arrays it is read into (the last image given up)
    std::future<bool> read;   // last: waited for before the rest is destroyed
  } ahead;
  const auto read_ahead = [&](std::size_t k) {
    std::size_t j = k + 1;
    while (j < jobs.size() && jobs[j].c == jobs[k].c) ++j;
    if (opt.reference_cache.dir.empty() || j >= jobs.size()) return;
    bool mediump = false;
    try {
      mediump = mediump_of(jobs[j]);
    } catch (const std::exception&) {
      return;  // (that job's own turn reports it)
    }
    if (slots[mediump ? 1 : 0].c == jobs[j].c) return;
    // An image read ahead lives beside the current one (and the arrays it is read into): only
    // where the three fit a quarter of the memory budget each (memory_problem allows one a half)
    const ref::Scene& next = suite.cases[jobs[j].c].scene;
    if (double(kReferenceBytesPerPixel) * double(next.width) * double(next.height) > 0.25 * double(memory_budget_bytes()))
      return;
    ahead.c = jobs[j].c;
    ahead.mediump = mediump;
    const std::string key = expected_image_key(suite.cases[jobs[j].c], mediump, renderer.vertex_snap_px(), true);
    ahead.read = std::async(std::launch::async, [&ahead, &cache = opt.reference_cache, key] {
      std::string note;  // (an unsound entry is read again in its case's turn, and its note given then)
      return load_expected(cache, key, ahead.ex, note, &ahead.spare, true);
    });
  };
  double ref_seconds = 0.0;
  bool from_cache = false;
  for (std::size_t k = first; k < jobs.size(); ++k) {
    if (opt.stop && *opt.stop) return;
    const Job& job = jobs[k];
    const CaseSpec& c = suite.cases[job.c];
    const MutantSpec* m = job.mutant < 0 ? nullptr : &suite.mutants[static_cast<std::size_t>(job.mutant)];
    CaseResult r;
    try {
      const bool mediump = mediump_of(job);
      Slot& slot = slots[mediump ? 1 : 0];
      if (slot.c != job.c) {
        keep(slot);
        const auto tr = Clock::now();
        std::string note;
        // The previous case's image lends its arrays to this one's read from the cache, which
        // leaves the background to be written only where a run writes images (run_case)
        ref::Expected previous = std::move(slot.ex);
        from_cache = false;
        if (ahead.read.valid()) {
          const bool wanted = ahead.c == job.c && ahead.mediump == mediump;
          if (ahead.read.get() && wanted) {
            from_cache = true;
            slot.ex = std::move(ahead.ex);
            // What complete_loose renders the rest with (the payload holds pixels, not options)
            slot.ex.options = reference_options(c, mediump, false, renderer.vertex_snap_px(), true);
          }
          ahead.spare = std::move(from_cache ? previous : ahead.ex);
          ahead.ex = ref::Expected{};
        }
        if (!from_cache) {
          slot.ex = cached_expected_image(opt.reference_cache, c, from_cache, note, renderer.vertex_snap_px(), mediump,
                                          true, &previous, true);
          if (!note.empty()) std::cerr << "shadecheck: note: " + terminal_safe(note) + "\n";
        }
        slot.c = job.c;
        slot.mediump = mediump;
        slot.stored_made = slot.ex.loose_made;
        read_ahead(k);  // (its thread's start counted here too)
        ref_seconds = since(tr);
      } else {
        ref_seconds = 0.0;  // one reference image serves every run of the case: its time goes to the first
        from_cache = false;
      }
      r = run_case(renderer, c, slot.ex, m, job.t, opt.out_dir, opt.write_images, false, opt.images);
      r.time.reference += ref_seconds;
      r.reference_cached = from_cache;
    } catch (const std::bad_alloc&) {
      if (ahead.read.valid()) ahead.read.wait();
      ahead.ex = ref::Expected{}, ahead.spare = ref::Expected{};
      slots[0] = Slot{};
      slots[1] = Slot{};
      r = CaseResult{};
      r.verdict = Verdict::crash;
      r.reason = fmt::format("out of memory ({} x {} pixels: the reference holds about {} bytes a pixel)", c.scene.width,
                             c.scene.height, kReferenceBytesPerPixel);
    } catch (const std::exception& e) {
      r = CaseResult{};
      r.verdict = Verdict::crash;
      r.reason = std::string("the run failed: ") + e.what();
    }
    if (!emit(k, r)) return;
  }
  for (Slot& slot : slots) keep(slot);
}

ref::RasterOptions reference_options(const CaseSpec& c, bool mediump_shader, bool scalar_bands, double vertex_snap_px,
                                     bool loose_on_demand) {
  ref::RasterOptions ropt;
  ropt.loose = !loose_on_demand;
  ropt.terms = !loose_on_demand;  // the runner's image: what a verdict reads
  ropt.leave_background = loose_on_demand;  // (run_case writes it where images are written)
  if (vertex_snap_px > 0.0) {  // the GL's snap: coverage decided that much further either way, attributes moved
    ropt.edge_margin_px += vertex_snap_px;
    ropt.vertex_snap_px = vertex_snap_px;
  }
  ropt.precision = mediump_shader ? ref::Precision::mediump : c.precision;
  // Built from what the case's profile uploads: eye-space inputs for an eye-space profile
  const Profile* p = builtin_profile(c.profile.empty() ? "native" : c.profile);
  ropt.eye_space = p && p->eye_space();
  if (!scalar_bands) ropt.band_lanes = &ref::simd_band_lanes();
  return ropt;
}

ref::Expected expected_image(const CaseSpec& c, bool mediump_shader, bool scalar_bands, double vertex_snap_px,
                             bool loose_on_demand) {
  return ref::render(c.scene, reference_options(c, mediump_shader, scalar_bands, vertex_snap_px, loose_on_demand));
}

RunReport run_suite(const RunOptions& opt) {
  const auto t0 = Clock::now();
  RunReport report;
  const char* lp = std::getenv("LP_NUM_THREADS");
  report.lp_num_threads = lp ? lp : "unset";
  report.cpu = cpu_model();

  Suite suite;
  for (const std::string& f : list_case_files(opt.paths, &report.input_errors)) {
    try {
      load_file(f, suite);
    } catch (const InputError& e) {
      report.input_errors.push_back(e.what());
    }
  }
  report.load_seconds = since(t0);
  for (const MutantSpec& m : suite.mutants) report.mutants.push_back({m.name, m.mistake, m.file, 0, 0});

  // The runs, in order: each case's own on a target, then the mutants that name it there
  std::vector<Job> jobs;
  std::size_t selected = 0;
  for (std::size_t ci = 0; ci < suite.cases.size(); ++ci) {
    const CaseSpec& c = suite.cases[ci];
    if (!glob_match(opt.filter, c.name)) continue;
    // Interleaved shards, so that neighbouring near-duplicates spread over the machines
    if (selected++ % static_cast<std::size_t>(opt.shards) != static_cast<std::size_t>(opt.shard - 1)) continue;
    for (Target t : c.targets) {
      if (std::find(opt.targets.begin(), opt.targets.end(), t) == opt.targets.end()) continue;
      jobs.push_back({ci, t, -1});
      for (std::size_t k = 0; k < suite.mutants.size(); ++k) {
        const MutantSpec& m = suite.mutants[k];
        if (m.profile == c.profile && std::any_of(m.case_patterns.begin(), m.case_patterns.end(),
                                                  [&](const std::string& p) { return glob_match(p, c.name); }))
          jobs.push_back({ci, t, static_cast<int>(k)});
      }
    }
  }
  report.planned = jobs.size();

  const auto take = [&](std::size_t k, CaseResult r) {
    const Job& job = jobs[k];
    fill_from_case(r, suite, job);
    if (job.mutant >= 0 && r.verdict != Verdict::not_applicable && r.verdict != Verdict::compile_error &&
        r.verdict != Verdict::interface_error && r.verdict != Verdict::case_error) {
      MutantSummary& ms = report.mutants[static_cast<std::size_t>(job.mutant)];
      ++ms.runs;
      if (r.verdict == Verdict::fail) ++ms.failed;
    }
    if (opt.on_result) opt.on_result(r);
    report.results.push_back(std::move(r));
  };
  const auto driver_known = [&](const DriverInfo& d) {
    if (!report.driver.backend.empty()) return;
    report.driver = d;
    if (opt.on_driver) opt.on_driver(d);
  };

  if (!jobs.empty() && opt.case_timeout <= 0.0) {
    // In this process: no isolation, no time limit (the API's and the benchmarks' way)
    const auto tc = Clock::now();
    std::unique_ptr<Backend> backend = open_any_backend(opt.backend, opt.backend_options);
    report.context_seconds = since(tc);
    driver_known(backend->info());
    Renderer renderer(*backend);
    run_jobs(suite, jobs, 0, renderer, opt, [&](std::size_t k, const CaseResult& r) {
      take(k, r);
      return true;
    });
  }
  // In worker processes: a hang or a crash costs one run, never the suite
  std::size_t next = 0;
  while (opt.case_timeout > 0.0 && next < jobs.size()) {
    if (opt.stop && *opt.stop) break;
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw EnvironmentError("cannot make a pipe for the worker process");
    std::cout.flush();
    std::cerr.flush();
    const pid_t parent = getpid();
    const auto tc = Clock::now();
    const pid_t pid = fork();
    if (pid < 0) throw EnvironmentError("cannot fork the worker process");
    if (pid == 0) {
      close(fds[0]);
      worker(suite, jobs, next, opt, fds[1], parent);
    }
    setpgid(pid, pid);  // as the worker does itself: whichever runs first
    close(fds[1]);
    std::string buf;
    bool first = true, ended = false;
    auto started = Clock::now();
    const auto finish = [&](bool kill_it) {
      if (kill_it) {
        kill(-pid, SIGKILL);  // the worker leads its group (worker.h): what it started goes too
        kill(pid, SIGKILL);
      }
      int status = 0;
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      kill(-pid, SIGKILL);  // a worker that died by itself may leave a browser behind
      close(fds[0]);
      return status;
    };
    const auto lost = [&](Verdict v, const std::string& why) {
      CaseResult r;
      r.verdict = v;
      r.reason = why;
      take(next, std::move(r));
      ++next;
    };
    while (!ended) {
      if (opt.stop && *opt.stop) {
        finish(true);
        ended = true;
        break;
      }
      const double budget = opt.case_timeout + (first ? 2.0 : 0.0);
      const double left = budget - since(started);
      pollfd pfd{fds[0], POLLIN, 0};
      const int ready = left > 0.0 ? poll(&pfd, 1, static_cast<int>(std::min(left, 0.25) * 1000.0) + 1) : 0;
      if (ready < 0 && errno == EINTR) continue;  // a signal: look at `stop` again
      if (ready == 0) {
        if (left > 0.0) continue;  // the short slice passed, the budget did not
        finish(true);
        lost(Verdict::timeout, fmt::format("no result within {:g} s (--case-timeout): the shader hangs or the driver is "
                                           "far too slow; the process running it was killed",
                                           budget));
        ended = true;
        break;
      }
      char chunk[65536];
      const ssize_t n = read(fds[0], chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {  // the worker ended: done, or died
        const int status = finish(false);
        if (next < jobs.size() && !(opt.stop && *opt.stop)) {
          const std::string how = WIFSIGNALED(status)
                                      ? fmt::format("died of signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)))
                                      : fmt::format("exited with status {}", WEXITSTATUS(status));
          lost(Verdict::crash, "the process running it " + how);
        }
        ended = true;
        break;
      }
      buf.append(chunk, static_cast<std::size_t>(n));
      for (std::size_t nl = buf.find('\n'); nl != std::string::npos; nl = buf.find('\n')) {
        const nlohmann::json j = nlohmann::json::parse(buf.substr(0, nl), nullptr, false);
        buf.erase(0, nl + 1);
        if (j.is_object() && j.contains("error")) {  // no context at all: the environment's fault
          finish(true);
          throw EnvironmentError(j["error"].is_string() ? j["error"].get<std::string>() : "the worker could not start");
        }
        try {
          if (j.is_object() && j.contains("driver")) {
            if (report.context_seconds == 0.0) report.context_seconds = since(tc);
            driver_known(driver_of(j.at("driver")));
            continue;
          }
          if (!j.is_object() || j.value("job", SIZE_MAX) != next) throw std::runtime_error("out of order");
          CaseResult r;
          unwire(j, r);
          take(next, std::move(r));
        } catch (const std::exception& e) {  // validated, never trusted
          CaseResult r;
          r.verdict = Verdict::crash;
          r.reason = std::string("the worker process sent an unreadable result: ") + e.what();
          take(next, std::move(r));
          finish(true);
          ++next;
          ended = true;
          break;
        }
        ++next;
        first = false;
        started = Clock::now();
      }
    }
  }
  if (opt.stop && *opt.stop && report.results.size() < report.planned)
    report.interrupted = fmt::format("stopped after {} of {} runs", report.results.size(), report.planned);
  // A run that checks nothing must not look like a green one
  if (report.results.empty() && report.input_errors.empty() && report.interrupted.empty()) {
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
