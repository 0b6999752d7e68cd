// Grid walls as triangle meshes (geometry/surface_from_grid.hpp).
#include "geometry/surface_from_grid.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace dtraj {

TriangleMesh Plot3dWall(const StructuredBlock& b, char axis, int index, std::string name) {
  const char a_lower = static_cast<char>(std::tolower(static_cast<unsigned char>(axis)));
  if (a_lower != 'i' && a_lower != 'j' && a_lower != 'k') {
    throw std::invalid_argument(std::string("Plot3dWall: axis '") + axis + "' is not 'i', 'j' or 'k'");
  }
  if (b.planar) throw std::invalid_argument("Plot3dWall: the block is planar (2D): its walls are lines, not surfaces");
  if (b.p_W.size() != b.num_nodes()) throw std::invalid_argument("Plot3dWall: the block's node count does not match ni nj nk");
  const int a = a_lower - 'i';  // 0, 1, 2
  const int u = (a + 1) % 3, v = (a + 2) % 3;  // (u, v, a) cyclic: du x dv points toward increasing a in a right-handed block
  const std::array<int, 3> n{b.ni, b.nj, b.nk};
  if (index < 0 || index >= n[static_cast<std::size_t>(a)]) {
    throw std::invalid_argument("Plot3dWall: " + std::string(1, a_lower) + " = " + std::to_string(index) + " is outside 0 .. " +
                                std::to_string(n[static_cast<std::size_t>(a)] - 1));
  }
  const int n1 = n[static_cast<std::size_t>(u)], n2 = n[static_cast<std::size_t>(v)], na = n[static_cast<std::size_t>(a)];
  if (n1 < 2 || n2 < 2) throw std::invalid_argument("Plot3dWall: the plane has no quads (fewer than 2 nodes along an edge)");

  const auto node = [&](int iu, int iv, int ia) -> const Vec3d& {
    std::array<int, 3> ijk{};
    ijk[static_cast<std::size_t>(u)] = iu, ijk[static_cast<std::size_t>(v)] = iv, ijk[static_cast<std::size_t>(a)] = ia;
    return b.p_W[b.Index(ijk[0], ijk[1], ijk[2])];
  };
  const auto id = [n1](int iu, int iv) { return static_cast<std::int32_t>(iu + n1 * iv); };

  TriangleMesh mesh;
  mesh.name = std::move(name);
  mesh.vertices.reserve(static_cast<std::size_t>(n1) * static_cast<std::size_t>(n2));
  for (int iv = 0; iv < n2; ++iv)
    for (int iu = 0; iu < n1; ++iu) mesh.vertices.push_back(node(iu, iv, index));

  // Which way du x dv points: its flux toward the neighbouring plane, signed
  // so that > 0 means toward increasing index.
  double toward_increasing = 0;
  if (na > 1) {
    const int other = index + 1 < na ? index + 1 : index - 1;
    const double s = other > index ? 1.0 : -1.0;
    for (int iv = 0; iv + 1 < n2; ++iv)
      for (int iu = 0; iu + 1 < n1; ++iu) {
        const Vec3d A = Cross(node(iu + 1, iv + 1, index) - node(iu, iv, index), node(iu, iv + 1, index) - node(iu + 1, iv, index));
        const Vec3d d = (node(iu, iv, other) + node(iu + 1, iv + 1, other)) - (node(iu, iv, index) + node(iu + 1, iv + 1, index));
        toward_increasing += s * Dot(A, d);
      }
  }
  const bool want_increasing = !(index == 0 && na > 1);
  const bool flip = (toward_increasing < 0 && want_increasing) || (toward_increasing > 0 && !want_increasing);

  mesh.triangles.reserve(2 * static_cast<std::size_t>(n1 - 1) * static_cast<std::size_t>(n2 - 1));
  for (int iv = 0; iv + 1 < n2; ++iv)
    for (int iu = 0; iu + 1 < n1; ++iu) {
      const std::int32_t p00 = id(iu, iv), p10 = id(iu + 1, iv), p11 = id(iu + 1, iv + 1), p01 = id(iu, iv + 1);
      if (flip) {
        mesh.triangles.push_back({p00, p11, p10});
        mesh.triangles.push_back({p00, p01, p11});
      } else {
        mesh.triangles.push_back({p00, p10, p11});
        mesh.triangles.push_back({p00, p11, p01});
      }
    }
  return mesh;
}

namespace {

// cos of the angle between the normals of (a, b, c) and (a, c, d); -2 when one is degenerate.
double NormalAgreement(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d) {
  const Vec3d n1 = Cross(b - a, c - a), n2 = Cross(c - a, d - a);
  const double l1 = Norm(n1), l2 = Norm(n2);
  if (!(l1 > 0) || !(l2 > 0)) return -2;
  return Dot(n1, n2) / (l1 * l2);
}

}  // namespace

TriangleMesh PolyMeshBoundary(const PolyMesh& m, std::int32_t tag, std::string name, QuadSplit quads) {
  if (tag <= 0) throw std::invalid_argument("PolyMeshBoundary: boundary tag " + std::to_string(tag) + " is not positive");
  const std::size_t nn = m.num_nodes();
  std::vector<std::size_t> faces;
  std::vector<std::int32_t> new_id(nn, -1);
  std::size_t num_fans = 0;
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    if (m.face_cr[f] != -tag) continue;
    const std::int64_t b = m.face_offsets[f], e = m.face_offsets[f + 1];
    if (e - b < 3) throw std::invalid_argument("PolyMeshBoundary: face " + std::to_string(f) + " has fewer than 3 nodes");
    for (std::int64_t k = b; k < e; ++k) {
      const std::int32_t p = m.face_nodes[static_cast<std::size_t>(k)];
      if (p < 0 || static_cast<std::size_t>(p) >= nn) {
        throw std::invalid_argument("PolyMeshBoundary: face " + std::to_string(f) + " names node " + std::to_string(p) +
                                    " of " + std::to_string(nn));
      }
      new_id[static_cast<std::size_t>(p)] = 0;
    }
    if (e - b > 4 || (e - b == 4 && quads == QuadSplit::kCentroidFan)) ++num_fans;
    faces.push_back(f);
  }
  if (faces.empty()) throw std::invalid_argument("PolyMeshBoundary: no boundary faces with tag " + std::to_string(tag));

  TriangleMesh mesh;
  mesh.name = std::move(name);
  for (std::size_t p = 0; p < nn; ++p) {
    if (new_id[p] < 0) continue;
    new_id[p] = static_cast<std::int32_t>(mesh.vertices.size());
    mesh.vertices.push_back(m.p_W[p]);
  }
  mesh.vertices.reserve(mesh.vertices.size() + num_fans);
  std::vector<std::int32_t> ids;
  for (const std::size_t f : faces) {
    const std::int64_t b = m.face_offsets[f], e = m.face_offsets[f + 1];
    ids.clear();
    for (std::int64_t k = b; k < e; ++k) ids.push_back(new_id[static_cast<std::size_t>(m.face_nodes[static_cast<std::size_t>(k)])]);
    const auto P = [&](std::size_t i) -> const Vec3d& { return mesh.vertices[static_cast<std::size_t>(ids[i])]; };
    if (ids.size() == 3) {
      mesh.triangles.push_back({ids[0], ids[1], ids[2]});
    } else if (ids.size() == 4 && quads == QuadSplit::kDiagonal) {
      // the diagonal whose triangles fold least (the right one for a non-convex quad)
      if (NormalAgreement(P(1), P(2), P(3), P(0)) > NormalAgreement(P(0), P(1), P(2), P(3))) {
        mesh.triangles.push_back({ids[1], ids[2], ids[3]});
        mesh.triangles.push_back({ids[1], ids[3], ids[0]});
      } else {
        mesh.triangles.push_back({ids[0], ids[1], ids[2]});
        mesh.triangles.push_back({ids[0], ids[2], ids[3]});
      }
    } else {
      // fan about the node centroid, as FaceAreaVector does
      Vec3d c{0, 0, 0};
      for (std::size_t i = 0; i < ids.size(); ++i) c = c + P(i);
      c = c * (1.0 / static_cast<double>(ids.size()));
      const auto ci = static_cast<std::int32_t>(mesh.vertices.size());
      mesh.vertices.push_back(c);
      for (std::size_t i = 0; i < ids.size(); ++i) mesh.triangles.push_back({ci, ids[i], ids[(i + 1) % ids.size()]});
    }
  }
  return mesh;
}

}  // namespace dtraj
