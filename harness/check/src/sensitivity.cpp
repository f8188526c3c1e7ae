#include "shadecheck/sensitivity.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "shadecheck/reference/effects.h"
#include "shadecheck/profile.h"
#include "shadecheck/runner.h"

namespace shadecheck {

bool CaseSensitivity::detects(ref::Mistake m) const {
  return std::find(detected.begin(), detected.end(), m) != detected.end();
}

namespace {

// The mistake's image as a shader would have stored it on the target
Image as_image(const ref::Expected& v, Target t, std::vector<std::uint8_t>& covered) {
  Image img(v.width, v.height);
  covered.assign(v.coverage.size(), 0);
  for (std::size_t i = 0; i < v.coverage.size(); ++i) {
    covered[i] = v.coverage[i] != ref::Coverage::none;
    for (std::size_t c = 0; c < 4; ++c) {
      double x = v.value[4 * i + c];
      if (t == Target::rgba8) x = std::round(std::clamp(x, 0.0, 1.0) * 255.0) / 255.0;
      img.rgba[4 * i + c] = static_cast<float>(x);
    }
  }
  return img;
}

}  // namespace

CaseSensitivity case_sensitivity(const CaseSpec& c, Target t) {
  CaseSensitivity out;
  out.case_name = c.name;
  const ref::Expected ex = expected_image(c);
  const Profile* profile = builtin_profile(c.profile);
  const bool eye = profile && profile->eye_space();
  for (ref::Mistake m : ref::all_mistakes()) {
    if (!ref::mistake_applies(m, c.scene, eye)) continue;
    out.applies.push_back(m);
    std::vector<std::uint8_t> covered;
    const Image img = as_image(ref::render_mistake(c.scene, m, eye), t, covered);
    if (compare(ex, img, covered, t, c.tolerance(t)).verdict == Verdict::fail) out.detected.push_back(m);
  }
  return out;
}

std::vector<CaseSensitivity> suite_sensitivity(const Suite& suite, Target t) {
  std::vector<CaseSensitivity> rows;
  for (const CaseSpec& c : suite.cases) rows.push_back(case_sensitivity(c, t));
  return rows;
}

std::string sensitivity_markdown(const std::vector<CaseSensitivity>& rows) {
  const std::vector<ref::Mistake> all = ref::all_mistakes();
  std::string h = "| case |";
  std::string rule = "|---|";
  for (std::size_t k = 0; k < all.size(); ++k) {
    h += fmt::format(" {} |", k + 1);
    rule += ":-:|";
  }
  std::string out = h + " detects |\n" + rule + "--:|\n";
  for (const CaseSensitivity& r : rows) {
    out += "| " + r.case_name + " |";
    for (ref::Mistake m : all) {
      const bool applies = std::find(r.applies.begin(), r.applies.end(), m) != r.applies.end();
      out += r.detects(m) ? " x |" : applies ? " . |" : "   |";
    }
    out += fmt::format(" {} of {} |\n", r.detected.size(), r.applies.size());
  }
  out += "\n| # | mistake | what it is | cases that detect it | cases it changes |\n|--:|---|---|--:|--:|\n";
  for (std::size_t k = 0; k < all.size(); ++k) {
    std::size_t det = 0, app = 0;
    for (const CaseSensitivity& r : rows) {
      det += r.detects(all[k]);
      app += std::find(r.applies.begin(), r.applies.end(), all[k]) != r.applies.end();
    }
    out += fmt::format("| {} | `{}` | {} | {} | {} |\n", k + 1, ref::mistake_name(all[k]), ref::mistake_description(all[k]),
                       det, app);
  }
  return out;
}

std::vector<std::string> unshown_claims(const CaseSpec& c, const CaseSensitivity& s) {
  std::vector<std::string> out;
  const auto claim = [&](ref::Mistake m, const std::string& by) {
    const bool blind = std::find(c.blind_to.begin(), c.blind_to.end(), m) != c.blind_to.end();
    if (!s.detects(m) && (!blind || by == "its 'detects' key"))
      out.push_back(fmt::format("{}: {} claims it detects {} ({}), but that mistake's image passes the case", c.name, by,
                                ref::mistake_name(m), ref::mistake_description(m)));
  };
  for (ref::Mistake m : c.detects) claim(m, "its 'detects' key");
  // A blindness said is a blindness checked: a case that does show the mistake says so wrongly
  for (ref::Mistake m : c.blind_to)
    if (s.detects(m))
      out.push_back(fmt::format("{}: its 'blind_to' key says it cannot show {}, but it does", c.name, ref::mistake_name(m)));
  const ref::Effects fx = ref::derive_effects(c.scene);
  // An effect the case simulates is one whose absence it must show; not so the hard cases, which
  // are about numerics: their highlight may be exactly 0, or the image undefined, by design
  if (c.name.rfind("hard.", 0) != 0) {
    if (fx.has(ref::kAttenuation)) claim(ref::Mistake::no_attenuation, "its distance term");
    if (fx.has(ref::kSpecular)) claim(ref::Mistake::no_specular, "its specular term");
    if (fx.has(ref::kAmbient) || fx.has(ref::kGlobalAmbient)) claim(ref::Mistake::no_ambient, "its ambient term");
  }
  const auto says = [&](const char* phrase) { return c.description.find(phrase) != std::string::npos; };
  if (says("normal matrix matters") || says("model and normal matrix differ"))
    claim(ref::Mistake::model_matrix_for_normals, "its description");
  if (says("renormalising the interpolated normal matters") || says("unrenormalised normal"))
    claim(ref::Mistake::normal_not_renormalised, "its description");
  return out;
}

std::vector<ref::Mistake> undetectable(const std::vector<CaseSensitivity>& rows) {
  std::vector<ref::Mistake> out;
  for (ref::Mistake m : ref::all_mistakes()) {
    bool applies = false, detected = false;
    for (const CaseSensitivity& r : rows) {
      applies = applies || std::find(r.applies.begin(), r.applies.end(), m) != r.applies.end();
      detected = detected || r.detects(m);
    }
    if (applies && !detected) out.push_back(m);
  }
  return out;
}

}  // namespace shadecheck
