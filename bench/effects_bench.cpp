// The effects benchmark: what the reference's effect-specialised kernels save.
//
// For every distinct effect set among the cases under the given paths (default: cases/), the
// first case with that set is measured side by side in one run with the kernel specialised for
// the case's effects and with the all-effects kernel (every term and both light kinds compiled
// in, fed the same scene: the unused terms compute zeros):
//   kernel  the illumination kernel alone, evaluated once per pixel of a megapixel at the mesh's
//           world-space vertices (what one full-screen image of the scene costs in shading);
//   render  the whole reference render (value only, no bands) per megapixel of its image, so
//           the kernel's share of the render shows.
// The two kernels' results are compared (they must agree exactly). A benchmark program, not a
// test: the figures depend on the machine; docs/benchmarks.md records them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bench_util.h"
#include "shadecheck/process.h"
#include "shadecheck/case_file.h"
#include "shadecheck/errors.h"
#include "shadecheck/reference/model.h"
#include "shadecheck/reference/raster.h"

namespace {

using Clock = std::chrono::steady_clock;
using namespace shadecheck;

using bench::median_time;

// The kernel's inputs at the mesh's vertices, in world space.
struct Samples {
  std::vector<ref::Vec3<double>> p, n;
  std::vector<ref::MaterialT<double>> m;
};
Samples samples(const ref::Scene& s) {
  Samples out;
  const ref::dmat3 nm = ref::normal_matrix(s.model);
  for (std::size_t i = 0; i < s.mesh.positions.size(); ++i) {
    const ref::dvec3 p = ref::dvec3(s.model * ref::dvec4(s.mesh.positions[i], 1.0));
    const ref::dvec3 n = glm::normalize(nm * s.mesh.normals[i]);
    out.p.emplace_back(p.x, p.y, p.z);
    out.n.emplace_back(n.x, n.y, n.z);
    out.m.push_back(ref::scene_material(s, i < s.mesh.colors.size() ? s.mesh.colors[i] : ref::dvec4(1.0)));
  }
  return out;
}

// One megapixel of kernel evaluations; returns a checksum so that nothing is optimised away.
double megapixel(ref::KernelFn<double> k, const ref::LightingT<double>& L, const Samples& x) {
  double sum = 0.0;
  const std::size_t n = x.p.size();
  for (std::size_t i = 0; i < 1000000; ++i) {
    const std::size_t j = i % n;
    const ref::Vec3<double> c = k(L, x.m[j], x.p[j], x.n[j]).total();
    sum += c.x + c.y + c.z;
  }
  return sum;
}

}  // namespace

int main(int argc, char** argv) {
  const auto [paths, reps, parts] = shadecheck::bench::parse_args(argc, argv, 5);
  shadecheck::keep_freed_memory();  // as the shadecheck program does
  Suite suite;
  try {
    suite = load_suite(paths);
  } catch (const InputError& e) {
    std::fprintf(stderr, "effects_bench: %s\n", e.what());
    return 2;
  }
  // The first case of each effect set (light count included: the loop is part of the cost)
  std::map<std::pair<std::uint32_t, int>, const CaseSpec*> sets;
  for (const CaseSpec& c : suite.cases) {
    const ref::Effects fx = ref::derive_effects(c.scene);
    sets.try_emplace({fx.mask, fx.light_count}, &c);
  }
  if (sets.empty()) {
    std::fprintf(stderr, "effects_bench: no cases under the given paths\n");
    return 2;
  }
  std::printf("Reference, ms per megapixel (median of %d), kernel specialised for the effect set vs all-effects\n", reps);
  std::printf("%-44s %-34s %8s %8s %7s | %8s %8s %7s\n", "effect set", "case", "kernel", "all-fx", "saving", "render",
              "all-fx", "saving");
  double sum_log = 0.0;
  for (const auto& [key, c] : sets) {
    const ref::Effects fx = ref::derive_effects(c->scene);
    const std::uint32_t all_mask = ref::kAllEffects | (fx.mask & ref::kBlinn);
    const ref::LightingT<double> L = ref::scene_lighting(c->scene);
    const Samples x = samples(c->scene);
    const ref::KernelFn<double> ks = ref::kernel_for<double>(fx.mask), ka = ref::kernel_for<double>(all_mask);
    double sum_s = 0.0, sum_a = 0.0;
    // Interleaved rounds, each order once, so that drift of the machine falls on both alike
    double ts = 0.0, ta = 0.0;
    for (int round = 0; round < 2; ++round) {
      const auto run_s = [&] { ts += median_time(reps, [&] { sum_s = megapixel(ks, L, x); }); };
      const auto run_a = [&] { ta += median_time(reps, [&] { sum_a = megapixel(ka, L, x); }); };
      if (round == 0) { run_s(); run_a(); } else { run_a(); run_s(); }
    }
    if (sum_s != sum_a) {
      std::fprintf(stderr, "effects_bench: %s: the two kernels disagree (%.17g vs %.17g)\n", c->name.c_str(), sum_s, sum_a);
      return 1;
    }
    ref::RasterOptions special;
    special.bands = false;
    ref::RasterOptions all = special;
    all.kernel_mask = all_mask;
    double rs = 0.0, ra = 0.0;
    for (int round = 0; round < 2; ++round) {
      const auto run_s = [&] { rs += median_time(reps, [&] { (void)ref::render(c->scene, special); }); };
      const auto run_a = [&] { ra += median_time(reps, [&] { (void)ref::render(c->scene, all); }); };
      if (round == 0) { run_s(); run_a(); } else { run_a(); run_s(); }
    }
    const double mp = static_cast<double>(c->scene.width) * c->scene.height / 1e6;
    sum_log += std::log(ta / ts);
    std::string name = fx.describe();
    if (name.size() > 44) name = name.substr(0, 41) + "...";
    std::printf("%-44s %-34s %8.1f %8.1f %6.2fx | %8.1f %8.1f %6.2fx\n", name.c_str(), c->name.c_str(), 1e3 * ts / 2,
                1e3 * ta / 2, ta / ts, 1e3 * rs / 2 / mp, 1e3 * ra / 2 / mp, ra / rs);
  }
  std::printf("Kernel: all-effects / specialised, geometric mean over %zu effect sets: %.2fx\n", sets.size(),
              std::exp(sum_log / static_cast<double>(sets.size())));
  return 0;
}
