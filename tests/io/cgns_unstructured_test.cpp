// Unstructured CGNS zones (io/cgns_unstructured.cpp): element sections of
// every kind in both storage layouts, ZoneBC patches, and every refusal.
#include <doctest/doctest.h>

#include <cgns_io.h>
#include <cgnslib.h>

#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "io/cgns_file.hpp"
#include "support/cgns_unstructured_fixtures.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj {
namespace {

using test::Has;

// Zone 1 of base 1 read as the reader does: its nodes first, then the sections.
CgnsZone ReadZone(const std::string& path) {
  cgns::File file(path);
  char base[33] = {}, name[33] = {};
  int cell_dim = 0, phys_dim = 0;
  cgsize_t size[3] = {};
  test::CgOk(cg_base_read(file.fn(), 1, base, &cell_dim, &phys_dim));
  test::CgOk(cg_zone_read(file.fn(), 1, 1, name, size));
  CgnsZone z;
  z.name = name;
  z.kind = CgnsZoneKind::kUnstructured;
  z.num_nodes = static_cast<std::size_t>(size[0]);
  std::vector<double> xyz[3];
  const char* coord[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
  cgsize_t lo = 1, hi = size[0];
  for (int k = 0; k < 3; ++k) {
    xyz[k].resize(z.num_nodes);
    test::CgOk(cg_coord_read(file.fn(), 1, 1, coord[k], CGNS_ENUMV(RealDouble), &lo, &hi, xyz[k].data()));
  }
  for (std::size_t i = 0; i < z.num_nodes; ++i) z.mesh.p_W.push_back({xyz[0][i], xyz[1][i], xyz[2][i]});
  cgns::ReadUnstructuredZone(file, 1, 1, cgns::ZoneWhere(base, name), &z);
  return z;
}

double TotalVolume(const PolyMesh& m) {
  const CellMetrics cm = ComputeCellMetrics(m);
  return std::accumulate(cm.volume_m3.begin(), cm.volume_m3.end(), 0.0);
}

// Faces per tag (index = tag).
std::vector<std::int64_t> FacesPerTag(const CgnsZone& z) {
  std::vector<std::int64_t> n(z.boundaries.size() + 2, 0);
  for (const std::int32_t cr : z.mesh.face_cr)
    if (cr < 0) ++n[static_cast<std::size_t>(-cr)];
  return n;
}

void CheckMixed(const CgnsZone& z) {
  CHECK(z.num_cells == 4);
  CHECK(z.num_tet == 1);
  CHECK(z.num_pyramid == 1);
  CHECK(z.num_prism == 1);
  CHECK(z.num_hex == 1);
  CHECK(z.num_polyhedra == 0);
  CHECK(z.mesh.num_faces() == 17);
  CHECK(TotalVolume(z.mesh) == doctest::Approx(test::kMixedVolume).epsilon(1e-15));
  REQUIRE(z.boundaries.size() == 3);
  CHECK(z.boundaries[0].name == "floor");
  CHECK(z.boundaries[0].family == "deck");
  CHECK(z.boundaries[0].type == "BCWall");
  CHECK(z.boundaries[1].name == "tet");
  CHECK(z.boundaries[1].family == "");
  CHECK(z.boundaries[1].type == "BCWallInviscid");
  CHECK(z.boundaries[2].type == "BCFarfield");
  for (int k = 0; k < 3; ++k) CHECK(z.boundaries[static_cast<std::size_t>(k)].tag == k + 1);
  CHECK(z.boundaries[0].num_faces == 1);
  CHECK(z.boundaries[1].num_faces == 3);
  CHECK(z.boundaries[2].num_faces == 4);
  CHECK(z.untagged_tag == 4);
  CHECK(z.untagged_faces == 6);
  CHECK(FacesPerTag(z) == std::vector<std::int64_t>{0, 1, 3, 4, 6});
}

// The same mesh, face for face.
void CheckSameMesh(const PolyMesh& a, const PolyMesh& b) {
  CHECK(a.num_cells == b.num_cells);
  CHECK(a.face_offsets == b.face_offsets);
  CHECK(a.face_nodes == b.face_nodes);
  CHECK(a.face_cl == b.face_cl);
  CHECK(a.face_cr == b.face_cr);
  REQUIRE(a.p_W.size() == b.p_W.size());
  for (std::size_t i = 0; i < a.p_W.size(); ++i) {
    CHECK(a.p_W[i].x == b.p_W[i].x);
    CHECK(a.p_W[i].y == b.p_W[i].y);
    CHECK(a.p_W[i].z == b.p_W[i].z);
  }
}

TEST_CASE("cgns unstructured: a mixed mesh as four sections and as one MIXED section, HDF5 and ADF") {
  test::TempDir dir("cgns-unstr");
  const std::string sections = dir / "sections.cgns", mixed = dir / "mixed.cgns", adf = dir / "mixed.adf";
  test::WriteMixedMesh(sections, false);
  test::WriteMixedMesh(mixed, true);
  test::WriteMixedMesh(adf, true, CG_FILE_ADF);
  const CgnsZone a = ReadZone(sections), b = ReadZone(mixed), c = ReadZone(adf);
  CheckMixed(a);
  CheckMixed(b);
  CheckSameMesh(a.mesh, b.mesh);
  CheckSameMesh(b.mesh, c.mesh);
  REQUIRE(a.sections.size() == 6);
  CHECK(a.sections[0].name == "Hexa");
  CHECK(a.sections[0].type == "HEXA_8");
  CHECK(a.sections[4].type == "QUAD_4");
  CHECK(a.sections[4].boundary);
  CHECK_FALSE(a.sections[0].boundary);
  CHECK_FALSE(a.sections[0].offsets);
  REQUIRE(b.sections.size() == 2);
  CHECK(b.sections[0].type == "MIXED");
  CHECK(b.sections[0].first == 1);
  CHECK(b.sections[0].last == 4);
  CHECK(b.sections[0].offsets);
  CHECK_FALSE(b.sections[0].boundary);
  CHECK(b.sections[1].boundary);  // a MIXED section of faces only
}

TEST_CASE("cgns unstructured: the CGNS 3 layout (no ElementStartOffset) reads as the CGNS 4 one") {
  test::TempDir dir("cgns-unstr");
  const std::string ref = dir / "ref.cgns";
  test::WriteMixedMesh(ref, true);
  const CgnsZone want = ReadZone(ref);
  // labelled 3.4 the library passes the old layout through; below 3.4 it converts it
  for (const float version : {0.0f, 3.3f}) {
    for (const int file_type : {CG_FILE_HDF5, CG_FILE_ADF}) {
      CAPTURE(version);
      CAPTURE(file_type);
      const std::string old = dir / "old.cgns";
      test::WriteMixedMesh(old, true, file_type);
      test::ToOldLayout(old, "mixed", {"Cells", "Faces"}, version);
      const CgnsZone got = ReadZone(old);
      CheckMixed(got);
      CheckSameMesh(got.mesh, want.mesh);
      REQUIRE(got.sections.size() == 2);
      CHECK_FALSE(got.sections[0].offsets);
    }
  }
}

void CheckNgon(const CgnsZone& z) {
  CHECK(z.num_cells == 2);
  CHECK(z.num_polyhedra == 2);
  CHECK(z.num_hex == 0);
  CHECK(z.mesh.num_faces() == 12);
  CHECK(TotalVolume(z.mesh) == doctest::Approx(2.0).epsilon(1e-15));
  REQUIRE(z.boundaries.size() == 2);
  CHECK(z.boundaries[0].num_faces == 1);
  CHECK(z.boundaries[1].num_faces == 1);
  CHECK(z.boundaries[1].type == "BCOutflow");
  CHECK(z.untagged_tag == 3);
  CHECK(z.untagged_faces == 8);
  CHECK(FacesPerTag(z) == std::vector<std::int64_t>{0, 1, 1, 8});
}

TEST_CASE("cgns unstructured: NGON_n/NFACE_n polyhedra in both layouts, HDF5 and ADF") {
  test::TempDir dir("cgns-unstr");
  const std::string hdf = dir / "ngon.cgns", adf = dir / "ngon.adf", old = dir / "old.cgns";
  test::WriteNgonMesh(hdf);
  test::WriteNgonMesh(adf, CG_FILE_ADF);
  test::WriteNgonMesh(old);
  test::ToOldLayout(old, "poly", {"Faces", "Cells"}, 0);
  const CgnsZone a = ReadZone(hdf), b = ReadZone(adf), c = ReadZone(old);
  CheckNgon(a);
  CheckSameMesh(a.mesh, b.mesh);
  CheckSameMesh(a.mesh, c.mesh);
  CHECK(a.sections[0].type == "NGON_n");
  CHECK(a.sections[1].type == "NFACE_n");
  CHECK(a.sections[1].offsets);
  CHECK_FALSE(c.sections[1].offsets);
  CHECK_FALSE(a.sections[0].boundary);
}

TEST_CASE("cgns unstructured: a HEXA_27 reads as its corners, its QUAD_9 floor as a face") {
  test::TempDir dir("cgns-unstr");
  const std::string path = dir / "hexa27.cgns";
  test::WriteHexa27Mesh(path);
  const CgnsZone z = ReadZone(path);
  CHECK(z.num_hex == 1);
  CHECK(z.num_cells == 1);
  CHECK(z.mesh.num_faces() == 6);
  CHECK(z.mesh.num_nodes() == 27);  // the higher-order nodes stay, in no face
  CHECK(TotalVolume(z.mesh) == doctest::Approx(1.0).epsilon(1e-15));
  REQUIRE(z.boundaries.size() == 1);
  CHECK(z.boundaries[0].num_faces == 1);
  CHECK(z.untagged_faces == 5);
  CHECK(z.sections[1].boundary);
}

// --- refusals: one located InputError each ---

std::string ErrorOf(const std::string& path) {
  return test::ErrorOf([&] { ReadZone(path); });
}

TEST_CASE("cgns unstructured: an unsupported element type in a MIXED section") {
  test::TempDir dir("cgns-unstr");
  const std::string path = dir / "bad.cgns";
  test::WriteMixedMesh(path, true);
  // the library refuses to write an NGON_n into a MIXED section: put one there afterwards (the pyramid's type)
  test::CgioFile(path).EditInts("/Base/mixed/Cells/ElementConnectivity",
                                [](std::vector<int>& v) { v[9] = CGNS_ENUMV(NGON_n); });
  CHECK(Has(ErrorOf(path), "bad.cgns: base 'Base', zone 'mixed', section 'Cells', element 2: unsupported element type NGON_n"));
}

TEST_CASE("cgns unstructured: a node id out of range") {
  test::TempDir dir("cgns-unstr");
  const std::string path = dir / "bad.cgns";
  {
    test::CgnsWriter w(path);
    const int Z = test::WriteUnstructuredZone(w, "mixed", test::MixedNodes(), 1);
    test::WriteSection(w, Z, "Tetra", CGNS_ENUMV(TETRA_4), 1, 2, {1, 2, 3, 4, 5, 6, 7, 13});
  }
  CHECK(Has(ErrorOf(path), "zone 'mixed', section 'Tetra', element 2: node 13 is out of range (1..12)"));
}

TEST_CASE("cgns unstructured: ElementStartOffset inconsistent with the connectivity") {
  test::TempDir dir("cgns-unstr");
  const std::string path = dir / "bad.cgns";
  test::WriteMixedMesh(path, true);
  test::CgioFile(path).EditInts("/Base/mixed/Cells/ElementStartOffset", [](std::vector<int>& v) { v[2] = v[1] - 1; });
  CHECK(Has(ErrorOf(path), "section 'Cells', element 2: ElementStartOffset decreases"));
}

TEST_CASE("cgns unstructured: a truncated connectivity") {
  test::TempDir dir("cgns-unstr");
  SUBCASE("a fixed-type section") {
    const std::string path = dir / "bad.cgns";
    test::WriteMixedMesh(path, false);
    test::CgioFile(path).EditInts("/Base/mixed/TetFaces/ElementConnectivity", [](std::vector<int>& v) { v.resize(7); });
    CHECK(Has(ErrorOf(path), "section 'TetFaces': ElementConnectivity has 7 values, expected 3 TRI_3 x 3 = 9: truncated"));
  }
  SUBCASE("the CGNS 4 layout") {
    const std::string path = dir / "bad.cgns";
    test::WriteMixedMesh(path, true);
    test::CgioFile(path).EditInts("/Base/mixed/Cells/ElementConnectivity", [](std::vector<int>& v) { v.resize(v.size() - 2); });
    CHECK(Has(ErrorOf(path), "section 'Cells': ElementStartOffset runs from 0 to 27, expected 0 to 25"));
  }
  SUBCASE("the CGNS 3 layout") {
    const std::string path = dir / "bad.cgns";
    test::WriteNgonMesh(path);
    {
      test::CgioFile f(path);
      test::ToOldLayout(f, "poly", "Cells");
      f.EditInts("/Base/poly/Cells/ElementConnectivity", [](std::vector<int>& v) { v.pop_back(); });
    }
    CHECK(Has(ErrorOf(path), "section 'Cells', element 15: needs 7 values but the ElementConnectivity has 6 left: truncated"));
  }
}

TEST_CASE("cgns unstructured: an inverted cell names its element") {
  test::TempDir dir("cgns-unstr");
  const std::string path = dir / "bad.cgns";
  {
    test::CgnsWriter w(path);
    const int Z = test::WriteUnstructuredZone(w, "mixed", test::MixedNodes(), 1);
    test::WriteSection(w, Z, "Tetra", CGNS_ENUMV(TETRA_4), 3, 3, {6, 9, 2, 12});
  }
  CHECK(Has(ErrorOf(path), "zone 'mixed': element 3 (tetrahedron) has volume -0.0833333, expected > 0"));
}

TEST_CASE("cgns unstructured: sections whose element ranges overlap") {
  test::TempDir dir("cgns-unstr");
  const std::string path = dir / "bad.cgns";
  {
    test::CgnsWriter w(path);
    const int Z = test::WriteUnstructuredZone(w, "mixed", test::MixedNodes(), 2);
    test::WriteSection(w, Z, "A", CGNS_ENUMV(TETRA_4), 1, 1, {6, 2, 9, 12});
    test::WriteSection(w, Z, "B", CGNS_ENUMV(TRI_3), 1, 1, {6, 12, 2});
  }
  CHECK(Has(ErrorOf(path), "zone 'mixed': sections 'A' (elements 1..1) and 'B' (1..1) overlap"));
}

TEST_CASE("cgns unstructured: a polyhedron's face that is no NGON_n element") {
  test::TempDir dir("cgns-unstr");
  const std::string path = dir / "bad.cgns";
  {
    test::CgnsWriter w(path);
    const int Z = test::WriteUnstructuredZone(w, "poly", test::TwoCubeNodes(), 2);
    test::WritePolySection(w, Z, "Faces", CGNS_ENUMV(NGON_n), 1, test::TwoCubePolygons());
    test::WritePolySection(w, Z, "Cells", CGNS_ENUMV(NFACE_n), 14, {{1, 2, 3, 4, 5, 6, 7}, {-6, -7, 8, 9, 10, 11, 99}});
  }
  CHECK(Has(ErrorOf(path), "section 'Cells', element 15: face 99 is not an NGON_n element (no section holds it)"));
}

TEST_CASE("cgns unstructured: a BC patch naming a cell, not a face") {
  test::TempDir dir("cgns-unstr");
  const std::string path = dir / "bad.cgns";
  test::WriteMixedMesh(path, false);
  int fn = -1, BC = 0;
  test::CgOk(cg_open(path.c_str(), CG_MODE_MODIFY, &fn));
  const cgsize_t cell = 2;
  test::CgOk(cg_boco_write(fn, 1, 1, "pyramid", CGNS_ENUMV(BCWall), CGNS_ENUMV(PointList), 1, &cell, &BC));
  test::CgOk(cg_boco_gridlocation_write(fn, 1, 1, BC, CGNS_ENUMV(FaceCenter)));
  test::CgOk(cg_close(fn));
  CHECK(Has(ErrorOf(path), "zone 'mixed', BC 'pyramid': element 2 is not a face (it is in section 'Pyra', PYRA_5)"));
}

}  // namespace
}  // namespace dtraj
