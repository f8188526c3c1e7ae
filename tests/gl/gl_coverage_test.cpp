// The rasterizer's coverage classes against GL's render of the same triangles: every full pixel
// is covered in GL, every none pixel is empty. Seeded random triangles, and the cube and sphere.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <random>

#include "shadecheck/reference/mesh.h"
#include "shadecheck/reference/raster.h"
#include "shadecheck/renderer.h"

namespace shadecheck {
namespace {

using ref::Coverage;
using ref::dvec3;
using ref::dvec4;

const char* kVert = R"(attribute vec4 a_Position;
uniform mat4 u_MvpMatrix;
void main() { gl_Position = u_MvpMatrix * a_Position; }
)";
const char* kFrag = "void main() { gl_FragColor = vec4(1.0); }\n";

class GlCoverage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    backend_ = open_osmesa({}).release();
    renderer_ = new Renderer(*backend_);
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete backend_;
  }

  // Returns {full pixels GL left empty, none pixels GL covered, full pixels in all}
  static std::array<std::size_t, 3> check(const ref::Scene& s) {
    const Program& p = renderer_->program({"coverage.vert", kVert}, {"coverage.frag", kFrag});
    const Frame f = renderer_->draw(p, *builtin_profile("webgl-guide"), s, Target::rgba8);
    const std::vector<Coverage> cov = ref::coverage_only(s);
    std::array<std::size_t, 3> out{0, 0, 0};
    for (std::size_t i = 0; i < cov.size(); ++i) {
      if (cov[i] == Coverage::full) {
        ++out[2];
        if (!f.covered[i]) ++out[0];
      }
      if (cov[i] == Coverage::none && f.covered[i]) ++out[1];
    }
    return out;
  }

  static Backend* backend_;
  static Renderer* renderer_;
};
Backend* GlCoverage::backend_ = nullptr;
Renderer* GlCoverage::renderer_ = nullptr;

TEST_F(GlCoverage, RandomTrianglesAgreeWithGl) {
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> pos(-1.3, 1.3), depth(-0.9, 0.9);
  std::size_t full_total = 0;
  for (int trial = 0; trial < 40; ++trial) {
    ref::Scene s;
    s.width = 61 + trial % 7;  // odd sizes: pixel centres off the NDC grid
    s.height = 53 + trial % 5;
    for (int k = 0; k < 3 * (1 + trial % 4); ++k) {
      s.mesh.positions.emplace_back(pos(rng), pos(rng), depth(rng));
      s.mesh.normals.emplace_back(0, 0, 1);
      s.mesh.indices.push_back(static_cast<std::uint32_t>(k));
    }
    const auto r = check(s);
    EXPECT_EQ(r[0], 0u) << "trial " << trial << ": full pixels GL did not cover";
    EXPECT_EQ(r[1], 0u) << "trial " << trial << ": background pixels GL covered";
    full_total += r[2];
  }
  EXPECT_GT(full_total, 10000u);  // the test compares something
}

TEST_F(GlCoverage, SeedCubeAndSphereUnderPerspective) {
  for (int mesh = 0; mesh < 2; ++mesh) {
    ref::Scene s;
    s.width = s.height = 200;
    s.mesh = mesh == 0 ? ref::make_cube() : ref::make_sphere(24, 48);
    s.model = glm::rotate(ref::dmat4(1.0), glm::radians(33.0), dvec3(0.3, 1.0, 0.2));
    s.camera.projection = glm::perspective(glm::radians(30.0), 1.0, 1.0, 100.0);
    s.camera.view = glm::lookAt(dvec3(3, 3, 7), dvec3(0.0), dvec3(0, 1, 0));
    const auto r = check(s);
    EXPECT_EQ(r[0], 0u) << s.mesh.name;
    EXPECT_EQ(r[1], 0u) << s.mesh.name;
    EXPECT_GT(r[2], 5000u) << s.mesh.name;
  }
}

}  // namespace
}  // namespace shadecheck
