// Cells by nodes (SIDS order) and polyhedra by signed faces as a face mesh.
#include "geometry/cell_faces.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/errors.hpp"
#include "support/mixed_cells.hpp"

namespace dtraj {
namespace {

// The message BuildCellFaces throws for `in` ("" and a failed check when none).
std::string BuildError(CellFaceInput in) {
  try {
    BuildCellFaces(std::move(in));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  FAIL_CHECK("expected std::invalid_argument");
  return "";
}

Vec3d CellCentroid(const PolyMesh& m, std::int32_t c) {
  Vec3d s{0, 0, 0};
  int n = 0;
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    if (m.face_cl[f] != c && m.face_cr[f] != c) continue;
    for (std::int64_t k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k, ++n)
      s = s + m.p_W[static_cast<std::size_t>(m.face_nodes[static_cast<std::size_t>(k)])];
  }
  return s * (1.0 / n);
}

// Every face's normal points out of face_cl (for these convex cells: away from
// its centroid); every cell closed with the expected volume.
void CheckMesh(const PolyMesh& m, const std::vector<double>& volumes) {
  REQUIRE(m.num_cells == static_cast<std::int32_t>(volumes.size()));
  const CellMetrics cm = ComputeCellMetrics(m);
  for (std::size_t c = 0; c < volumes.size(); ++c) {
    CHECK(cm.volume_m3[c] == doctest::Approx(volumes[c]).epsilon(1e-14));
    CHECK(cm.closure[c] < 1e-14);
  }
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    Vec3d mid;
    const Vec3d A = FaceAreaVector(m, f, &mid);
    CHECK(Dot(A, mid - CellCentroid(m, m.face_cl[f])) > 0);
  }
}

std::size_t Interior(const PolyMesh& m) {
  std::size_t n = 0;
  for (const std::int32_t cr : m.face_cr) n += cr >= 0;
  return n;
}

CellFaceInput OneCell(CellShape shape, std::vector<Vec3d> p) {
  CellFaceInput in;
  std::vector<std::int64_t> e;
  for (std::size_t k = 0; k < p.size(); ++k) e.push_back(static_cast<std::int64_t>(k));
  in.p_W = std::move(p);
  in.AddCell(shape, e, 7);
  return in;
}

TEST_CASE("cell_faces: one cell of each shape is closed, outward, of its volume") {
  struct Case {
    CellShape shape;
    std::vector<Vec3d> p;
    double volume;
    std::size_t faces;
  };
  const std::vector<Case> cases = {
      {CellShape::kTetra, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, 1.0 / 6, 4},
      {CellShape::kPyramid, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}}, 1.0 / 3, 5},
      {CellShape::kPrism, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}}, 0.5, 5},
      {CellShape::kHexa,
       {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
       1.0,
       6},
  };
  for (const Case& c : cases) {
    CAPTURE(CellShapeName(c.shape));
    const CellFaceMesh out = BuildCellFaces(OneCell(c.shape, c.p));
    CHECK(out.mesh.num_faces() == c.faces);
    CheckMesh(out.mesh, {c.volume});
    // no patches: every face carries the one extra tag
    CHECK(out.untagged_tag == 1);
    CHECK(out.untagged_faces == static_cast<std::int64_t>(c.faces));
    for (const std::int32_t cr : out.mesh.face_cr) CHECK(cr == -1);
  }
}

TEST_CASE("cell_faces: two hexahedra share one face, owned by the first") {
  CellFaceInput in;
  for (int i = 0; i < 3; ++i)
    for (const auto& yz : {Vec3d{0, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 1, 1}, Vec3d{0, 0, 1}})
      in.p_W.push_back({static_cast<double>(i), yz.y, yz.z});
  // plane x = i has corners 4i..4i+3 at (y, z) = (0,0) (1,0) (1,1) (0,1)
  in.AddCell(CellShape::kHexa, std::vector<std::int64_t>{0, 4, 5, 1, 3, 7, 6, 2}, 1);
  in.AddCell(CellShape::kHexa, std::vector<std::int64_t>{4, 8, 9, 5, 7, 11, 10, 6}, 2);
  const CellFaceMesh out = BuildCellFaces(std::move(in));
  CHECK(out.mesh.num_faces() == 11);
  REQUIRE(Interior(out.mesh) == 1);
  CheckMesh(out.mesh, {1.0, 1.0});
  for (std::size_t f = 0; f < out.mesh.num_faces(); ++f) {
    if (out.mesh.face_cr[f] < 0) continue;
    CHECK(out.mesh.face_cl[f] == 0);
    CHECK(out.mesh.face_cr[f] == 1);
    CHECK(FaceAreaVector(out.mesh, f).x == doctest::Approx(1.0));
  }
}

TEST_CASE("cell_faces: the mixed mesh, with patches by faces and by vertices") {
  CellFaceInput in = test::MixedInput();
  in.patch_names = {"floor", "tet", "roof"};
  in.patch_faces.Add(test::ZeroBased(test::MixedFloor()), 5);
  in.patch_face_tag.push_back(1);
  std::int64_t id = 6;
  for (const auto& f : test::MixedTetFaces()) {
    in.patch_faces.Add(test::ZeroBased(f), id++);
    in.patch_face_tag.push_back(2);
  }
  in.vertex_patches.push_back({3, test::ZeroBased(test::MixedRoofNodes())});
  const CellFaceMesh out = BuildCellFaces(std::move(in));
  CHECK(out.mesh.num_faces() == 17);
  CHECK(Interior(out.mesh) == 3);
  CheckMesh(out.mesh, {1.0, 1.0 / 6, 0.25, 1.0 / 12});
  CHECK(out.patch_faces == std::vector<std::int64_t>{1, 3, 4});
  CHECK(out.untagged_tag == 4);
  CHECK(out.untagged_faces == 14 - 8);
  std::vector<std::int64_t> per_tag(5, 0);
  for (const std::int32_t cr : out.mesh.face_cr)
    if (cr < 0) ++per_tag[static_cast<std::size_t>(-cr)];
  CHECK(per_tag == std::vector<std::int64_t>{0, 1, 3, 4, 6});
}

TEST_CASE("cell_faces: polyhedra by signed polygons") {
  const CellFaceMesh out = BuildCellFaces(test::TwoCubeInput());
  CHECK(out.mesh.num_faces() == 12);  // polygon 13 bounds no cell
  CHECK(Interior(out.mesh) == 2);
  CheckMesh(out.mesh, {1.0, 1.0});
}

TEST_CASE("cell_faces: collapsed edges of a degenerate hexahedron are dropped") {
  // a prism written as a hexahedron with its last face's two nodes repeated
  CellFaceInput in;
  in.p_W = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  in.AddCell(CellShape::kHexa, std::vector<std::int64_t>{0, 1, 2, 2, 3, 4, 5, 5}, 1);
  const CellFaceMesh out = BuildCellFaces(std::move(in));
  CHECK(out.mesh.num_faces() == 5);
  CheckMesh(out.mesh, {0.5});
}

TEST_CASE("cell_faces: errors name the element") {
  using test::Has;
  SUBCASE("node out of range") {
    CellFaceInput in = test::MixedInput();
    in.cell_entries[3] = 12;
    const std::string e = BuildError(std::move(in));
    CHECK(Has(e, "element 1 (hexahedron): node 13 is out of range (1..12)"));
  }
  SUBCASE("inverted cell") {
    CellFaceInput in = OneCell(CellShape::kTetra, {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}});
    const std::string e = BuildError(std::move(in));
    CHECK(Has(e, "element 7 (tetrahedron) has volume -0.166667, expected > 0"));
  }
  SUBCASE("a cell pointing a shared face the same way as its neighbour") {
    CellFaceInput in = test::TwoCubeInput();
    in.cell_entries[7] = 6;  // cube B lists the shared triangle as pointing out of itself
    CHECK(Has(BuildError(std::move(in)), "element 14 (polyhedron) and element 15 (polyhedron) share the face with "
                                         "nodes 5 6 7 but both have it pointing out of themselves"));
  }
  SUBCASE("a face of three cells") {
    CellFaceInput in = test::TwoCubeInput();
    in.AddCell(CellShape::kPolyhedron, std::vector<std::int64_t>{-6, -7, 8, 9, 10, 11, 12}, 16);
    CHECK(Has(BuildError(std::move(in)), "bounds 3 cells"));
  }
  SUBCASE("a shared face with its nodes in another cycle") {
    CellFaceInput in;
    in.p_W = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}, {0.5, 0.5, -1}};
    in.AddCell(CellShape::kPyramid, std::vector<std::int64_t>{0, 1, 2, 3, 4}, 1);
    in.AddCell(CellShape::kPyramid, std::vector<std::int64_t>{0, 2, 1, 3, 5}, 2);  // a bow-tie base
    CHECK(Has(BuildError(std::move(in)), "list its nodes in different cycles"));
  }
  SUBCASE("a polyhedron that is not closed") {
    CellFaceInput in = test::TwoCubeInput();
    in.cell_entries.erase(in.cell_entries.begin() + 1);  // cube A without its floor
    in.cell_offsets = {0, 6, 13};
    CHECK(Has(BuildError(std::move(in)), "element 14 (polyhedron) is not closed"));
  }
  SUBCASE("a polyhedron's face out of range") {
    CellFaceInput in = test::TwoCubeInput();
    in.cell_entries[0] = -14;
    CHECK(Has(BuildError(std::move(in)), "element 14 (polyhedron): face -14 is not one of the 13 polygons"));
  }
  SUBCASE("a patch face that is an interior face") {
    CellFaceInput in = test::TwoCubeInput();
    in.patch_names = {"wall"};
    in.patch_faces.Add(std::vector<std::int32_t>{4, 5, 6}, 99);
    in.patch_face_tag.push_back(1);
    CHECK(Has(BuildError(std::move(in)), "element 99 of patch 'wall' is the interior face between"));
  }
  SUBCASE("a patch face that is no face") {
    CellFaceInput in = test::TwoCubeInput();
    in.patch_names = {"wall"};
    in.patch_faces.Add(std::vector<std::int32_t>{0, 1, 2}, 99);
    in.patch_face_tag.push_back(1);
    CHECK(Has(BuildError(std::move(in)), "element 99 of patch 'wall' (nodes 1 2 3) is no face of any cell"));
  }
  SUBCASE("a face in two patches") {
    CellFaceInput in = test::TwoCubeInput();
    in.patch_names = {"a", "b"};
    in.patch_faces.Add(std::vector<std::int32_t>{0, 3, 2, 1}, 98);
    in.patch_faces.Add(std::vector<std::int32_t>{0, 1, 2, 3}, 99);
    in.patch_face_tag = {1, 2};
    CHECK(Has(BuildError(std::move(in)), "element 99 of patch 'b' is also in patch 'a'"));
  }
}

}  // namespace
}  // namespace dtraj
