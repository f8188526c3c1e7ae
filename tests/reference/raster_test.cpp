// The rasterizer on scenes whose coverage and values are known exactly.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <string>
#include <vector>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>

#include "shadecheck/reference/mesh.h"
#include "shadecheck/reference/raster.h"

namespace shadecheck::ref {
namespace {

// One triangle in NDC, drawn with identity matrices into a w x h image.
Scene triangle_scene(dvec3 a, dvec3 b, dvec3 c, int w = 16, int h = 16) {
  Scene s;
  s.width = w;
  s.height = h;
  s.mesh.positions = {a, b, c};
  s.mesh.normals = {dvec3(0, 0, 1), dvec3(0, 0, 1), dvec3(0, 0, 1)};
  s.mesh.indices = {0, 1, 2};
  s.material.kd = dvec3(1.0);
  Light l;
  l.direction = dvec3(0, 0, 1);
  l.diffuse = dvec3(0.5, 0.25, 1.0);
  s.lights = {l};
  return s;
}

TEST(Raster, HalfScreenTriangleCoversTheLowerRightHalf) {
  // Corners (-1,-1), (1,-1), (1,1): the pixels below the diagonal are covered (y up in NDC).
  const Scene s = triangle_scene({-1, -1, 0}, {1, -1, 0}, {1, 1, 0});
  const Expected ex = render(s);
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      const int wy = 15 - y;  // window y (bottom up)
      const Coverage c = ex.coverage[ex.index(x, y)];
      // Pixel centres (x+.5, wy+.5) lie exactly on the diagonal when x == wy: partial
      if (x == wy) EXPECT_EQ(c, Coverage::partial) << x << "," << y;
      else if (x > wy) EXPECT_EQ(c, Coverage::full) << x << "," << y;
      else EXPECT_EQ(c, Coverage::none) << x << "," << y;
    }
  }
  // A flat-lit triangle: every full pixel holds k_d * L_d * (n.l)
  const std::size_t i = ex.index(12, 12);
  EXPECT_DOUBLE_EQ(ex.value[4 * i + 0], 0.5);
  EXPECT_DOUBLE_EQ(ex.value[4 * i + 1], 0.25);
  EXPECT_DOUBLE_EQ(ex.value[4 * i + 2], 1.0);
}

// The planes are allocated unwritten and each pixel is written once: wherever nothing covers a
// pixel it must still hold the clear colour, in every plane, also in memory an image with
// another clear colour had just used (what the heap hands back first)
TEST(Raster, UncoveredPixelsHoldTheClearColourInEveryPlane) {
  for (const bool loose : {true, false}) {
    Scene s = triangle_scene({-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0, 0.5, 0}, 96, 80);
    s.clear_color = dvec4(0.75, 0.5, 0.25, 1.0);
    RasterOptions o;
    o.loose = loose;
    { const Expected before = render(s, o); }
    s.clear_color = dvec4(0.125, -2.0, 3.5, 0.0);
    const Expected ex = render(s, o);
    std::vector<const Plane*> planes = {&ex.value, &ex.lo, &ex.hi};
    if (loose) planes.insert(planes.end(), {&ex.loose_lo, &ex.loose_hi});
    ASSERT_EQ(ex.loose_lo.size(), loose ? ex.value.size() : 0u);
    std::size_t none = 0;
    for (std::size_t i = 0; i < ex.coverage.size(); ++i) {
      if (ex.coverage[i] != Coverage::none) continue;
      ++none;
      for (std::size_t k = 0; k < planes.size(); ++k)
        for (std::size_t c = 0; c < 4; ++c)
          ASSERT_EQ((*planes[k])[4 * i + c], s.clear_color[static_cast<int>(c)]) << "pixel " << i << " plane " << k;
    }
    EXPECT_GT(none, 4000u);
    EXPECT_GT(ex.count(Coverage::full), 500u);
  }
}

// The runner's image leaves the background unwritten (RasterOptions::leave_background): the
// pixels it lists are exactly those of coverage none, in image order as disjoint runs that do not
// touch (those that did are joined), and once write_background has run it is the image that
// writes every pixel, bit for bit; on one to three threads, with the loose band everywhere and on
// demand (completed everywhere), and for some pixels only (as complete_loose renders)
TEST(Raster, ABackgroundLeftUnwrittenIsItsPixelsOfCoverageNoneAndWrittenIsTheWholeImage) {
  Scene s = triangle_scene({-0.5, -0.7, 0}, {0.6, -0.4, 0}, {-0.1, 0.55, 0}, 96, 80);
  s.mesh.positions.insert(s.mesh.positions.end(), {{-0.9, 0.2, 0.1}, {0.2, 0.9, 0.1}, {0.8, 0.3, 0.1}});
  s.mesh.normals.insert(s.mesh.normals.end(), 3, dvec3(0.0, 0.6, 0.8));
  s.mesh.indices.insert(s.mesh.indices.end(), {3, 4, 5});
  s.clear_color = dvec4(0.125, -2.0, 3.5, 0.0);
  const auto bits = [](const Plane& a, const Plane& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  };
  std::vector<std::uint8_t> some(static_cast<std::size_t>(s.width * s.height), 0);
  for (std::size_t i = 0; i < some.size(); i += 3) some[i] = 1;
  for (const bool loose : {true, false})
    for (const bool only : {false, true})
      for (const int threads : {1, 2, 3}) {
        const std::string what = std::string(loose ? "loose" : "no loose") + (only ? ", some pixels" : "") + ", " +
                                 std::to_string(threads) + " threads";
        RasterOptions o;
        o.loose = loose;
        o.threads = threads;
        o.edge_margin_px = 0.3;  // partial pixels along every edge, some of them with no winner
        if (only) o.only = &some;
        const Expected whole = render(s, o);
        o.leave_background = true;
        Expected left = render(s, o);
        EXPECT_EQ(left.background, s.clear_color) << what;
        std::size_t listed = 0, end = 0;
        for (const auto& [from, to] : left.unwritten_background) {
          EXPECT_TRUE(from < to && to <= left.coverage.size()) << what;
          EXPECT_TRUE(listed == 0 || from > end) << what << ": runs out of order, overlapping or touching";
          for (std::size_t i = from; i < to && i < left.coverage.size(); ++i)
            EXPECT_EQ(left.coverage[i], Coverage::none) << what << ", pixel " << i;
          listed += to - from, end = to;
        }
        EXPECT_EQ(listed, left.count(Coverage::none)) << what;
        EXPECT_GT(listed, only ? 6000u : 4000u) << what;
        EXPECT_GT(left.count(Coverage::full), only ? 300u : 1000u) << what;
        EXPECT_GT(left.count(Coverage::partial), only ? 50u : 150u) << what;
        if (!loose && !only) {  // on demand: completed everywhere, the image with the loose band everywhere
          complete_loose(s, left, std::vector<std::uint8_t>(left.coverage.size(), 1));
          RasterOptions full = o;
          full.loose = true;
          full.leave_background = false;
          const Expected everywhere = render(s, full);
          write_background(left);
          EXPECT_TRUE(bits(left.loose_lo, everywhere.loose_lo) && bits(left.loose_hi, everywhere.loose_hi)) << what;
        } else {
          write_background(left);
        }
        EXPECT_TRUE(left.unwritten_background.empty()) << what;
        EXPECT_TRUE(bits(left.value, whole.value) && bits(left.lo, whole.lo) && bits(left.hi, whole.hi)) << what;
        if (loose) {
          EXPECT_TRUE(bits(left.loose_lo, whole.loose_lo) && bits(left.loose_hi, whole.loose_hi)) << what;
        }
        EXPECT_EQ(left.coverage, whole.coverage) << what;
        EXPECT_EQ(left.undefined, whole.undefined) << what;
      }
}

TEST(Raster, SharedEdgeOfTwoTrianglesIsFullOnAFlatQuad) {
  Scene s = triangle_scene({-1, -1, 0}, {1, -1, 0}, {1, 1, 0});
  s.mesh.positions.push_back({-1, 1, 0});
  s.mesh.normals.push_back({0, 0, 1});
  s.mesh.indices = {0, 1, 2, 0, 2, 3};
  const Expected ex = render(s);
  EXPECT_EQ(ex.count(Coverage::full), 256u);  // the diagonal is no edge of the surface
}

// More candidates at a pixel than are compared pairwise (a quad's two triangles each drawn a
// dozen times over, as a mesh of slivers sharing one edge does) decide the shared edge as one
// copy of each does: full where both sides of it are there, partial where one side is
TEST(Raster, ManyCopiesOfASharedEdgeDecideItsPixelsAsOneCopyOfEachDoes) {
  Scene s = triangle_scene({-1, -1, 0}, {1, -1, 0}, {1, 1, 0});
  s.mesh.positions.push_back({-1, 1, 0});
  s.mesh.normals.push_back({0, 0, 1});
  const auto drawn = [&](int below, int above) {
    s.mesh.indices.clear();
    for (int k = 0; k < below; ++k) s.mesh.indices.insert(s.mesh.indices.end(), {0, 1, 2});
    for (int k = 0; k < above; ++k) s.mesh.indices.insert(s.mesh.indices.end(), {0, 2, 3});
    return render(s);
  };
  const Expected one = drawn(1, 0);
  ASSERT_EQ(one.count(Coverage::partial), 16u);  // the diagonal
  for (const auto& [below, above] : {std::pair{12, 12}, std::pair{19, 1}, std::pair{1, 19}, std::pair{9, 9}}) {
    const Expected both = drawn(below, above);
    EXPECT_EQ(both.count(Coverage::full), 256u) << below << " + " << above;
  }
  for (const int copies : {17, 30}) {
    const Expected half = drawn(copies, 0);
    EXPECT_TRUE(half.coverage == one.coverage) << copies;
    EXPECT_TRUE(half.value == one.value && half.lo == one.lo && half.hi == one.hi) << copies;
  }
}

TEST(Raster, SilhouetteEdgeWithinTheMarginIsPartial) {
  // A vertical edge at x = 8.5 pixels runs through the centres of column 8
  const double x = 8.5 / 8.0 - 1.0;
  const Scene s = triangle_scene({x, -3, 0}, {3, -3, 0}, {x, 3, 0});
  const Expected ex = render(s);
  for (int y = 0; y < 16; ++y) {
    EXPECT_EQ(ex.coverage[ex.index(8, y)], Coverage::partial);
    EXPECT_EQ(ex.coverage[ex.index(7, y)], Coverage::none);
    EXPECT_EQ(ex.coverage[ex.index(9, y)], Coverage::full);
  }
}

TEST(Raster, PerspectiveCorrectInterpolation) {
  // A quad receding in depth with colour 0 at the near edge and 1 at the far edge: at the
  // screen-space midpoint the perspective-correct value is not 0.5.
  Scene s;
  s.width = s.height = 64;
  s.mesh.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, -10}, {-1, 1, -10}};
  s.mesh.normals.assign(4, dvec3(0, 0, 1));
  s.mesh.colors = {dvec4(0, 0, 0, 1), dvec4(0, 0, 0, 1), dvec4(1, 1, 1, 1), dvec4(1, 1, 1, 1)};
  s.mesh.indices = {0, 1, 2, 0, 2, 3};
  s.material.base_from_vertex = true;
  s.global_ambient = dvec3(1.0);  // I = base colour
  s.camera.projection = glm::perspective(glm::radians(60.0), 1.0, 0.5, 50.0);
  s.camera.view = glm::lookAt(dvec3(0, 0, 3), dvec3(0, 0, -3), dvec3(0, 1, 0));
  const Expected ex = render(s);
  // Check against the analytic value along the centre column: find the pixel row, compute the
  // world point seen there, and the colour = t where z = -10 t.
  const dmat4 mvp = s.camera.projection * s.camera.view;
  int checked = 0;
  for (int y = 0; y < 64; ++y) {
    const std::size_t i = ex.index(32, y);
    if (ex.coverage[i] != Coverage::full) continue;
    // Window y of the pixel centre -> NDC -> intersect the plane through the quad
    const double ndc_y = ((63 - y) + 0.5) / 32.0 - 1.0;
    // Points on the quad: (0, -1 + 2t, -10t); project and solve for t by bisection
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 80; ++k) {
      const double t = 0.5 * (lo + hi);
      const dvec4 c = mvp * dvec4(0.0, -1.0 + 2.0 * t, -10.0 * t, 1.0);
      (c.y / c.w < ndc_y ? lo : hi) = t;
    }
    EXPECT_NEAR(ex.value[4 * i], 0.5 * (lo + hi), 1e-9) << "row " << y;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(Raster, NearerSurfaceWinsTheDepthTest) {
  Scene s = triangle_scene({-1, -1, 0.5}, {1, -1, 0.5}, {0, 1, 0.5});
  s.mesh.positions.insert(s.mesh.positions.end(), {{-1, -1, -0.5}, {1, -1, -0.5}, {0, 1, -0.5}});
  s.mesh.normals.assign(6, dvec3(0, 0, 1));
  s.mesh.colors = {dvec4(1, 0, 0, 1), dvec4(1, 0, 0, 1), dvec4(1, 0, 0, 1),
                   dvec4(0, 1, 0, 1), dvec4(0, 1, 0, 1), dvec4(0, 1, 0, 1)};
  s.material.base_from_vertex = true;
  s.global_ambient = dvec3(1.0);
  s.lights.clear();
  s.mesh.indices = {0, 1, 2, 3, 4, 5};
  const Expected ex = render(s);
  const std::size_t i = ex.index(8, 10);
  ASSERT_EQ(ex.coverage[i], Coverage::full);
  EXPECT_EQ(ex.value[4 * i + 1], 1.0);  // the green one at z = -0.5 is nearer
  EXPECT_EQ(ex.value[4 * i + 0], 0.0);
}

TEST(Raster, ClippedByTheNearPlaneStillInterpolatesTheOriginalTriangle) {
  Scene s;
  s.width = s.height = 32;
  s.mesh = make_plane(1);
  s.model = glm::rotate(dmat4(1.0), glm::radians(-90.0), dvec3(1, 0, 0));  // the floor y = 0
  s.model = glm::scale(s.model, dvec3(50.0));
  s.material.kd = dvec3(1.0);
  Light l;
  l.direction = dvec3(0, 1, 0);
  l.diffuse = dvec3(0.75);
  s.lights = {l};
  s.camera.projection = glm::perspective(glm::radians(60.0), 1.0, 0.5, 200.0);
  s.camera.eye = dvec3(0, 1, 0);
  s.camera.view = glm::lookAt(s.camera.eye, dvec3(0, 0.5, -5), dvec3(0, 1, 0));
  const Expected ex = render(s);
  EXPECT_GT(ex.count(Coverage::full), 100u);
  for (std::size_t i = 0; i < ex.coverage.size(); ++i)
    if (ex.coverage[i] == Coverage::full) {
      ASSERT_NEAR(ex.value[4 * i], 0.75, 1e-12);
    }
}

TEST(Raster, BackFacesAreCulledOnlyWhenAsked) {
  Scene s = triangle_scene({-1, -1, 0}, {1, 1, 0}, {1, -1, 0});  // clockwise: back facing
  EXPECT_GT(render(s).count(Coverage::full), 0u);
  s.cull = CullMode::back;
  EXPECT_EQ(render(s).count(Coverage::full), 0u);
}

// Uniform doubles in [0, 1) from a seed (xorshift64)
struct Xorshift {
  std::uint64_t seed;
  double operator()() {
    seed ^= seed << 13, seed ^= seed >> 7, seed ^= seed << 17;
    return static_cast<double>(seed >> 11) * 0x1p-53;
  }
};
// Two images the same bit for bit: every plane, the coverage and the undefined flags
bool same_image(const Expected& a, const Expected& b) {
  for (const auto& [x, y] : {std::pair<const Plane*, const Plane*>{&a.value, &b.value}, {&a.lo, &b.lo}, {&a.hi, &b.hi},
                             {&a.loose_lo, &b.loose_lo}, {&a.loose_hi, &b.loose_hi}})
    if (x->size() != y->size() || std::memcmp(x->data(), y->data(), x->size() * sizeof(double)) != 0) return false;
  return a.coverage == b.coverage && a.undefined == b.undefined;
}

// The walk finds each row's run of pixels inside a triangle's edges from the run's ends, not by
// testing every pixel of its bounding box (RasterOptions::whole_boxes, kept for this test): the
// same pixels, so the same image, on triangles that try the ends: slivers, edges a few
// sub-pixels from horizontal or vertical, corners off the screen and clipped, tiny ones, shared
// edges, every margin from none to three pixels, both windings, culled, and snapped vertices
TEST(Raster, TheWalksRowRunsGiveTheImageOfEveryPixelOfTheBox) {
  Xorshift next{0x9e3779b97f4a7c15ULL};
  int tried = 0, covered = 0, partial = 0;
  for (int t = 0; t < 400; ++t) {
    const auto corner = [&] {
      // mostly on the screen, some beyond it (clipped, or past the guard band)
      const double reach = t % 5 == 0 ? 3.0 : 1.1;
      return dvec3((2.0 * next() - 1.0) * reach, (2.0 * next() - 1.0) * reach, 2.0 * next() - 1.0);
    };
    dvec3 a = corner(), b = corner(), c = corner();
    switch (t % 8) {
      case 1: c = a + (b - a) * next() + dvec3(1e-3 * next(), 0, 0); break;     // a sliver
      case 2: b.y = a.y + 1e-3 * (next() - 0.5); break;                           // nearly horizontal
      case 3: b.x = a.x + 1e-3 * (next() - 0.5); break;                           // nearly vertical
      case 4: b = a + dvec3(0.02, 0.01, 0) * next(), c = a + dvec3(-0.01, 0.02, 0) * next(); break;  // tiny
      case 5: b.y = a.y, c.x = a.x; break;                                        // axis-aligned edges
      default: break;
    }
    Scene s = triangle_scene(a, b, c, 40 + t % 7, 24 + t % 11);
    if (t % 3 == 0) {  // a second triangle sharing the edge bc
      s.mesh.positions.push_back(b + c - a);
      s.mesh.normals.push_back({0, 0, 1});
      s.mesh.indices = {0, 1, 2, 2, 1, 3};
    }
    s.cull = t % 7 == 0 ? CullMode::back : t % 7 == 1 ? CullMode::front : CullMode::none;
    RasterOptions o;
    o.edge_margin_px = std::array<double, 5>{0.0, 1.0 / 64.0, 1.0 / 64.0, 0.5, 3.0}[t % 5];
    if (t % 9 == 0) o.vertex_snap_px = 1.0 / 16.0;
    o.threads = 1 + t % 2;
    const Expected runs = render(s, o);
    o.whole_boxes = true;
    const Expected boxes = render(s, o);
    ASSERT_TRUE(same_image(runs, boxes)) << "triangle " << t << ": (" << a.x << "," << a.y << ") (" << b.x << "," << b.y << ") ("
                                   << c.x << "," << c.y << "), margin " << o.edge_margin_px;
    ++tried;
    covered += boxes.count(Coverage::full) > 0;
    partial += boxes.count(Coverage::partial) > 0;
  }
  EXPECT_EQ(tried, 400);
  EXPECT_GE(covered, 150);  // (the triangles did reach pixels, inside and at their edges)
  EXPECT_GE(partial, 200);
}

// The walk keeps no entry for a fragment behind a surface already sure to cover its pixel by more
// than the depth margin (RasterOptions::every_entry keeps them, for this test): the same image,
// on stacks of two to five triangles drawn in either order, at depths apart by nothing, by half
// the margin, by the margin itself and a hair either side of it, and by much more, some sharing
// edges or corners, with every edge margin and culling, on one and two threads
TEST(Raster, FragmentsLeftOutBehindSureSurfacesChangeNoPixel) {
  Xorshift next{0x2545f4914f6cdd1dULL};
  const RasterOptions defaults;
  // Window depth is half the normalised one: these are multiples of the margin in window depth
  const double m = 2.0 * defaults.depth_margin;
  const std::array<double, 7> gaps = {0.0, 0.5 * m, m, m * (1.0 - 1e-9), m * (1.0 + 1e-9), 3.0 * m, 0.2};
  std::size_t partial = 0, full = 0;
  for (int t = 0; t < 300; ++t) {
    const auto corner = [&] { return dvec3(2.2 * next() - 1.1, 2.2 * next() - 1.1, 0.0); };
    Scene s = triangle_scene(corner(), corner(), corner(), 24 + t % 9, 20 + t % 7);
    const int layers = 2 + t % 4;
    double z = 0.6 * next() - 0.3;
    for (int k = 0; k < layers; ++k) {
      dvec3 a = corner(), b = corner(), c = corner();
      if (k > 0 && t % 3 == 0) a = s.mesh.positions[0], b = s.mesh.positions[1];  // an edge shared with the first
      if (k > 0 && t % 5 == 1) a = s.mesh.positions[0], b = s.mesh.positions[1], c = s.mesh.positions[2];  // the same triangle
      const double gap = gaps[static_cast<std::size_t>(t + k) % gaps.size()];
      z += (t % 2 ? 1.0 : -1.0) * gap;  // nearer or farther in turn: drawn front to back or back to front
      for (dvec3* v : {&a, &b, &c}) v->z = z;
      if (k == 0) {
        s.mesh.positions = {a, b, c};
        continue;
      }
      const auto base = static_cast<std::uint32_t>(s.mesh.positions.size());
      for (const dvec3& v : {a, b, c}) s.mesh.positions.push_back(v), s.mesh.normals.push_back({0, 0, 1});
      s.mesh.indices.insert(s.mesh.indices.end(), {base, base + 1, base + 2});
    }
    s.cull = t % 7 == 0 ? CullMode::back : CullMode::none;
    RasterOptions o;
    o.edge_margin_px = std::array<double, 4>{0.0, 1.0 / 64.0, 0.5, 2.0}[t % 4];
    o.threads = 1 + t % 2;
    const Expected kept_out = render(s, o);
    o.every_entry = true;
    const Expected every = render(s, o);
    ASSERT_TRUE(same_image(kept_out, every)) << "stack " << t << " of " << layers;
    partial += every.count(Coverage::partial);
    full += every.count(Coverage::full);
  }
  // (the stacks did cover pixels, and depths within the margin made some partial)
  EXPECT_GT(full, 20000u);
  EXPECT_GT(partial, 5000u);
}

}  // namespace
}  // namespace shadecheck::ref
