// Meshes the cases are built from. Each sets positions, normals and indices; colours are set
// by the caller (a single base colour, or per vertex).
#pragma once

#include "shadecheck/reference/scene.h"

namespace shadecheck::ref {

// The seed's Lighted Cube: 24 vertices, the slide's per-face normals, 12 triangles, edge 2.
Mesh make_cube();
// A UV sphere of radius 1: `stacks` rings from pole to pole, `slices` around; smooth normals.
Mesh make_sphere(int stacks, int slices);
// A square in the z = 0 plane, side 2, normal +z, split into `divisions`^2 quads.
Mesh make_plane(int divisions);

// A torus around the z axis: tube of radius `minor` at distance `major`; `rings` around the axis,
// `sides` around the tube; smooth normals.
Mesh make_torus(double major, double minor, int rings, int sides);

void set_uniform_color(Mesh& mesh, const dvec4& color);

}  // namespace shadecheck::ref
