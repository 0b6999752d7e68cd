// What a mesh the readers accept promises (io/mesh_reader.hpp): triangles,
// vertex ids in range, finite coordinates. A broken promise is a finding.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "geometry/triangle_mesh.hpp"

namespace dtraj::fuzz {

inline void CheckMesh(const TriangleMesh& m) {
  auto fail = [](const char* what) {
    std::fprintf(stderr, "dtraj fuzz: accepted mesh %s\n", what);
    std::abort();
  };
  if (m.triangles.empty()) fail("has no triangles");
  for (const Vec3d& v : m.vertices) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) fail("has a non-finite vertex");
  }
  for (const auto& t : m.triangles) {
    for (std::int32_t id : t) {
      if (id < 0 || static_cast<std::size_t>(id) >= m.vertices.size()) fail("has a vertex id out of range");
    }
  }
}

}  // namespace dtraj::fuzz
