#include "shadecheck/bench_accuracy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <functional>
#include <random>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include "shadecheck/backend.h"
#include "shadecheck/case_file.h"
#include "shadecheck/compare.h"
#include "shadecheck/errors.h"
#include "shadecheck/golden.h"
#include "shadecheck/profile.h"
#include "shadecheck/reference/band.h"
#include "shadecheck/reference/fast_render.h"
#include "shadecheck/reference/kernel_inputs.h"
#include "shadecheck/reference/mesh.h"
#include "shadecheck/reference/mpfr_real.h"
#include "shadecheck/reference/raster.h"
#include "shadecheck/renderer.h"

namespace shadecheck {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// One row of the results: a way of computing the image, its cost and its error.
struct Row {
  std::string part, what;
  double ms_per_mp = 0.0;     // time per megapixel (kernel evaluations, or image pixels)
  double max_err = 0.0, mean_err = 0.0;  // against the exact value (output units)
  std::string note;
};

// Kernel inputs at random points of the scene's surface (world space, interpolated normal),
// the way per-fragment shading sees them.
struct Sample {
  ref::Vec3<double> p, n, base;
};
std::vector<Sample> surface_samples(const ref::Scene& s, int count) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const ref::dmat3 nm = ref::normal_matrix(s.model);
  std::vector<Sample> out;
  const std::size_t tris = s.mesh.indices.size() / 3;
  for (int i = 0; i < count; ++i) {
    const std::size_t t = std::size_t(u(rng) * double(tris)) % tris;
    double a = u(rng), b = u(rng);
    if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
    const double w[3] = {1.0 - a - b, a, b};
    ref::dvec3 p(0.0), n(0.0), c(0.0);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = s.mesh.indices[3 * t + std::size_t(k)];
      p += ref::dvec3(s.model * ref::dvec4(s.mesh.positions[v], 1.0)) * w[k];
      n += glm::normalize(nm * s.mesh.normals[v]) * w[k];
      c += (v < s.mesh.colors.size() ? ref::dvec3(s.mesh.colors[v]) : s.material.kd) * w[k];
    }
    // Inputs as the GL would receive them: binary32 values
    const auto f = [](const ref::dvec3& x) {
      return ref::Vec3<double>(double(float(x.x)), double(float(x.y)), double(float(x.z)));
    };
    out.push_back({f(p), f(n), f(c)});
  }
  return out;
}

template <typename T, typename In>
double eval_all(const ref::Scene& s, const std::vector<Sample>& xs, In in, std::vector<double>& out) {
  const auto mask = ref::derive_effects(s).mask;
  const ref::KernelFn<T> k = ref::kernel_for<T>(mask);
  const ref::LightingT<T> L = ref::lighting_for<T>(s, in);
  const auto v3 = [&](const ref::Vec3<double>& v) { return ref::Vec3<T>(in(v.x), in(v.y), in(v.z)); };
  out.resize(3 * xs.size());
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const ref::Vec3<T> c = k(L, ref::material_for<T>(s, v3(xs[i].base), in), v3(xs[i].p), v3(xs[i].n)).total();
    out[3 * i] = double(c.x), out[3 * i + 1] = double(c.y), out[3 * i + 2] = double(c.z);
  }
  return since(t0);
}

// The reference's modes on one scene's surface: float, double, bands, the MPFR oracle.
void reference_modes(const CaseSpec& c, int n, std::vector<Row>& rows) {
  const std::vector<Sample> xs = surface_samples(c.scene, n);
  std::vector<double> exact, d, f;
  // The oracle on a subset (it is slow); errors are measured where it ran
  const int n_oracle = std::min(n, 20000);
  const std::vector<Sample> xo(xs.begin(), xs.begin() + n_oracle);
  std::vector<double> mp(3 * xo.size());
  {
    const auto mask = ref::derive_effects(c.scene).mask;
    const auto in = [](double x) { return ref::MpReal(x); };
    const ref::LightingT<ref::MpReal> L = ref::lighting_for<ref::MpReal>(c.scene, in);
    const auto k = ref::kernel_for<ref::MpReal>(mask);
    const auto v3 = [&](const ref::Vec3<double>& v) { return ref::Vec3<ref::MpReal>(in(v.x), in(v.y), in(v.z)); };
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < xo.size(); ++i) {
      const auto r = k(L, ref::material_for<ref::MpReal>(c.scene, v3(xo[i].base), in), v3(xo[i].p), v3(xo[i].n)).total();
      mp[3 * i] = r.x.to_double(), mp[3 * i + 1] = r.y.to_double(), mp[3 * i + 2] = r.z.to_double();
    }
    rows.push_back({"reference", "oracle (MPFR 128 bit): " + c.name, 1e3 * since(t0) / double(xo.size()) * 1e6, 0.0, 0.0,
                    "the exact value"});
  }
  const auto errors = [&](const std::vector<double>& v, Row& r) {
    double mx = 0.0, sum = 0.0;
    for (std::size_t i = 0; i < mp.size(); ++i) {
      const double e = std::abs(v[i] - mp[i]);
      mx = std::max(mx, e);
      sum += e;
    }
    r.max_err = mx;
    r.mean_err = sum / double(mp.size());
  };
  const double mpx = double(xs.size()) / 1e6;
  Row rf{"reference", "float: " + c.name, 1e3 * eval_all<float>(c.scene, xs, [](double x) { return float(x); }, f) / mpx,
         0.0, 0.0, "against the oracle"};
  errors(f, rf);
  Row rd{"reference", "double: " + c.name, 1e3 * eval_all<double>(c.scene, xs, [](double x) { return x; }, d) / mpx,
         0.0, 0.0, "against the oracle"};
  errors(d, rd);
  // Bands: the width, and whether the oracle is inside
  std::vector<double> lo, hi;
  lo.resize(3 * xs.size());
  hi.resize(3 * xs.size());
  const auto mask = ref::derive_effects(c.scene).mask;
  using B = ref::HighpBand;
  const auto kb = ref::kernel_for<B>(mask);
  const auto in = [](double x) { return B(x); };
  const ref::LightingT<B> Lb = ref::lighting_for<B>(c.scene, B::input);
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const auto v3 = [&](const ref::Vec3<double>& v) { return ref::Vec3<B>(in(v.x), in(v.y), in(v.z)); };
    const auto r = kb(Lb, ref::material_for<B>(c.scene, v3(xs[i].base), B::input), v3(xs[i].p), v3(xs[i].n)).total();
    lo[3 * i] = r.x.lo, lo[3 * i + 1] = r.y.lo, lo[3 * i + 2] = r.z.lo;
    hi[3 * i] = r.x.hi, hi[3 * i + 1] = r.y.hi, hi[3 * i + 2] = r.z.hi;
  }
  const double tb = since(t0);
  double wmax = 0.0, wsum = 0.0;
  std::size_t outside = 0;
  for (std::size_t i = 0; i < lo.size(); ++i) {
    wmax = std::max(wmax, hi[i] - lo[i]);
    wsum += hi[i] - lo[i];
    if (i < mp.size() && !(mp[i] >= lo[i] && mp[i] <= hi[i])) ++outside;
  }
  Row rb{"reference", "band (tight): " + c.name, 1e3 * tb / mpx, wmax, wsum / double(lo.size()),
         fmt::format("band width (max, mean); oracle outside the band at {} of {} channels", outside, mp.size())};
  rows.push_back(rf);
  rows.push_back(rd);
  rows.push_back(rb);
}

// One GL image against the exact per-pixel model of the same mesh (the reference rendered per
// fragment), over the pixels both cover fully.
struct GlRun {
  double ms = 0.0, max_err = 0.0, mean_err = 0.0;
};
GlRun gl_against_exact(Renderer& r, const ref::Scene& scene, Target target, bool mediump) {
  const Profile& native = *builtin_profile("native");
  const ref::Effects fx = ref::derive_effects(scene);
  const std::string defines = effect_defines(fx) + (mediump ? "#define SHADECHECK_MEDIUMP\n" : "");
  const Program& prog = r.program(with_defines(golden_vertex(), defines), with_defines(golden_fragment(), defines));
  r.draw(prog, native, scene, target, false);  // warm
  std::vector<double> times;
  Frame frame;
  for (int i = 0; i < 5; ++i) {
    const auto t0 = Clock::now();
    frame = r.draw(prog, native, scene, target, i == 4);
    if (i < 4) times.push_back(since(t0));
  }
  std::sort(times.begin(), times.end());
  ref::Scene exact_scene = scene;
  exact_scene.frequency = ref::Frequency::per_fragment;
  ref::RasterOptions o;
  o.bands = false;
  const ref::Expected ex = ref::render(exact_scene, o);
  GlRun out;
  out.ms = 1e3 * times[times.size() / 2];
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ex.coverage.size(); ++i) {
    if (ex.coverage[i] != ref::Coverage::full || ex.undefined[i] || !frame.covered[i]) continue;
    for (std::size_t c = 0; c < 3; ++c) {
      double e = ex.value[4 * i + c];
      if (target == Target::rgba8) e = std::clamp(e, 0.0, 1.0);
      const double err = std::abs(double(frame.color.rgba[4 * i + c]) - e);
      out.max_err = std::max(out.max_err, err);
      sum += err;
      ++n;
    }
  }
  out.mean_err = n ? sum / double(n) : 0.0;
  return out;
}

// The scene of the GL side: a sphere with a sharp Phong highlight from a point light.
ref::Scene gl_scene(int stacks, ref::Frequency f) {
  ref::Scene s;
  s.mesh = ref::make_sphere(stacks, 2 * stacks);
  ref::set_uniform_color(s.mesh, ref::dvec4(0.8, 0.3, 0.2, 1.0));
  s.material.base_from_vertex = true;
  s.material.ks = ref::dvec3(1.0);
  s.material.shininess = 40.0;
  s.frequency = f;
  s.global_ambient = ref::dvec3(0.1);
  ref::Light l;
  l.kind = ref::LightKind::point;
  l.position = ref::dvec3(2.0, 2.5, 4.0);
  l.diffuse = ref::dvec3(0.8);
  l.specular = ref::dvec3(1.0);
  s.lights = {l};
  s.camera.eye = ref::dvec3(0.0, 0.5, 4.5);
  s.camera.view = glm::lookAt(s.camera.eye, ref::dvec3(0.0), ref::dvec3(0.0, 1.0, 0.0));
  s.camera.projection = glm::perspective(glm::radians(35.0), 1.0, 1.0, 20.0);
  s.width = s.height = 256;
  return s;
}

std::string svg_plot(const std::vector<Row>& rows) {
  // log10(time) on x, log10(mean error) on y; one point per row with an error
  const double W = 900, H = 560, L = 80, R = 340, T = 30, Bm = 60;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  std::vector<std::tuple<double, double, std::string, std::string>> pts;
  for (const Row& r : rows) {
    if (!(r.mean_err > 0.0) || !(r.ms_per_mp > 0.0) || r.note.find("band width") != std::string::npos) continue;
    const double x = std::log10(r.ms_per_mp), y = std::log10(r.mean_err);
    pts.emplace_back(x, y, r.what, r.part);
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  if (pts.empty()) return "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n";
  x0 = std::floor(x0), x1 = std::ceil(x1) + (x1 == std::ceil(x1) ? 1 : 0), y0 = std::floor(y0), y1 = std::ceil(y1);
  const auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  const auto py = [&](double y) { return T + (y1 - y) / (y1 - y0) * (H - T - Bm); };
  std::string s = fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" font-size=\"11\">\n", W, H);
  s += fmt::format("<rect width=\"{}\" height=\"{}\" fill=\"white\"/>\n", W, H);
  for (double x = x0; x <= x1; x += 1)
    s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#ddd\"/><text x=\"{0}\" y=\"{3}\" text-anchor=\"middle\">1e{4:.0f}</text>\n",
                     px(x), T, H - Bm, H - Bm + 16, x);
  for (double y = y0; y <= y1; y += 1)
    s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"#ddd\"/><text x=\"{3}\" y=\"{4}\" text-anchor=\"end\">1e{5:.0f}</text>\n",
                     L, py(y), W - R, L - 6, py(y) + 4, y);
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">time, ms per megapixel (log)</text>\n", (L + W - R) / 2, H - 20);
  s += fmt::format("<text x=\"18\" y=\"{}\" transform=\"rotate(-90 18 {})\" text-anchor=\"middle\">mean error against the exact model (log)</text>\n",
                   (T + H - Bm) / 2, (T + H - Bm) / 2);
  int k = 0;
  for (const auto& [x, y, what, part] : pts) {
    const char* colour = part == "reference" ? "#1f77b4" : "#d62728";
    s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"{}\"/><text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n", px(x),
                     py(y), colour, px(x) + 6, py(y) - 4, ++k);
    std::string label = what;
    for (char& ch : label)
      if (ch == '<' || ch == '>' || ch == '&') ch = ' ';
    s += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"{}\">{}. {}</text>\n", W - R + 12, T + 14 * k, colour, k, label);
  }
  s += "</svg>\n";
  return s;
}

// Every highp hard case: how much wider its tight band is than the first-order bound of the
// same arithmetic (ref::band_ratio), against the case's limit. `over` counts cases beyond it.
std::string band_ratio_table(const Suite& suite, int& over) {
  std::string md =
      "| case | max ratio | at (x, y, channel) | mean | min | pixels | left out (kink) | limit | why |\n"
      "|---|---:|---|---:|---:|---:|---:|---:|---|\n";
  std::cout << fmt::format("\n{:<36} {:>9} {:>18} {:>6} {:>6} {:>7} {:>6} {:>6}\n", "tight band / first-order bound",
                           "max", "at", "mean", "min", "pixels", "kinks", "limit");
  for (const CaseSpec& c : suite.cases) {
    if (c.name.rfind("hard.", 0) != 0 || c.precision != ref::Precision::highp) continue;
    ref::RasterOptions o;
    o.first_order = true;
    const ref::BandRatio r = ref::band_ratio(ref::render(c.scene, o));
    const bool bad = r.max > c.band_ratio_limit;
    over += bad ? 1 : 0;
    const std::string at = r.pixels ? fmt::format("({}, {}, {})", r.x, r.y, "RGB"[r.channel]) : "-";
    const std::string why = r.pixels ? c.band_ratio_why
                                     : (r.kinks ? "every defined pixel lies at a kink of the model" : "every pixel undefined");
    std::cout << fmt::format("{:<36} {:>9.3f} {:>18} {:>6.3f} {:>6.3f} {:>7} {:>6} {:>6.1f}{}\n", c.name, r.max, at, r.mean,
                             r.min, r.pixels, r.kinks, c.band_ratio_limit, bad ? "  OVER ITS LIMIT" : "");
    md += fmt::format("| {} | {:.3f} | {} | {:.3f} | {:.3f} | {} | {} | {:.1f}{} | {} |\n", c.name, r.max, at, r.mean, r.min,
                      r.pixels, r.kinks, c.band_ratio_limit, bad ? " (over)" : "", why);
  }
  return md;
}

// The sensitivity of the verdict: each parameter of a library scene perturbed by relative sizes
// 1e-1 .. 1e-6, the perturbed model computed exactly (what a shader with that one mistake and no
// rounding error would draw; RGBA8: rounded to the nearest code), compared with the unperturbed
// case's bands. The smallest size that fails, and the smallest that warns (or fails), per target.
std::string sensitivity_table(const Suite& suite) {
  using Apply = std::function<bool(ref::Scene&, double)>;
  const auto rotate = [](ref::dvec3 v, double angle) {
    ref::dvec3 axis = glm::cross(v, ref::dvec3(0.0, 1.0, 0.0));
    if (glm::length(axis) < 1e-6 * glm::length(v)) axis = glm::cross(v, ref::dvec3(1.0, 0.0, 0.0));
    return ref::dvec3(glm::rotate(ref::dmat4(1.0), angle, glm::normalize(axis)) * ref::dvec4(v, 0.0));
  };
  const std::vector<std::pair<std::string, Apply>> params = {
      {"shininess", [](ref::Scene& s, double e) {
         s.material.shininess *= 1.0 + e;
         return glm::length(s.material.ks) > 0.0;
       }},
      {"k_a (the ambient term)", [](ref::Scene& s, double e) {
         bool any = glm::length(s.global_ambient) > 0.0;
         s.global_ambient *= 1.0 + e;
         for (ref::Light& l : s.lights) any = any || glm::length(l.ambient) > 0.0, l.ambient *= 1.0 + e;
         return any;
       }},
      {"k_d (the diffuse term)", [](ref::Scene& s, double e) {
         bool any = false;
         for (ref::Light& l : s.lights) any = any || glm::length(l.diffuse) > 0.0, l.diffuse *= 1.0 + e;
         return any;
       }},
      {"light direction (radians)", [&](ref::Scene& s, double e) {
         for (ref::Light& l : s.lights) {
           if (l.kind == ref::LightKind::directional) l.direction = rotate(l.direction, e);
           else l.position = rotate(l.position, e);
         }
         return !s.lights.empty();
       }},
      {"normal matrix", [](ref::Scene& s, double e) {
         for (ref::dvec3& n : s.mesh.normals) n += e * ref::dvec3(n.y, n.z, n.x);
         return !s.mesh.normals.empty();
       }},
      {"distance coefficients", [](ref::Scene& s, double e) {
         s.attenuation.a *= 1.0 + e, s.attenuation.b *= 1.0 + e, s.attenuation.c *= 1.0 + e;
         return s.attenuation.enabled;
       }},
  };
  const double sizes[] = {1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
  std::string md =
      "| case | parameter | RGBA32F fails from | RGBA32F warns from | RGBA8 fails from | RGBA8 warns from |\n"
      "|---|---|---:|---:|---:|---:|\n";
  std::cout << fmt::format("\n{:<36} {:<26} {:>12} {:>12} {:>12} {:>12}\n", "sensitivity (smallest size)", "parameter",
                           "f32 fail", "f32 warn", "u8 fail", "u8 warn");
  for (const char* name : {"sphere.phong_point_per_fragment", "sphere.phong_directional", "sphere.phong_point_per_vertex",
                           "sphere.quadratic_attenuation", "hard.alpha_1e4"}) {
    const auto it = std::find_if(suite.cases.begin(), suite.cases.end(), [&](const CaseSpec& c) { return c.name == name; });
    if (it == suite.cases.end()) continue;
    ref::RasterOptions o;
    o.precision = it->precision;
    const ref::Expected ex = ref::render(it->scene, o);
    std::vector<std::uint8_t> covered(ex.coverage.size());
    for (std::size_t i = 0; i < covered.size(); ++i) covered[i] = ex.coverage[i] != ref::Coverage::none;
    for (const auto& [pname, apply] : params) {
      std::string cells[4] = {"-", "-", "-", "-"};  // f32 fail, f32 warn, u8 fail, u8 warn
      bool applies = true;
      for (double e : sizes) {
        ref::Scene s = it->scene;
        if (!apply(s, e)) {
          applies = false;
          break;
        }
        ref::RasterOptions vo;
        vo.bands = false;
        const ref::Expected px = ref::render(s, vo);
        for (int t = 0; t < 2; ++t) {
          const Target target = t == 0 ? Target::rgba32f : Target::rgba8;
          Image img(ex.width, ex.height);
          for (std::size_t k = 0; k < img.rgba.size(); ++k) {
            const double v = px.value[k];
            img.rgba[k] = t == 0 ? static_cast<float>(v) : static_cast<float>(std::nearbyint(std::clamp(v, 0.0, 1.0) * 255.0) / 255.0);
          }
          const Verdict v = compare(ex, img, covered, target, Tolerance{}).verdict;
          const std::string size = fmt::format("{:g}", e);
          if (v == Verdict::fail) cells[2 * t] = size;
          if (v == Verdict::fail || v == Verdict::warn) cells[2 * t + 1] = size;
        }
      }
      if (!applies) cells[0] = cells[1] = cells[2] = cells[3] = "n/a";
      std::cout << fmt::format("{:<36} {:<26} {:>12} {:>12} {:>12} {:>12}\n", name, pname, cells[0], cells[1], cells[2], cells[3]);
      md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", name, pname, cells[0], cells[1], cells[2], cells[3]);
    }
  }
  return md;
}

}  // namespace

int bench_accuracy(const AccuracyOptions& opt) {
  std::vector<Row> rows;
  const Suite suite = load_suite({opt.cases});
  // Reference modes, on library scenes with every kind of term
  for (const char* name : {"sphere.phong_point_per_fragment", "sphere.eight_lights_per_fragment", "hard.alpha_1e4"}) {
    const auto it = std::find_if(suite.cases.begin(), suite.cases.end(), [&](const CaseSpec& c) { return c.name == name; });
    if (it != suite.cases.end()) reference_modes(*it, opt.samples, rows);
  }
  // The whole reference image: float mode and double with bands
  {
    const ref::Scene s = gl_scene(32, ref::Frequency::per_fragment);
    const double mp = double(s.width) * s.height / 1e6;
    auto t0 = Clock::now();
    for (int i = 0; i < 5; ++i) (void)ref::render_float(s, 2);
    const double tf = since(t0) / 5;
    t0 = Clock::now();
    const ref::Expected ex = ref::render(s);
    const double tb = since(t0);
    const ref::FastImage fi = ref::render_float(s, 2);
    double mx = 0.0, sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < ex.coverage.size(); ++i) {
      if (ex.coverage[i] != ref::Coverage::full || ex.undefined[i]) continue;
      for (std::size_t c = 0; c < 3; ++c) {
        const double e = std::abs(double(fi.rgba[4 * i + c]) - ex.value[4 * i + c]);
        mx = std::max(mx, e), sum += e, ++n;
      }
    }
    rows.push_back({"reference image", "float mode, SIMD + 2 threads (sphere 32x64)", 1e3 * tf / mp, mx, sum / double(n),
                    "error against the double image"});
    rows.push_back({"reference image", "double + tight and loose bands (sphere 32x64)", 1e3 * tb / mp, 0.0, 0.0,
                    "the expected image the harness compares against"});
  }
  // GL side
  std::unique_ptr<Backend> backend = open_backend(opt.backend, {});
  {
    Renderer r(*backend);
    for (int stacks : {6, 12, 24, 48, 96}) {
      for (ref::Frequency f : {ref::Frequency::per_vertex, ref::Frequency::per_fragment}) {
        const ref::Scene s = gl_scene(stacks, f);
        const GlRun g = gl_against_exact(r, s, Target::rgba32f, false);
        const double mp = double(s.width) * s.height / 1e6;
        rows.push_back({"GL", fmt::format("{} sphere {}x{}, RGBA32F, highp",
                                          f == ref::Frequency::per_vertex ? "per-vertex" : "per-fragment", stacks, 2 * stacks),
                        g.ms / mp, g.max_err, g.mean_err, "against the exact per-pixel model of the same mesh"});
      }
    }
    const ref::Scene s = gl_scene(48, ref::Frequency::per_fragment);
    const double mp = double(s.width) * s.height / 1e6;
    const GlRun g8 = gl_against_exact(r, s, Target::rgba8, false);
    rows.push_back({"GL", "per-fragment sphere 48x96, RGBA8, highp", g8.ms / mp, g8.max_err, g8.mean_err,
                    "quantisation: at most half an LSB (0.00196) if rounded"});
  }
  backend.reset();
  // highp against mediump, on GLES 3
  try {
    BackendOptions bo;
    bo.api = ContextApi::gles3;
    std::unique_ptr<Backend> es = open_backend("egl", bo);
    Renderer r(*es);
    const ref::Scene s = gl_scene(48, ref::Frequency::per_fragment);
    const double mp = double(s.width) * s.height / 1e6;
    for (bool mediump : {false, true}) {
      const GlRun g = gl_against_exact(r, s, Target::rgba32f, mediump);
      rows.push_back({"GL", fmt::format("per-fragment sphere 48x96, RGBA32F, GLES 3 {}", mediump ? "mediump" : "highp"),
                      g.ms / mp, g.max_err, g.mean_err, mediump ? "ESSL allows relative 2^-10 per operation" : ""});
    }
  } catch (const EnvironmentError& e) {
    rows.push_back({"GL", "GLES 3 highp vs mediump", 0.0, 0.0, 0.0, std::string("not measured: ") + e.what()});
  }

  // Print, and write the table and the plot
  std::string md = "| part | what | ms per megapixel | max error | mean error | note |\n|---|---|---:|---:|---:|---|\n";
  std::string csv = "part,what,ms_per_megapixel,max_error,mean_error,note\n";
  std::cout << fmt::format("{:<16} {:<62} {:>12} {:>10} {:>10}  {}\n", "part", "what", "ms/MP", "max err", "mean err", "note");
  for (const Row& r : rows) {
    std::cout << fmt::format("{:<16} {:<62} {:>12.3f} {:>10.3g} {:>10.3g}  {}\n", r.part, r.what, r.ms_per_mp, r.max_err,
                             r.mean_err, r.note);
    md += fmt::format("| {} | {} | {:.3f} | {:.3g} | {:.3g} | {} |\n", r.part, r.what, r.ms_per_mp, r.max_err, r.mean_err, r.note);
    csv += fmt::format("{},\"{}\",{:.6g},{:.6g},{:.6g},\"{}\"\n", r.part, r.what, r.ms_per_mp, r.max_err, r.mean_err, r.note);
  }
  std::filesystem::create_directories(opt.out_dir);
  const std::pair<std::string, std::string> files[] = {
      {"accuracy.md", md}, {"accuracy.csv", csv}, {"accuracy.svg", svg_plot(rows)}};
  for (const auto& [name, text] : files) {
    std::ofstream out(opt.out_dir + "/" + name);
    out << text;
    if (!out) {
      std::cerr << "shadecheck: cannot write " << opt.out_dir << "/" << name << "\n";
      return 2;
    }
  }
  // The bands themselves: against a first-order bound, and what they let through
  int over = 0;
  const std::string bands_md = "## Tight band against the first-order bound (highp hard cases)\n\n" +
                               band_ratio_table(suite, over) +
                               "\n## Sensitivity: the smallest perturbation that fails and warns\n\n" + sensitivity_table(suite);
  {
    std::ofstream out(opt.out_dir + "/bands.md");
    out << bands_md;
    if (!out) {
      std::cerr << "shadecheck: cannot write " << opt.out_dir << "/bands.md\n";
      return 2;
    }
  }
  std::cout << "Written: " << opt.out_dir << "/accuracy.md, accuracy.csv, accuracy.svg, bands.md\n";
  if (over) {
    std::cout << over << " hard case(s) with a tight band more than its limit wider than the first-order bound\n";
    return 1;
  }
  return 0;
}

}  // namespace shadecheck
