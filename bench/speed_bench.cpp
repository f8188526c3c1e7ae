// The speed benchmark: ratios measured side by side in one run (docs/benchmarks.md).
//   1. The reference in float mode (fast_render.h: Highway SIMD, threads) against llvmpipe
//      drawing the same scene through the golden shaders (colour pass and read-back), per case;
//      and the expected image with its bands (scalar, and on SIMD lanes: band_lanes.h) against
//      the same draw, with the lanes' band width against the scalar band's.
//   2. The comparator against OpenImageIO's idiff on the same pair of RGBA32F images: in memory,
//      and reading both files first as idiff must.
//   3. The whole suite on both backends, and where its time goes (context, loading, reference,
//      compile, draw, compare, write).
//   4. The suite on OSMesa with images off, with the default images (the runs that did not
//      pass) and with images for every run, and the ratios to images off.
//   5. The suite on OSMesa twice with an empty reference cache: the reference's time in the second
//      run against the first's.
// Usage: speed_bench [CASES...] [--reps N] [--parts 1,2,...]. Needs idiff (openimageio-tools) for part 2.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

#include "bench_util.h"
#include "shadecheck/backend.h"
#include "shadecheck/case_file.h"
#include "shadecheck/compare.h"
#include "shadecheck/errors.h"
#include "shadecheck/golden.h"
#include "shadecheck/process.h"
#include "shadecheck/profile.h"
#include "shadecheck/reference/band_lanes.h"
#include "shadecheck/reference/fast_render.h"
#include "shadecheck/reference/raster.h"
#include "shadecheck/renderer.h"
#include "shadecheck/report.h"
#include "shadecheck/runner.h"

namespace {

using namespace shadecheck;
using Clock = std::chrono::steady_clock;

template <typename F> double median_time(int reps, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void write_exr(const std::string& path, int w, int h, const float* rgba) {
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::FLOAT);
  if (!out || !out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, rgba) || !out->close())
    throw EnvironmentError("cannot write " + path);
}

Image read_exr(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw EnvironmentError("cannot read " + path);
  Image img(in->spec().width, in->spec().height);
  in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, img.rgba.data());
  return img;
}

}  // namespace

int main(int argc, char** argv) {
  const shadecheck::bench::Args args = shadecheck::bench::parse_args(argc, argv, 9);
  const auto& [paths, reps, parts] = args;
  shadecheck::keep_freed_memory();  // as the shadecheck program does
  if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", "2", 1);
  try {
    const Suite suite = load_suite(paths);
    {
    // Parts 1 and 2 share one context; the renderer goes before it does
    std::unique_ptr<Backend> backend = open_backend("osmesa", {});
    Renderer renderer(*backend);
    const Profile& native = *builtin_profile("native");

    // 1. Reference in float mode vs llvmpipe
    if (args.part(1)) {
    std::printf("1. Reference in float mode (Highway %s, %d lanes, 2 threads) vs llvmpipe (LP_NUM_THREADS=%s), ms per image\n",
                ref::fast_simd_target(), ref::fast_simd_lanes(), std::getenv("LP_NUM_THREADS"));
    // The lanes this process takes (the widest target the CPU supports) and the baseline's
    const ref::BandLanes& lanes = ref::simd_band_lanes();
    const ref::BandLanes& base = ref::baseline_band_lanes();
    std::printf("   the expected image with both bands: scalar, and on SIMD lanes (Highway %s, %d doubles); the runner's:\n"
                "   the loose band only where llvmpipe's image lies outside the tight one; against llvmpipe; and the\n"
                "   runner's on the baseline's lanes (Highway %s, %d doubles)\n",
                lanes.target, lanes.lanes, base.target, base.lanes);
    std::printf("%-40s %9s %9s %7s | %10s %10s %10s %10s %7s | %9s\n", "case (golden shaders)", "ref float", "llvmpipe", "ratio",
                "ref double", "bands scal", "bands simd", "runner's", "ratio", "baseline");
    double log_sum = 0.0, log_bands = 0.0, log_full = 0.0, log_base = 0.0, width_sum = 0.0, width_max = 0.0;
    int n = 0;
    double worst = 1e300, worst_bands = 1e300;
    for (const CaseSpec& c : suite.cases) {
      if (c.profile != "native" || c.name.rfind("hard.", 0) == 0) continue;
      const std::string defines = effect_defines(ref::derive_effects(c.scene));
      const Program& prog = renderer.program(with_defines(c.vertex, defines), with_defines(c.fragment, defines));
      renderer.draw(prog, native, c.scene, Target::rgba32f, false);  // warm: JIT, framebuffer
      ref::render_float(c.scene, 2);
      const double tf = median_time(reps, [&] { (void)ref::render_float(c.scene, 2); });
      const double tg = median_time(reps, [&] { (void)renderer.draw(prog, native, c.scene, Target::rgba32f, false); });
      ref::RasterOptions value_only;
      value_only.bands = false;
      const double td = median_time(std::max(1, reps / 3), [&] { (void)ref::render(c.scene, value_only); });
      // The expected image with both bands everywhere (value, tight and loose bands, coverage,
      // undefined flags, per-term images), as grading computes it: scalar bands, and on the lanes
      ref::Expected scalar, simd, lazy;
      const double tb = median_time(std::max(1, reps / 3), [&] { scalar = expected_image(c, false, true); });
      const double ts = median_time(std::max(1, reps / 3), [&] { simd = expected_image(c); });
      // The runner's: the loose band on demand, where llvmpipe's image lies outside the tight band
      // (the pixels compare asks for, found once: which they are is the same every time)
      const Frame golden = renderer.draw(prog, native, c.scene, Target::rgba32f);
      std::vector<std::uint8_t> need;
      (void)compare(expected_image(c, false, false, 0.0, true), golden.color, golden.covered, Target::rgba32f,
                    c.tolerance(Target::rgba32f), &need);
      const double tl = median_time(std::max(1, reps / 3), [&] {
        lazy = expected_image(c, false, false, 0.0, true);
        if (!need.empty()) ref::complete_loose(c.scene, lazy, need);
      });
      double tl_base = tl;
      if (&base != &lanes) {
        ref::RasterOptions o = reference_options(c, false, false, 0.0, true);
        o.band_lanes = &base;
        tl_base = median_time(std::max(1, reps / 3), [&] {
          ref::Expected e = ref::render(c.scene, o);
          if (!need.empty()) ref::complete_loose(c.scene, e, need);
        });
      }
      log_base += std::log(tg / tl_base);
      std::printf("%-40s %9.2f %9.2f %6.2fx | %10.2f %10.2f %10.2f %10.2f %6.2fx | %9.2f\n", c.name.c_str(), 1e3 * tf,
                  1e3 * tg, tg / tf, 1e3 * td, 1e3 * tb, 1e3 * ts, 1e3 * tl, tg / tl, 1e3 * tl_base);
      log_sum += std::log(tg / tf);
      worst = std::min(worst, tg / tf);
      log_bands += std::log(tg / tl);
      worst_bands = std::min(worst_bands, tg / tl);
      log_full += std::log(tg / ts);
      // The fast band's width against the scalar band's, over the full pixels
      double ratio_sum = 0.0;
      std::size_t px = 0;
      for (std::size_t i = 0; i < lazy.coverage.size(); ++i) {
        if (lazy.coverage[i] != ref::Coverage::full) continue;
        for (std::size_t k = 4 * i; k < 4 * i + 3; ++k) {
          const double w = scalar.hi[k] - scalar.lo[k];
          const double q = w > 0.0 ? (lazy.hi[k] - lazy.lo[k]) / w : 1.0;
          ratio_sum += q, width_max = std::max(width_max, q), ++px;
        }
      }
      width_sum += px ? ratio_sum / static_cast<double>(px) : 1.0;
      ++n;
    }
    if (n == 0) throw InputError("", 0, "no golden cases under the given paths");
    std::printf("llvmpipe / reference float: geometric mean %.2fx, lowest %.2fx over %d cases (goal: >= 1)\n",
                std::exp(log_sum / n), worst, n);
    std::printf("both bands everywhere (bands simd) vs llvmpipe: geometric mean %.3f\n", std::exp(log_full / n));
    std::printf("the runner's on the baseline's lanes (%s) vs llvmpipe: geometric mean %.3f; %s / %s: %.2fx\n", base.target,
                std::exp(log_base / n), lanes.target, base.target, std::exp((log_bands - log_base) / n));
    std::printf("bands vs llvmpipe: geometric mean %.3f, lowest %.3f over %d cases (goal: >= 1.0, >= 0.5)\n",
                std::exp(log_bands / n), worst_bands, n);
    std::printf("runner's tight band width / scalar band width: mean %.4f, largest %.4f (goal: <= 1.5 on every case)\n\n",
                width_sum / n, width_max);
    }

    // 2. Comparator vs idiff on one RGBA32F pair
    if (args.part(2)) {
    const CaseSpec* pick = nullptr;
    for (const CaseSpec& c : suite.cases)
      if (c.profile == "native" && (!pick || c.name == "sphere.phong_directional")) pick = &c;
    const std::string defines = effect_defines(ref::derive_effects(pick->scene));
    const Program& prog = renderer.program(with_defines(pick->vertex, defines), with_defines(pick->fragment, defines));
    const Frame frame = renderer.draw(prog, native, pick->scene, Target::rgba32f);
    const ref::Expected ex = ref::render(pick->scene);
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("shadecheck_speed_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    std::vector<float> exp_rgba(ex.value.begin(), ex.value.end());
    const std::string fe = (dir / "expected.exr").string(), fa = (dir / "actual.exr").string();
    write_exr(fe, ex.width, ex.height, exp_rgba.data());
    write_exr(fa, ex.width, ex.height, frame.color.rgba.data());
    const Tolerance tol;
    const double t_mem = median_time(reps * 5, [&] { (void)compare(ex, frame.color, frame.covered, Target::rgba32f, tol); });
    const double t_files = median_time(reps, [&] {
      const Image a = read_exr(fa), e = read_exr(fe);
      (void)compare(ex, a, frame.covered, Target::rgba32f, tol);
    });
    const std::string cmd = "idiff -q -fail 1e-5 -abs '" + fe + "' '" + fa + "' > /dev/null 2>&1";
    const int probe = std::system(cmd.c_str());
    std::printf("2. Comparator vs OpenImageIO idiff, %s (%dx%d RGBA32F), ms\n", pick->name.c_str(), ex.width, ex.height);
    if (probe == -1 || (WIFEXITED(probe) && WEXITSTATUS(probe) == 127)) {
      std::printf("   idiff not found (Debian package openimageio-tools): ratio not measured\n\n");
    } else {
      const double t_idiff = median_time(reps, [&] { (void)std::system(cmd.c_str()); });
      std::printf("   shadecheck compare, images in memory        %8.3f   idiff / this: %6.1fx\n", 1e3 * t_mem, t_idiff / t_mem);
      std::printf("   shadecheck, reading both EXR files + compare %8.3f   idiff / this: %6.1fx (goal: >= 5)\n",
                  1e3 * t_files, t_idiff / t_files);
      std::printf("   idiff (a process: start, read both, compare) %8.3f\n\n", 1e3 * t_idiff);
    }
    std::filesystem::remove_all(dir);
    }
    }

    // 3. The suite on both backends
    if (args.part(3)) {
    std::printf("3. The whole suite (%zu cases, %zu mutants), images off, s\n", suite.cases.size(), suite.mutants.size());
    std::printf("%-22s %7s %8s %7s %9s %8s %7s %8s %7s\n", "backend", "wall", "context", "load", "reference", "compile",
                "draw", "compare", "write");
    for (const auto& [name, api] : {std::pair<const char*, ContextApi>{"osmesa", ContextApi::gl_compat},
                                    {"egl", ContextApi::gl_compat}, {"egl", ContextApi::gles3}}) {
      RunOptions opt;
      opt.paths = paths;
      opt.backend = name;
      opt.backend_options.api = api;
      opt.write_images = nullptr;
      // In this process: its GL state from parts 1 and 2 would not survive a fork into workers
      // (llvmpipe's threads stay in the parent), and the work measured is the same
      opt.case_timeout = 0.0;
      const RunReport rep = run_suite(opt);
      Timings t;
      for (const CaseResult& r : rep.results) {
        t.reference += r.time.reference;
        t.compile += r.time.compile;
        t.draw += r.time.draw;
        t.compare += r.time.compare;
        t.write += r.time.write;
      }
      const std::string label = std::string(name) + (api == ContextApi::gles3 ? " gles3" : " gl");
      std::printf("%-22s %7.2f %8.3f %7.3f %9.2f %8.2f %7.2f %8.2f %7.2f   exit %d\n", label.c_str(), rep.wall_seconds,
                  rep.context_seconds, rep.load_seconds, t.reference, t.compile, t.draw, t.compare, t.write,
                  rep.exit_code());
    }

    }

    // 4. What images cost: none, the default (failures), all
    if (args.part(4)) {
    std::printf("\n4. The suite on OSMesa by --images, s (written to a temporary folder)\n");
    double none_wall = 0.0;
    for (const ImagePolicy policy : {ImagePolicy::none, ImagePolicy::failures, ImagePolicy::all}) {
      const std::filesystem::path out = std::filesystem::temp_directory_path() / ("speed_bench_images_" + std::to_string(getpid()));
      RunOptions opt;
      opt.paths = paths;
      opt.backend = "osmesa";
      opt.out_dir = out.string();
      opt.images = policy;
      opt.case_timeout = 0.0;
      opt.write_images = policy == ImagePolicy::none ? ImageWriter() : ImageWriter(write_case_images);
      const RunReport rep = run_suite(opt);
      std::size_t with = 0;
      double write = 0.0;
      for (const CaseResult& r : rep.results) with += !r.images.empty(), write += r.time.write;
      if (policy == ImagePolicy::none) none_wall = rep.wall_seconds;
      std::printf("   --images %-9s wall %7.2f  write %6.2f  images for %4zu of %4zu runs   vs images off: %5.2fx%s\n",
                  image_policy_name(policy), rep.wall_seconds, write, with, rep.results.size(),
                  rep.wall_seconds / none_wall, policy == ImagePolicy::failures ? " (goal: <= 2)" : "");
      std::filesystem::remove_all(out);
    }

    }

    // 5. The reference cache: a cold run, then a warm one
    if (args.part(5)) {
    std::printf("\n5. The suite on OSMesa twice with a fresh reference cache, s (images off)\n");
    {
      const std::filesystem::path cache = std::filesystem::temp_directory_path() / ("speed_bench_cache_" + std::to_string(getpid()));
      double cold = 0.0;
      for (const char* pass : {"first (cold)", "second (warm)"}) {
        RunOptions opt;
        opt.paths = paths;
        opt.backend = "osmesa";
        opt.reference_cache.dir = cache.string();
        opt.case_timeout = 0.0;
        const RunReport rep = run_suite(opt);
        double reference = 0.0;
        std::size_t hits = 0;
        for (const CaseResult& r : rep.results) reference += r.time.reference, hits += r.reference_cached;
        if (cold == 0.0) cold = reference;
        std::uintmax_t bytes = 0;
        std::error_code ec;
        for (const auto& e : std::filesystem::directory_iterator(cache, ec)) bytes += e.file_size(ec);
        std::printf("   %-14s wall %7.2f  reference %7.2f  from the cache %4zu   cache %6.1f MiB   reference vs the first: %6.1f%%%s\n",
                    pass, rep.wall_seconds, reference, hits, static_cast<double>(bytes) / 1048576.0, 100.0 * reference / cold,
                    hits ? " (goal: < 5%)" : "");
      }
      std::filesystem::remove_all(cache);
    }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "speed_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
