// Small facility meshes for the surface tests: squares and closed boxes.
#pragma once

#include "geometry/triangle_mesh.hpp"

namespace dtraj::test {

// A square [x0-h, x0+h] x [y0-h, y0+h] at height z, two triangles, normal up.
inline TriangleMesh Square(double x0, double y0, double z, double h, const char* name = "deck") {
  TriangleMesh m;
  m.name = name;
  m.vertices = {{x0 - h, y0 - h, z}, {x0 + h, y0 - h, z}, {x0 + h, y0 + h, z}, {x0 - h, y0 + h, z}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// A closed box [lo, hi], 12 triangles, outward normals.
inline TriangleMesh Box(Vec3d lo, Vec3d hi, const char* name) {
  TriangleMesh m;
  m.name = name;
  for (int k = 0; k < 8; ++k) m.vertices.push_back({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z});
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

}  // namespace dtraj::test
