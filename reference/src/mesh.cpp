#include "shadecheck/reference/mesh.h"

#include <cmath>
#include <numbers>

namespace shadecheck::ref {

Mesh make_cube() {
  Mesh m;
  m.name = "cube";
  // The vertex and normal tables of the WebGL Programming Guide's LightedCube.js.
  static const double kPos[24][3] = {
      {1, 1, 1},   {-1, 1, 1},  {-1, -1, 1}, {1, -1, 1},    // v0-v1-v2-v3 front
      {1, 1, 1},   {1, -1, 1},  {1, -1, -1}, {1, 1, -1},    // v0-v3-v4-v5 right
      {1, 1, 1},   {1, 1, -1},  {-1, 1, -1}, {-1, 1, 1},    // v0-v5-v6-v1 up
      {-1, 1, 1},  {-1, 1, -1}, {-1, -1, -1}, {-1, -1, 1},  // v1-v6-v7-v2 left
      {-1, -1, -1}, {1, -1, -1}, {1, -1, 1},  {-1, -1, 1},  // v7-v4-v3-v2 down
      {1, -1, -1}, {-1, -1, -1}, {-1, 1, -1}, {1, 1, -1},   // v4-v7-v6-v5 back
  };
  static const double kFaceNormal[6][3] = {{0, 0, 1},  {1, 0, 0},  {0, 1, 0},
                                           {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  for (int i = 0; i < 24; ++i) {
    m.positions.emplace_back(kPos[i][0], kPos[i][1], kPos[i][2]);
    const double* n = kFaceNormal[i / 4];
    m.normals.emplace_back(n[0], n[1], n[2]);
  }
  for (std::uint32_t f = 0; f < 6; ++f) {
    const std::uint32_t b = 4 * f;
    m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  }
  return m;
}

Mesh make_sphere(int stacks, int slices) {
  Mesh m;
  m.name = "sphere";
  const double pi = std::numbers::pi;
  for (int i = 0; i <= stacks; ++i) {
    const double theta = pi * i / stacks;  // from +y down
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2.0 * pi * j / slices;
      const dvec3 p(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
      m.positions.push_back(p);
      m.normals.push_back(p);
    }
  }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(i * (slices + 1) + j); };
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      // Counter-clockwise seen from outside
      if (i != 0) m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i, j + 1)});
      if (i != stacks - 1)
        m.indices.insert(m.indices.end(), {at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
    }
  }
  return m;
}

Mesh make_plane(int divisions) {
  Mesh m;
  m.name = "plane";
  const int n = divisions;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      m.positions.emplace_back(-1.0 + 2.0 * j / n, -1.0 + 2.0 * i / n, 0.0);
      m.normals.emplace_back(0.0, 0.0, 1.0);
    }
  }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      m.indices.insert(m.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  }
  return m;
}

Mesh make_torus(double major, double minor, int rings, int sides) {
  Mesh m;
  m.name = "torus";
  const double two_pi = 2.0 * 3.14159265358979323846;
  for (int i = 0; i <= rings; ++i) {
    const double u = two_pi * i / rings;
    const dvec3 centre_dir(std::cos(u), std::sin(u), 0.0);
    for (int j = 0; j <= sides; ++j) {
      const double v = two_pi * j / sides;
      const dvec3 n = centre_dir * std::cos(v) + dvec3(0.0, 0.0, std::sin(v));
      m.positions.push_back(centre_dir * major + n * minor);
      m.normals.push_back(n);
    }
  }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(i * (sides + 1) + j); };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < sides; ++j) {
      // Counter-clockwise seen from outside
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return m;
}

void set_uniform_color(Mesh& mesh, const dvec4& color) {
  mesh.colors.assign(mesh.positions.size(), color);
}

}  // namespace shadecheck::ref
