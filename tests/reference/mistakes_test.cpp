// The catalogue of mistakes: each, where it applies, draws something other than the model.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "scenes.h"
#include "shadecheck/reference/mesh.h"
#include "shadecheck/reference/mistakes.h"

namespace shadecheck::ref {
namespace {

Scene scene(SpecularModel spec, Frequency f) {
  Scene s = testing::lit_sphere(16, 32, dvec4(0.7, 0.5, 0.3, 1.0), 12.0, f, dvec3(0.0, 0.5, 4.0), 0.7, 96);
  s.specular_model = spec;
  s.attenuation = {true, 1.0, 0.1, 0.05};
  Light l;
  l.kind = LightKind::point;
  l.position = dvec3(1.0, 2.0, -1.5);  // beside and behind: the unlit side is in view
  l.ambient = dvec3(0.1);
  l.diffuse = l.specular = dvec3(0.9);
  s.lights = {l};
  s.model = glm::scale(dmat4(1.0), dvec3(1.3, 0.8, 1.0));
  return s;
}

TEST(Mistakes, EveryMistakeChangesTheImageWhereItApplies) {
  EXPECT_GE(all_mistakes().size(), 12u);
  for (const Mistake m : all_mistakes()) {
    for (const SpecularModel spec : {SpecularModel::phong, SpecularModel::blinn}) {
      for (const Frequency f : {Frequency::per_vertex, Frequency::per_fragment}) {
        const Scene s = scene(spec, f);
        if (!mistake_applies(m, s)) continue;
        RasterOptions o;
        o.bands = false;
        const Expected good = render(s, o), bad = render_mistake(s, m);
        double diff = 0.0;
        for (std::size_t i = 0; i < good.value.size(); ++i) diff = std::max(diff, std::abs(good.value[i] - bad.value[i]));
        EXPECT_GT(diff, 1e-3) << mistake_name(m) << (spec == SpecularModel::blinn ? " blinn" : " phong")
                              << (f == Frequency::per_fragment ? " per-fragment" : " per-vertex");
        EXPECT_NE(std::string(mistake_description(m)), "?");
      }
    }
  }
  // Blinn's half vector is no mistake of a Phong scene
  EXPECT_FALSE(mistake_applies(Mistake::half_vector_unnormalised, scene(SpecularModel::phong, Frequency::per_fragment)));
}

}  // namespace
}  // namespace shadecheck::ref
