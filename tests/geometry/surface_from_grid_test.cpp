// Grid walls as triangle meshes (geometry/surface_from_grid.hpp): a Plot3D
// index plane of an affine block has 2 (n1-1)(n2-1) triangles of the exact
// area, faces out of the block at both end planes in either handedness, and
// the six end planes enclose the block's volume; the boundary of the mixed
// test mesh (tests/support/grids.hpp) is a closed, outward surface whose
// enclosed volume is the mesh volume of ComputeCellMetrics; the quickTest
// cylinder wall (tag 5 of its .vog) keeps every vertex on r = 0.5.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "geometry/surface_from_grid.hpp"
#include "io/loci_reader.hpp"
#include "support/grids.hpp"

namespace dtraj::test {
namespace {

// sums of a few hundred products of O(1) numbers
constexpr double kRoundoff = 1e-12;

const Vec3d& V(const TriangleMesh& m, std::int32_t id) { return m.vertices[static_cast<std::size_t>(id)]; }

// Right-hand area vector of triangle t.
Vec3d AreaVector(const TriangleMesh& m, const std::array<std::int32_t, 3>& t) {
  return Cross(V(m, t[1]) - V(m, t[0]), V(m, t[2]) - V(m, t[0])) * 0.5;
}
Vec3d Centroid(const TriangleMesh& m, const std::array<std::int32_t, 3>& t) {
  return (V(m, t[0]) + V(m, t[1]) + V(m, t[2])) * (1.0 / 3.0);
}

double Area(const TriangleMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles) a += Norm(AreaVector(m, t));
  return a;
}

// Divergence theorem: positive for a closed surface with outward normals.
double Volume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) v += Dot(V(m, t[0]), Cross(V(m, t[1]), V(m, t[2]))) / 6.0;
  return v;
}

// Closed and consistently oriented: every directed edge once, its reverse once.
bool ClosedOriented(const TriangleMesh& m) {
  std::map<std::pair<std::int32_t, std::int32_t>, int> edges;
  for (const auto& t : m.triangles) {
    for (int e = 0; e < 3; ++e) ++edges[{t[static_cast<std::size_t>(e)], t[static_cast<std::size_t>((e + 1) % 3)]}];
  }
  for (const auto& [edge, count] : edges) {
    const auto rev = edges.find({edge.second, edge.first});
    if (count != 1 || rev == edges.end() || rev->second != 1) return false;
  }
  return true;
}

// An affine block: node (i, j, k) at o + i e1 + j e2 + k e3.
StructuredBlock AffineBlock(int ni, int nj, int nk, const Vec3d& e1, const Vec3d& e2, const Vec3d& e3) {
  StructuredBlock b;
  b.ni = ni, b.nj = nj, b.nk = nk;
  const Vec3d o{1.0, -2.0, 0.5};
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) b.p_W.push_back(o + e1 * static_cast<double>(i) + e2 * static_cast<double>(j) + e3 * static_cast<double>(k));
  return b;
}

}  // namespace

TEST_CASE("surface: Plot3dWall of an affine block: counts, exact area, faces out of the block") {
  const Vec3d e1{0.5, 0, 0}, e2{0.1, 0.25, 0}, e3{0.05, -0.02, 0.2};
  const int ni = 4, nj = 3, nk = 5;
  for (const double hand : {1.0, -1.0}) {  // -1: a left-handed block
    CAPTURE(hand);
    const Vec3d f3 = e3 * hand;
    const StructuredBlock b = AffineBlock(ni, nj, nk, e1, e2, f3);
    struct Plane {
      char axis;
      int n, n1, n2;
      Vec3d along, d1, d2;
    };
    const Plane planes[3] = {{'i', ni, nj, nk, e1, e2, f3}, {'j', nj, nk, ni, e2, f3, e1}, {'k', nk, ni, nj, f3, e1, e2}};
    double closed_volume = 0;
    for (const Plane& p : planes) {
      for (int index = 0; index < p.n; ++index) {
        CAPTURE(p.axis);
        CAPTURE(index);
        const TriangleMesh m = Plot3dWall(b, p.axis, index, "wall");
        CHECK(m.name == "wall");
        CHECK(m.vertices.size() == static_cast<std::size_t>(p.n1 * p.n2));
        CHECK(m.triangles.size() == static_cast<std::size_t>(2 * (p.n1 - 1) * (p.n2 - 1)));
        const double area = (p.n1 - 1) * (p.n2 - 1) * Norm(Cross(p.d1, p.d2));
        CHECK(std::abs(Area(m) - area) < kRoundoff);
        // toward decreasing index at 0, else toward increasing index
        const double want = index == 0 ? -1.0 : 1.0;
        for (const auto& t : m.triangles) CHECK(want * Dot(AreaVector(m, t), p.along) > 0);
        if (index == 0 || index == p.n - 1) closed_volume += Volume(m);
      }
    }
    const double volume = (ni - 1) * (nj - 1) * (nk - 1) * std::abs(Dot(Cross(e1, e2), f3));
    CHECK(std::abs(closed_volume - volume) < kRoundoff);
  }
}

TEST_CASE("surface: Plot3dWall of a distorted block: the six end planes enclose a positive volume; upper-case axes") {
  const StructuredBlock b = DistortedBlock(5, 4, 3, 0.25);
  double v = 0;
  for (const char axis : {'I', 'J', 'K'}) {
    const int n = axis == 'I' ? b.ni : axis == 'J' ? b.nj : b.nk;
    v += Volume(Plot3dWall(b, axis, 0, "lo")) + Volume(Plot3dWall(b, axis, n - 1, "hi"));
  }
  // the undistorted volume 1 x 0.75 x 0.5, to within the distortion
  CHECK(v == doctest::Approx(0.375).epsilon(0.1));
}

TEST_CASE("surface: Plot3dWall refuses a bad axis or index, a planar block and a plane without quads") {
  const StructuredBlock b = DistortedBlock(3, 3, 3, 0.5);
  CHECK_THROWS_AS(Plot3dWall(b, 'x', 0, "w"), std::invalid_argument);
  CHECK_THROWS_AS(Plot3dWall(b, 'k', -1, "w"), std::invalid_argument);
  CHECK_THROWS_AS(Plot3dWall(b, 'k', 3, "w"), std::invalid_argument);
  StructuredBlock flat = DistortedBlock(3, 3, 1, 0.5);
  CHECK_NOTHROW(Plot3dWall(flat, 'k', 0, "surface grid"));  // a 3D block one node thick: the block itself
  CHECK_THROWS_AS(Plot3dWall(flat, 'i', 0, "w"), std::invalid_argument);  // 3 x 1 nodes
  flat.planar = true;
  CHECK_THROWS_AS(Plot3dWall(flat, 'k', 0, "w"), std::invalid_argument);
}

TEST_CASE("surface: PolyMeshBoundary of the mixed mesh is closed, outward, and encloses the mesh volume") {
  for (const bool tets : {false, true}) {
    CAPTURE(tets);
    const PolyMesh pm = MixedMesh(2, 0.5, tets);
    double mesh_volume = 0, boundary_area = 0;
    for (double v : ComputeCellMetrics(pm).volume_m3) mesh_volume += v;
    std::size_t faces = 0, tri = 0, quad = 0;
    // the two diagonal splits of a warped quad differ by the volume of the
    // tetrahedron of its four nodes; their sum bounds the split's volume error
    double warp_volume = 0;
    for (std::size_t f = 0; f < pm.num_faces(); ++f) {
      if (pm.face_cr[f] != -1) continue;
      ++faces;
      boundary_area += Norm(FaceAreaVector(pm, f));
      const auto b = pm.face_offsets[f];
      const auto n = pm.face_offsets[f + 1] - b;
      (n == 3 ? tri : quad) += 1;
      if (n == 4) {
        const auto P = [&](int i) { return pm.p_W[static_cast<std::size_t>(pm.face_nodes[static_cast<std::size_t>(b + i)])]; };
        warp_volume += std::abs(Dot(P(1) - P(0), Cross(P(2) - P(0), P(3) - P(0)))) / 6.0;
      }
    }
    REQUIRE(faces > 0);
    CHECK((tets ? quad == 0 : quad > 0));

    // the faces of ComputeCellMetrics: the same volume and area to roundoff
    const TriangleMesh fan = PolyMeshBoundary(pm, 1, "box", QuadSplit::kCentroidFan);
    CHECK(fan.name == "box");
    CHECK(fan.triangles.size() == tri + 4 * quad);
    CHECK(fan.vertices.size() == 26 + quad);  // 3^3 lattice nodes less the centre, plus the centroids
    CHECK(ClosedOriented(fan));
    CHECK(std::abs(Volume(fan) - mesh_volume) < kRoundoff);
    // |sum of a face's triangle area vectors| = |FaceAreaVector|; their magnitudes add up to more on a warped quad
    if (tets) {
      CHECK(std::abs(Area(fan) - boundary_area) < kRoundoff);
    } else {
      CHECK(Area(fan) > boundary_area);
      CHECK(Area(fan) == doctest::Approx(boundary_area).epsilon(1e-2));
    }

    // split quads: only grid nodes, the volume to within the quads' warp
    const TriangleMesh diag = PolyMeshBoundary(pm, 1, "box");
    CHECK(diag.triangles.size() == tri + 2 * quad);
    CHECK(diag.vertices.size() == 26);
    CHECK(ClosedOriented(diag));
    CHECK((tets ? warp_volume == 0 : warp_volume > 0));
    CHECK(std::abs(Volume(diag) - mesh_volume) <= warp_volume + kRoundoff);
    for (const TriangleMesh* m : {&fan, &diag}) {
      Vec3d centre{0, 0, 0};
      for (const Vec3d& p : m->vertices) centre = centre + p;
      centre = centre * (1.0 / static_cast<double>(m->vertices.size()));
      for (const auto& t : m->triangles) CHECK(Dot(AreaVector(*m, t), Centroid(*m, t) - centre) > 0);
    }
  }
}

TEST_CASE("surface: PolyMeshBoundary refuses a tag <= 0 or one without faces") {
  const PolyMesh pm = MixedMesh(1, 1.0);
  CHECK_THROWS_AS(PolyMeshBoundary(pm, 0, "w"), std::invalid_argument);
  CHECK_THROWS_AS(PolyMeshBoundary(pm, 2, "w"), std::invalid_argument);
}

TEST_CASE("surface: PolyMeshBoundary of the quickTest cylinder wall (tag 5) stays on r = 0.5, facing the axis") {
  const VogGrid g = ReadVog(std::string(DTRAJ_TEST_DATA_DIR) + "/loci/quickTest_FVM_tests_cylinder.vog");
  std::int64_t faces = -1;
  for (const VogBoundary& b : g.boundaries) {
    if (b.tag == 5) faces = b.num_faces;
  }
  REQUIRE(faces == 80);
  const TriangleMesh m = PolyMeshBoundary(g.mesh, 5, "cylinder");
  CHECK(m.triangles.size() == 2 * 80);  // 80 quads
  CHECK(m.vertices.size() <= 4 * 80);
  for (const Vec3d& p : m.vertices) CHECK(std::abs(std::hypot(p.x, p.y) - 0.5) < 1e-6);
  // out of the domain = into the cylinder
  for (const auto& t : m.triangles) {
    const Vec3d c = Centroid(m, t);
    CHECK(Dot(AreaVector(m, t), Vec3d{c.x, c.y, 0}) < 0);
  }
  const TriangleMesh fan = PolyMeshBoundary(g.mesh, 5, "cylinder", QuadSplit::kCentroidFan);
  CHECK(fan.triangles.size() == 4 * 80);
  CHECK(fan.vertices.size() == m.vertices.size() + 80);
}

}  // namespace dtraj::test
