// The catalogue of mistakes: each, where it applies, draws something other than the model.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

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
  Light d;  // and a directional one, for the mistakes of that kind
  d.direction = glm::normalize(dvec3(-1.0, 0.5, 1.0));
  d.diffuse = d.specular = dvec3(0.4);
  s.lights = {l, d};
  // Scaled across the sphere's axes and translated: every geometric mistake shows
  s.model = glm::translate(dmat4(1.0), dvec3(0.2, -0.1, 0.0)) * glm::rotate(dmat4(1.0), 0.5, dvec3(0.0, 0.0, 1.0)) *
            glm::scale(dmat4(1.0), dvec3(1.3, 0.8, 1.0));
  return s;
}

TEST(Mistakes, EveryMistakeChangesTheImageWhereItApplies) {
  EXPECT_GE(all_mistakes().size(), 29u);
  for (const Mistake m : all_mistakes()) {
    int tried = 0;
    for (const SpecularModel spec : {SpecularModel::phong, SpecularModel::blinn}) {
      for (const Frequency f : {Frequency::per_vertex, Frequency::per_fragment}) {
        const Scene s = scene(spec, f);
        if (!mistake_applies(m, s)) continue;
        EXPECT_TRUE(mistake_possible(m, s)) << mistake_name(m);
        ++tried;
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
    EXPECT_GT(tried, 0) << mistake_name(m) << " applies to none of the four scenes: it is never tried";
    EXPECT_FALSE(std::string(mistake_fix(m)).empty()) << mistake_name(m);
  }
  // Names are unique: a case's `detects` key and the matrix's columns go by them
  std::set<std::string> names;
  for (const Mistake m : all_mistakes()) EXPECT_TRUE(names.insert(mistake_name(m)).second) << mistake_name(m);
  // Blinn's half vector is no mistake of a Phong scene
  EXPECT_FALSE(mistake_applies(Mistake::half_vector_unnormalised, scene(SpecularModel::phong, Frequency::per_fragment)));
}

}  // namespace
}  // namespace shadecheck::ref

namespace shadecheck::ref {
namespace {

// A model-matrix mistake is possible in every lit scene, though it changes nothing where the
// model matrix is the identity: what the assignment author's warning rests on
TEST(Mistakes, PossibleIsWiderThanAppliesForTheGeometry) {
  Scene s = scene(SpecularModel::phong, Frequency::per_fragment);
  s.model = dmat4(1.0);
  for (const Mistake m : {Mistake::model_matrix_for_normals, Mistake::normal_not_transformed, Mistake::normal_as_point,
                          Mistake::position_not_transformed}) {
    EXPECT_FALSE(mistake_applies(m, s)) << mistake_name(m);
    EXPECT_TRUE(mistake_possible(m, s)) << mistake_name(m);
  }
}

// The light vector normalised per vertex and interpolated: exact at the vertices of a flat quad,
// different between them (a light close to it)
TEST(Mistakes, PerVertexLightVectorIsRightAtTheVerticesOnly) {
  Scene s = scene(SpecularModel::phong, Frequency::per_fragment);
  s.lights.resize(1);
  s.lights[0].position = dvec3(0.0, 0.0, 1.2);
  RasterOptions o;
  o.bands = false;
  const Expected good = render(s, o), bad = render_mistake(s, Mistake::light_vector_per_vertex);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < good.value.size(); ++i) differ += std::abs(good.value[i] - bad.value[i]) > 1e-3;
  EXPECT_GT(differ, 10u);
}

}  // namespace
}  // namespace shadecheck::ref
