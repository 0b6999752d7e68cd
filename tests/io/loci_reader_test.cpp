// Loci / Loci-CHEM reader (io/loci_reader.hpp, docs/field_formats.md §2): every sample
// .vog gives the facts of docs/field_formats.md §4 (counts, shapes, tags, names, bounds,
// volume, clusters); cluster 0 of fixedMass decodes as the worked bytes of
// §2.1; the broken wedges file fails with its name and the reason; the
// quickTest cylinder's node order matches its extract output; fixture grids
// and output/ directories round-trip exactly (float32 and float64); corrupt
// clusters, count mismatches and a missing Pambient give clear errors.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "io/hdf5_util.hpp"
#include "io/loci_reader.hpp"
#include "support/errors.hpp"
#include "support/loci_fixture.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

namespace fs = std::filesystem;
using loci::LociOutputOptions;
using loci::VogContents;

const std::string kLoci = std::string(DTRAJ_TEST_DATA_DIR) + "/loci/";

// §3 rounds to 6 significant digits
constexpr double kRel6 = 1e-5;
// real files close to 2e-15 (§2.1, §3)
constexpr double kRealClosure = 2e-15;

bool Near(double a, double b, double rel = kRel6, double abs = 1e-6) {
  return std::abs(a - b) <= std::max(abs, rel * std::abs(b));
}

// --- sample facts (docs/field_formats.md §4) ---------------------------------------------------

struct Facts {
  const char* file;
  std::int64_t nodes, faces, cells;
  std::int64_t tri, quad, poly;
  std::int64_t tet, pyramid, prism, hex, general;
  std::int64_t clusters, cluster_bytes;  // -1: not stated
  std::vector<std::tuple<int, std::string, std::int64_t>> boundaries;
  std::vector<std::tuple<std::string, int, std::vector<std::pair<std::int64_t, std::int64_t>>>> volume_tags;
  Vec3d lo, hi;
  double volume;
};

std::vector<std::tuple<int, std::string, std::int64_t>> Unnamed(const std::vector<std::int64_t>& faces) {
  std::vector<std::tuple<int, std::string, std::int64_t>> b;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    b.emplace_back(static_cast<int>(i + 1), "BC_" + std::to_string(i + 1), faces[i]);
  }
  return b;
}

const std::vector<Facts>& SampleFacts() {
  static const std::vector<Facts> facts = {
      {"Tutorial_heat_test.vog", 8190, 16386, 4097, 640, 15746, 0, 0, 0, 320, 3777, 0, 81, 132810,
       Unnamed({232, 84, 4097, 4097}), {{"Main", 0, {{0, 4096}}}}, {-10, -9.99991, 0}, {10, 9.99991, 0.1}, 31.0008},
      {"quickTest_FVM_tests_cylinder.vog", 6642, 12920, 3200, 0, 12920, 0, 0, 0, 0, 3200, 0, 70, 107211,
       Unnamed({3200, 3200, 40, 40, 80, 80}), {{"Main", 0, {{0, 3199}}}}, {-5, 0, 0}, {5, 5, 0.4}, 15.5469},
      {"quickTest_FVM_tests_shock_tube.vog", 804, 1001, 200, 0, 1001, 0, 0, 0, 0, 200, 0, 10, 9517,
       Unnamed({200, 200, 200, 200, 1, 1}), {{"Main", 0, {{0, 199}}}}, {-5, 0, 0}, {5, 0.05, 0.05}, 0.025},
      {"quickTest_FVM_tests_fixedMass.vog", 440, 3089, 1385, 2668, 421, 0, 1090, 48, 247, 0, 0, 8, 18952,
       Unnamed({50, 50, 50, 50, 77, 66}), {{"Main", 0, {{0, 1384}}}}, {0, 0, 0}, {1, 1, 1}, 1.0},
      {"flowPsi_rotor67_rotor67.vog", 42625, 120276, 38880, 0, 120276, 0, 0, 0, 0, 38880, 0, 419, -1,
       {{1, "periodic2", 1120}, {2, "periodic1", 1120}, {3, "blade", 1000}, {4, "outlet", 720}, {5, "inlet", 720},
        {6, "shroud", 1296}, {7, "hub", 1296}},
       {{"Main", 0, {{0, 38879}}}}, {-0.283251, 0.0816205, -0.100124}, {0.275863, 0.256836, 0.106247}, 0.00409854},
      {"flowPsi_oversetPiston_piston.vog", 7820, 14489, 3527, 68, 14421, 0, 0, 0, 34, 3493, 0, -1, -1,
       {{1, "interfaceL", 10}, {2, "interfaceR", 10}, {3, "piston", 20}, {4, "pistonwallL", 16},
        {5, "pistonwallR", 10}, {6, "cylinder", 430}, {7, "walls", 300}, {8, "sym2", 3527}, {9, "sym1", 3527}},
       {{"case", 0, {{130, 3526}}}, {"piston", 1, {{0, 129}}}}, {-1, 0, 0}, {11, 3, 0.1}, 3.516},
  };
  return facts;
}

TEST_CASE("Loci: ReadVog gives the docs/field_formats.md §4 facts of every sample .vog") {
  for (const Facts& x : SampleFacts()) {
    CAPTURE(x.file);
    const VogGrid g = ReadVog(kLoci + x.file);
    CHECK(g.mesh.num_nodes() == static_cast<std::size_t>(x.nodes));
    CHECK(g.mesh.num_faces() == static_cast<std::size_t>(x.faces));
    CHECK(g.mesh.num_cells == x.cells);
    CHECK(g.num_tri_faces == x.tri);
    CHECK(g.num_quad_faces == x.quad);
    CHECK(g.num_poly_faces == x.poly);
    CHECK(g.num_tet == x.tet);
    CHECK(g.num_pyramid == x.pyramid);
    CHECK(g.num_prism == x.prism);
    CHECK(g.num_hex == x.hex);
    CHECK(g.num_general == x.general);
    if (x.clusters >= 0) CHECK(g.num_clusters == x.clusters);
    if (x.cluster_bytes >= 0) CHECK(g.num_cluster_bytes == x.cluster_bytes);
    REQUIRE(g.boundaries.size() == x.boundaries.size());
    for (std::size_t i = 0; i < g.boundaries.size(); ++i) {
      CHECK(g.boundaries[i].tag == std::get<0>(x.boundaries[i]));
      CHECK(g.boundaries[i].name == std::get<1>(x.boundaries[i]));
      CHECK(g.boundaries[i].num_faces == std::get<2>(x.boundaries[i]));
    }
    REQUIRE(g.volume_tags.size() == x.volume_tags.size());
    for (std::size_t i = 0; i < g.volume_tags.size(); ++i) {
      CHECK(g.volume_tags[i].name == std::get<0>(x.volume_tags[i]));
      CHECK(g.volume_tags[i].ident == std::get<1>(x.volume_tags[i]));
      CHECK(g.volume_tags[i].intervals == std::get<2>(x.volume_tags[i]));
    }
    CHECK(Near(g.bbox_min_W.x, x.lo.x));
    CHECK(Near(g.bbox_min_W.y, x.lo.y));
    CHECK(Near(g.bbox_min_W.z, x.lo.z));
    CHECK(Near(g.bbox_max_W.x, x.hi.x));
    CHECK(Near(g.bbox_max_W.y, x.hi.y));
    CHECK(Near(g.bbox_max_W.z, x.hi.z));
    CHECK(Near(g.total_volume_m3, x.volume));
    CHECK(g.warnings.empty());
    // all readable files: closure <= 2e-15, no non-positive volume
    const CellMetrics cm = ComputeCellMetrics(g.mesh);
    CHECK(*std::max_element(cm.closure.begin(), cm.closure.end()) <= kRealClosure);
    CHECK(*std::min_element(cm.volume_m3.begin(), cm.volume_m3.end()) > 0);
  }
}

TEST_CASE("Loci: ReadVog on shock_tube: every hex has volume 1.25e-4 m^3") {
  const VogGrid g = ReadVog(kLoci + "quickTest_FVM_tests_shock_tube.vog");
  const CellMetrics cm = ComputeCellMetrics(g.mesh);
  for (double v : cm.volume_m3) CHECK(Near(v, 1.25e-4, 1e-9));
}

// faces per cluster, walking the runs of the raw bytes
std::vector<std::size_t> FacesPerCluster(const std::vector<std::int64_t>& sizes, const std::vector<std::uint8_t>& b) {
  std::vector<std::size_t> n;
  std::size_t off = 0;
  for (std::int64_t s : sizes) {
    std::size_t p = off, k = 0;
    while (b[p] != 0) {
      k += b[p + 1];
      p += 2 + std::size_t{b[p + 1]} * (std::size_t{b[p]} + 2);
    }
    n.push_back(k);
    off += static_cast<std::size_t>(s);
  }
  return n;
}

// min node id referenced by the faces of cluster c = the first node-table entry
std::int32_t MinNodeOfCluster(const PolyMesh& m, const std::vector<std::size_t>& per_cluster, std::size_t c) {
  std::size_t f0 = 0;
  for (std::size_t i = 0; i < c; ++i) f0 += per_cluster[i];
  std::int32_t lo = std::numeric_limits<std::int32_t>::max();
  for (std::size_t f = f0; f < f0 + per_cluster[c]; ++f) {
    for (std::int64_t k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k) lo = std::min(lo, m.face_nodes[k]);
  }
  return lo;
}

TEST_CASE("Loci cluster codec: the worked bytes of docs/field_formats.md §2.1") {
  const std::string path = kLoci + "quickTest_FVM_tests_fixedMass.vog";
  const VogGrid g = ReadVog(path);
  const PolyMesh& m = g.mesh;
  // face 0 = nodes (319, 316, 312), cl 846, cr -6
  REQUIRE(m.face_offsets[1] == 3);
  CHECK(m.face_nodes[0] == 319);
  CHECK(m.face_nodes[1] == 316);
  CHECK(m.face_nodes[2] == 312);
  CHECK(m.face_cl[0] == 846);
  CHECK(m.face_cr[0] == -6);
  // cluster 0: 224 triangles then 53 quads
  for (std::size_t f = 0; f < 224; ++f) CHECK(m.face_offsets[f + 1] - m.face_offsets[f] == 3);
  for (std::size_t f = 224; f < 277; ++f) CHECK(m.face_offsets[f + 1] - m.face_offsets[f] == 4);

  // the raw bytes, read through HDF5
  const h5::File f(path);
  const std::vector<std::int64_t> sizes = f.ReadInts("/face_info/cluster_sizes");
  const std::vector<std::uint8_t> b = f.ReadBytes("/face_info/cluster_info");
  REQUIRE(sizes.size() == 8);
  CHECK(sizes[0] == 1883);
  CHECK(b[0] == 0x03);
  CHECK(b[1] == 0xe0);
  CHECK(std::vector<std::uint8_t>(b.begin() + 2, b.begin() + 12) ==
        std::vector<std::uint8_t>{0x75, 0x73, 0x71, 0x9b, 0x00, 0x71, 0x73, 0x74, 0x9c, 0x00});
  CHECK(b[1122] == 0x04);
  CHECK(b[1123] == 0x35);
  CHECK(b[1442] == 0x00);
  CHECK(std::vector<std::uint8_t>(b.begin() + 1443, b.begin() + 1452) ==
        std::vector<std::uint8_t>{0xb5, 0x00, 0x01, 0x01, 0x01, 0x01, 0x02, 0x01, 0x06});
  const std::vector<std::size_t> per = FacesPerCluster(sizes, b);
  CHECK(per[0] == 277);
  // multi-byte svarint 86 01 = 70: cluster 3's first node id
  CHECK(MinNodeOfCluster(m, per, 3) == 70);

  // 90 34 = 3344: cylinder cluster 2
  const std::string cyl = kLoci + "quickTest_FVM_tests_cylinder.vog";
  const VogGrid gc = ReadVog(cyl);
  const h5::File fc(cyl);
  CHECK(MinNodeOfCluster(gc.mesh, FacesPerCluster(fc.ReadInts("/face_info/cluster_sizes"),
                                                  fc.ReadBytes("/face_info/cluster_info")),
                         2) == 3344);

  // the encoder writes the same varints
  std::vector<std::uint8_t> out;
  loci::PutSigned(&out, 70);
  CHECK(out == std::vector<std::uint8_t>{0x86, 0x01});
  out.clear();
  loci::PutSigned(&out, 3344);
  CHECK(out == std::vector<std::uint8_t>{0x90, 0x34});
  out.clear();
  loci::PutSigned(&out, -6);
  CHECK(out == std::vector<std::uint8_t>{0x46});
}

TEST_CASE("Loci: ReadVog on the broken wedges file names the file and the reason") {
  const std::string path = kLoci + "quickTest_FVM_tests_wedges_broken.vog";
  const std::string e = ErrorOf([&] { ReadVog(path); });
  CAPTURE(e);
  CHECK(Has(e, path + ": "));
  CHECK(Has(e, "refuses to open"));
  CHECK(Has(e, "end-of-file address of 2048"));
  CHECK(Has(e, "754880"));
  CHECK(Has(e, "open for write"));
}

TEST_CASE("Loci: ReadVog: missing and non-HDF5 files") {
  const TempDir dir("loci");
  CHECK(Has(ErrorOf([&] { ReadVog(dir / "none.vog"); }), "no such file"));
  const std::string text = dir.Write("text.vog", "not a grid at all");
  const std::string e = ErrorOf([&] { ReadVog(text); });
  CHECK(Has(e, text + ": not an HDF5 file"));
  CHECK(Has(e, "6e 6f 74 20"));
}

TEST_CASE("Loci: ReadVog on the quickTest cylinder: node order of its extract output (.dat)") {
  const VogGrid g = ReadVog(kLoci + "quickTest_FVM_tests_cylinder.vog");
  std::ifstream in(kLoci + "quickTest_ref_cylinder.dat");
  std::vector<std::array<double, 3>> rows;
  for (std::array<double, 3> r{}; in >> r[0] >> r[1] >> r[2];) rows.push_back(r);
  REQUIRE(rows.size() == 6642);
  REQUIRE(g.mesh.num_nodes() == rows.size());
  CHECK(rows[0] == std::array<double, 3>{113888, 312.22, 3.64607});
  const Vec3d p0 = g.mesh.p_W[0], p1599 = g.mesh.p_W[1599];
  CHECK(Near(p0.x, 0.5));
  CHECK(std::abs(p0.y) < 1e-12);
  CHECK(std::abs(p0.z) < 1e-12);
  CHECK(std::abs(p1599.x - 0.0196) < 5e-5);
  CHECK(std::abs(p1599.y - 0.4996) < 5e-5);
  CHECK(std::abs(p1599.z) < 1e-12);
  // max u at node 1599
  const auto umax = std::max_element(rows.begin(), rows.end(), [](auto& a, auto& b) { return a[2] < b[2]; });
  CHECK(umax - rows.begin() == 1599);
  CHECK(Near((*umax)[2], 217.887));
  // z = 0 and z = 0.4 twins with the same (x, y) carry identical rows
  std::map<std::pair<long long, long long>, std::size_t> at_z0;
  auto key = [](const Vec3d& p) { return std::make_pair(std::llround(p.x * 1e9), std::llround(p.y * 1e9)); };
  for (std::size_t i = 0; i < g.mesh.num_nodes(); ++i) {
    if (std::abs(g.mesh.p_W[i].z) < 1e-12) at_z0[key(g.mesh.p_W[i])] = i;
  }
  std::size_t twins = 0, equal = 0;
  for (std::size_t i = 0; i < g.mesh.num_nodes(); ++i) {
    if (std::abs(g.mesh.p_W[i].z - 0.4) > 1e-12) continue;
    const auto it = at_z0.find(key(g.mesh.p_W[i]));
    if (it == at_z0.end()) continue;
    ++twins;
    equal += rows[i] == rows[it->second];
  }
  CHECK(twins == 3321);
  CHECK(equal == twins);
}

TEST_CASE("Loci: DescribeVog: counts, shapes, boundaries, volume tags, bounds, volume") {
  const std::string text = DescribeVog(ReadVog(kLoci + "flowPsi_oversetPiston_piston.vog"), {});
  CAPTURE(text);
  CHECK(Has(text, "nodes 7820, faces 14489, cells 3527"));
  CHECK(Has(text, "0 tet, 0 pyramid, 34 prism, 3493 hex, 0 general"));
  CHECK(Has(text, "68 triangle, 14421 quad, 0 polygon"));
  CHECK(Has(text, "tag 6  cylinder  430 faces"));
  CHECK(Has(text, "case  ident 0  cells [130, 3526]"));
  CHECK(Has(text, "piston  ident 1  cells [0, 129]"));
  CHECK(Has(text, "bounds x [-1, 11] y [0, 3] z [0, 0.1] m"));
  CHECK(Has(text, "total volume 3.516 m^3"));
}

// --- fixture round trips ---------------------------------------------------------------

void CheckSameMesh(const PolyMesh& a, const PolyMesh& b) {
  REQUIRE(a.num_nodes() == b.num_nodes());
  for (std::size_t i = 0; i < a.num_nodes(); ++i) {
    CHECK(a.p_W[i].x == b.p_W[i].x);
    CHECK(a.p_W[i].y == b.p_W[i].y);
    CHECK(a.p_W[i].z == b.p_W[i].z);
  }
  CHECK(a.num_cells == b.num_cells);
  CHECK(a.face_offsets == b.face_offsets);
  CHECK(a.face_nodes == b.face_nodes);
  CHECK(a.face_cl == b.face_cl);
  CHECK(a.face_cr == b.face_cr);
}

TEST_CASE("Loci fixture: a single tet round-trips through WriteVog and ReadVog") {
  const TempDir dir("loci");
  const PolyMesh m = loci::SingleTet();
  loci::WriteVog(dir / "tet.vog", m, {{1, "bottom"}, {3, "slope"}});
  const VogGrid g = ReadVog(dir / "tet.vog");
  CheckSameMesh(g.mesh, m);
  CHECK(g.num_tet == 1);
  CHECK(g.num_tri_faces == 4);
  CHECK(g.num_clusters == 1);
  CHECK(Near(g.total_volume_m3, 1.0 / 6.0, 1e-14));
  REQUIRE(g.boundaries.size() == 4);
  CHECK(g.boundaries[0].name == "bottom");
  CHECK(g.boundaries[1].name == "BC_2");
  CHECK(g.boundaries[2].name == "slope");
  CHECK(g.boundaries[3].name == "BC_4");
  REQUIRE(g.volume_tags.size() == 1);
  CHECK(g.volume_tags[0].name == "Main");
}

TEST_CASE("Loci fixture: hex boxes round-trip, many clusters and multi-byte ids") {
  const TempDir dir("loci");
  for (int n : {1, 2, 12}) {
    CAPTURE(n);
    const PolyMesh m = loci::HexBox(n, n, n, {-1, 0, 2}, {1, 0.5, 3});
    const VogContents v = loci::MakeVogContents(m);
    if (n == 12) CHECK(v.clusters.size() > 5);
    loci::WriteVogContents(dir / "box.vog", v);
    const VogGrid g = ReadVog(dir / "box.vog");
    CheckSameMesh(g.mesh, m);
    CHECK(g.num_hex == static_cast<std::int64_t>(n) * n * n);
    CHECK(g.num_quad_faces == static_cast<std::int64_t>(3) * n * n * (n + 1));
    CHECK(g.num_clusters == static_cast<std::int64_t>(v.clusters.size()));
    CHECK(Near(g.total_volume_m3, 1.0, 1e-12));
    REQUIRE(g.boundaries.size() == 6);
    for (const VogBoundary& b : g.boundaries) CHECK(b.num_faces == static_cast<std::int64_t>(n) * n);
  }
}

TEST_CASE("Loci fixture: the mixed-shape block has every shape and closes") {
  const TempDir dir("loci");
  const PolyMesh m = loci::MixedShapes();
  loci::WriteVog(dir / "mixed.vog", m);
  const VogGrid g = ReadVog(dir / "mixed.vog");
  CheckSameMesh(g.mesh, m);
  CHECK(g.num_hex == 1);
  CHECK(g.num_prism == 2);
  CHECK(g.num_pyramid == 5);
  CHECK(g.num_tet == 2);
  CHECK(g.num_general == 1);
  CHECK(g.num_poly_faces == 2);
  CHECK(Near(g.total_volume_m3, 4.0, 1e-13));
  REQUIRE(g.boundaries.size() == 6);
  // outer area per side: x 2, y 2, z 4 (in faces: x- hex+2 pyramid-cube faces ...)
  std::int64_t total = 0;
  for (const VogBoundary& b : g.boundaries) total += b.num_faces;
  std::int64_t boundary_faces = 0;
  for (std::int32_t cr : m.face_cr) boundary_faces += cr < 0;
  CHECK(total == boundary_faces);
  const CellMetrics cm = ComputeCellMetrics(g.mesh);
  CHECK(*std::max_element(cm.closure.begin(), cm.closure.end()) <= 1e-15);
}

TEST_CASE("Loci: ReadVog: positions are read by member name and converted from float32") {
  const TempDir dir("loci");
  PolyMesh m = loci::HexBox(2, 1, 1);
  VogContents v = loci::MakeVogContents(m);
  v.positions_float32 = true;
  v.positions_zyx_order = true;
  for (Vec3d& p : v.positions) p = {p.x + 0.1, p.y * 3, p.z - 0.7};
  loci::WriteVogContents(dir / "f32.vog", v);
  const VogGrid g = ReadVog(dir / "f32.vog");
  for (std::size_t i = 0; i < m.num_nodes(); ++i) {
    CHECK(g.mesh.p_W[i].x == static_cast<double>(static_cast<float>(v.positions[i].x)));
    CHECK(g.mesh.p_W[i].y == static_cast<double>(static_cast<float>(v.positions[i].y)));
    CHECK(g.mesh.p_W[i].z == static_cast<double>(static_cast<float>(v.positions[i].z)));
  }
}

TEST_CASE("Loci: ReadVog: boundary names by @Ident, never by the group name (docs/field_formats.md §2.1 traps)") {
  const TempDir dir("loci");
  const PolyMesh m = loci::HexBox(1, 1, 1);
  // trap 1: BC_1..BC_6 carry Ident 6..1; trap 2: a named surface with no faces
  std::vector<std::pair<std::int32_t, std::string>> s;
  for (int i = 1; i <= 5; ++i) s.emplace_back(7 - i, "BC_" + std::to_string(i));
  s.emplace_back(9, "transparent");
  loci::WriteVog(dir / "trap.vog", m, s);
  const VogGrid g = ReadVog(dir / "trap.vog");
  REQUIRE(g.boundaries.size() == 7);
  CHECK(g.boundaries[0].tag == 1);
  CHECK(g.boundaries[0].name == "BC_1");  // no group has Ident 1: the tag's own id
  CHECK(g.boundaries[5].tag == 6);
  CHECK(g.boundaries[5].name == "BC_1");
  CHECK(g.boundaries[5].num_faces == 1);
  CHECK(g.boundaries[6].tag == 9);
  CHECK(g.boundaries[6].name == "transparent");
  CHECK(g.boundaries[6].num_faces == 0);
  // the tag-1 fallback BC_1 collides with the group BC_1 (tag 6)
  REQUIRE(g.warnings.size() == 2);
  CHECK(Has(g.warnings[0], "transparent"));
  CHECK(Has(g.warnings[1], "boundary name BC_1 is used by tags 1 and 6"));
  CHECK(Has(DescribeVog(g, {}), "tag 9  transparent  0 faces"));
}

TEST_CASE("Loci: ReadVog: volume tags from cell_info and the partition warnings") {
  const TempDir dir("loci");
  const PolyMesh m = loci::HexBox(4, 1, 1);
  loci::WriteVog(dir / "tags.vog", m, {}, {{"b", 1, {{2, 3}}}, {"a", 0, {{0, 1}}}});
  VogGrid g = ReadVog(dir / "tags.vog");
  REQUIRE(g.volume_tags.size() == 2);
  CHECK(g.volume_tags[0].name == "a");  // by Ident
  CHECK(g.volume_tags[0].intervals == std::vector<std::pair<std::int64_t, std::int64_t>>{{0, 1}});
  CHECK(g.volume_tags[1].name == "b");
  CHECK(g.warnings.empty());

  loci::WriteVog(dir / "gap.vog", m, {}, {{"a", 0, {{0, 1}}}, {"b", 1, {{1, 2}}}});
  g = ReadVog(dir / "gap.vog");
  REQUIRE(g.warnings.size() == 2);
  CHECK(Has(g.warnings[0], "1 cell(s) have no volume tag (first: cell 3)"));
  CHECK(Has(g.warnings[1], "1 cell(s) have more than one volume tag (first: cell 1)"));
}

// --- corrupt .vog inputs -----------------------------------------------------------

std::string VogError(const TempDir& dir, const VogContents& v) {
  const std::string path = dir / "bad.vog";
  loci::WriteVogContents(path, v);
  const std::string e = ErrorOf([&] { ReadVog(path); });
  CHECK(Has(e, path + ": "));
  return e;
}

TEST_CASE("Loci: ReadVog: corrupt cluster bytes give errors naming the cluster and the byte") {
  const TempDir dir("loci");
  const PolyMesh m = loci::HexBox(2, 2, 2);
  const VogContents good = loci::MakeVogContents(m);
  REQUIRE(good.clusters.size() == 1);
  const std::size_t n = good.clusters[0].size();

  SUBCASE("a truncated cluster") {
    VogContents v = good;
    v.clusters[0].pop_back();
    const std::string e = VogError(dir, v);
    CAPTURE(e);
    CHECK(Has(e, "cluster 0 byte " + std::to_string(n - 1)));
    CHECK(Has(e, "inside the cell table"));
  }
  SUBCASE("a cluster with a trailing byte") {
    VogContents v = good;
    v.clusters[0].push_back(0);
    const std::string e = VogError(dir, v);
    CAPTURE(e);
    CHECK(Has(e, "decoding consumed " + std::to_string(n) + " bytes but cluster_sizes[0] = " + std::to_string(n + 1)));
  }
  SUBCASE("a local node index past the node table") {
    VogContents v = good;
    v.clusters[0][2] = 0xFF;  // face 0, first node
    const std::string e = VogError(dir, v);
    CAPTURE(e);
    CHECK(Has(e, "cluster 0 byte 2 (cluster_info byte 2): face 0: local node 255 but the node table"));
  }
  SUBCASE("a run of zero faces") {
    VogContents v = good;
    v.clusters[0][1] = 0;
    CHECK(Has(VogError(dir, v), "cluster 0 byte 1 (cluster_info byte 1): run of 0 faces"));
  }
  SUBCASE("a run of 2-node faces") {
    VogContents v = good;
    v.clusters[0][0] = 2;
    CHECK(Has(VogError(dir, v), "run of faces with 2 nodes each, expected at least 3"));
  }
  SUBCASE("a node id past numNodes") {
    VogContents v = good;
    v.num_nodes -= 1;
    v.positions.pop_back();
    const std::string e = VogError(dir, v);
    CAPTURE(e);
    CHECK(Has(e, "node id 26, expected 0..25 (numNodes 26)"));
  }
  SUBCASE("a cell id past numCells") {
    VogContents v = good;
    v.num_cells -= 1;
    const std::string e = VogError(dir, v);
    CAPTURE(e);
    CHECK(Has(e, " = 7, expected 0..6"));
  }
  SUBCASE("numFaces disagrees with the clusters") {
    VogContents v = good;
    v.num_faces += 1;
    CHECK(Has(VogError(dir, v), "the 1 clusters decode to 36 faces, expected numFaces = 37"));
  }
  SUBCASE("positions disagree with numNodes") {
    VogContents v = good;
    v.positions.push_back({0, 0, 0});
    CHECK(Has(VogError(dir, v), "/node_info/positions has 28 entries, expected numNodes = 27"));
  }
  SUBCASE("a zero-byte cluster") {
    VogContents v = good;
    v.clusters.push_back({});  // a zero-byte cluster
    CHECK(Has(VogError(dir, v), "cluster_sizes[1] = 0, expected 1..65535 bytes"));
  }
}

TEST_CASE("Loci: ReadVog: an open cell and an inverted cell are load-time errors naming the cell") {
  const TempDir dir("loci");
  SUBCASE("a missing face") {
    PolyMesh m = loci::HexBox(2, 1, 1);
    // drop the last face (a boundary face of cell 1)
    const std::int32_t cell = m.face_cl.back();
    m.face_cl.pop_back();
    m.face_cr.pop_back();
    m.face_offsets.pop_back();
    m.face_nodes.resize(static_cast<std::size_t>(m.face_offsets.back()));
    const std::string e = VogError(dir, loci::MakeVogContents(m));
    CAPTURE(e);
    CHECK(Has(e, "cell " + std::to_string(cell) + " is not closed"));
    CHECK(Has(e, "expected <= 1e-12"));
  }
  SUBCASE("faces pointing into the cell") {
    PolyMesh m = loci::SingleTet();
    for (std::size_t f = 0; f < m.num_faces(); ++f) {
      std::reverse(m.face_nodes.begin() + m.face_offsets[f], m.face_nodes.begin() + m.face_offsets[f + 1]);
    }
    const std::string e = VogError(dir, loci::MakeVogContents(m));
    CAPTURE(e);
    CHECK(Has(e, "cell 0 has volume -0.166667 m^3, expected > 0"));
  }
}

// --- output/ directory ------------------------------------------------------------

double F32(double x) { return static_cast<double>(static_cast<float>(x)); }

void CheckGas(const LociSolution& s, const NodalGas& gas, double pambient, bool float64) {
  auto rt = [float64](double x) { return float64 ? x : F32(x); };
  REQUIRE(s.gas.size() == gas.size());
  for (std::size_t i = 0; i < gas.size(); ++i) {
    CHECK(s.gas.rho_kgpm3[i] == rt(gas.rho_kgpm3[i]));
    CHECK(s.gas.T_K[i] == rt(gas.T_K[i]));
    CHECK(s.gas.a_mps[i] == rt(gas.a_mps[i]));
    CHECK(s.gas.p_Pa[i] == rt(gas.p_Pa[i] - pambient) + pambient);
    CHECK(s.gas.vx_mps[i] == rt(gas.vx_mps[i]));
    CHECK(s.gas.vy_mps[i] == rt(gas.vy_mps[i]));
    CHECK(s.gas.vz_mps[i] == rt(gas.vz_mps[i]));
  }
}

TEST_CASE("Loci output: WriteLociOutput then ReadLociSolution gives the values back (float32, float64)") {
  const TempDir dir("loci");
  const PolyMesh m = loci::MixedShapes();
  const double pamb = 101325.0;
  const NodalGas gas = loci::LinearGas(m, pamb);
  for (bool f64 : {false, true}) {
    CAPTURE(f64);
    const std::string out = dir / (f64 ? "out64" : "out32");
    LociOutputOptions o;
    o.float64 = f64;
    o.interval_first = 17;  // entity numbers need not start at 0
    o.ncycle = 250;
    o.extra_scalars = {"k", "tmu"};
    o.topo = &m;
    loci::WriteLociOutput(out, "my_case", "10ms", gas, pamb, 0.0125, o);
    CHECK(fs::is_regular_file(fs::path(out) / "my_case.topo"));
    const LociSolution s = ReadLociSolution(out, "my_case", "10ms", m.num_nodes());
    CHECK(s.iteration == "10ms");
    CHECK(s.time_s == 0.0125);
    CHECK(s.pambient_Pa == pamb);
    CheckGas(s, gas, pamb, f64);
    CHECK(s.extra_variables == std::vector<std::string>{"k_sca", "tmu_sca"});
    CHECK(s.p_W.empty());
    CHECK(s.grid_pos_file.empty());
  }
}

TEST_CASE("Loci output: iterations of a case, in time order") {
  const TempDir dir("loci");
  const PolyMesh m = loci::SingleTet();
  const NodalGas gas = loci::LinearGas(m);
  const std::string out = dir / "output";
  // times out of name order; another case in the same folder
  loci::WriteLociOutput(out, "run_a", "100", gas, 1e5, 0.3);
  loci::WriteLociOutput(out, "run_a", "20", gas, 1e5, 0.2);
  loci::WriteLociOutput(out, "run_a", "3", gas, 1e5, 0.5);
  loci::WriteLociOutput(out, "a", "7", gas, 1e5, 0.1);
  CHECK(ListLociIterations(out, "run_a") == std::vector<std::string>{"20", "100", "3"});
  CHECK(ListLociIterations(out, "a") == std::vector<std::string>{"7"});
  // without timestep files: numeric order of integer iterations
  for (const char* it : {"100", "20", "3"}) fs::remove(loci::LociOutputPath(out, "timestep_txt", it, "run_a"));
  CHECK(ListLociIterations(out, "run_a") == std::vector<std::string>{"3", "20", "100"});
  CHECK(std::isnan(ReadLociSolution(out, "run_a", "3", m.num_nodes()).time_s));
  CHECK(ListLociIterations(out, "nothing").empty());
  CHECK(Has(ErrorOf([&] { ListLociIterations(dir / "missing", "run_a"); }), "not a directory"));
}

TEST_CASE("Loci output: grid_pos fallback, per iteration then per case then the .vog") {
  const TempDir dir("loci");
  const PolyMesh m = loci::SingleTet();
  const NodalGas gas = loci::LinearGas(m);
  const std::string out = dir / "output";
  std::vector<Vec3d> moved = m.p_W;
  for (Vec3d& p : moved) p.x += 2.5;
  LociOutputOptions o;
  o.grid_pos = moved;
  loci::WriteLociOutput(out, "c", "1", gas, 1e5, 0.1, o);
  LociSolution s = ReadLociSolution(out, "c", "1", m.num_nodes());
  REQUIRE(s.p_W.size() == m.num_nodes());
  CHECK(s.p_W[1].x == 3.5);
  CHECK(s.grid_pos_file == loci::LociOutputPath(out, "grid_pos", "1", "c"));

  // a 0-byte per-iteration file falls back to grid_pos.<case>
  std::ofstream(loci::LociOutputPath(out, "grid_pos", "1", "c"), std::ios::trunc).close();
  std::vector<Vec3d> fixed = m.p_W;
  for (Vec3d& p : fixed) p.z -= 1;
  loci::WriteVectorStore((fs::path(out) / "grid_pos.c").string(), "pos", fixed, true);
  s = ReadLociSolution(out, "c", "1", m.num_nodes());
  CHECK(s.grid_pos_file == (fs::path(out) / "grid_pos.c").string());
  CHECK(s.p_W[3].z == 0.0);

  fs::remove(fs::path(out) / "grid_pos.c");
  s = ReadLociSolution(out, "c", "1", m.num_nodes());
  CHECK(s.p_W.empty());
}

TEST_CASE("Loci output: Pambient_par missing is an error unless Pambient is given") {
  const TempDir dir("loci");
  const PolyMesh m = loci::SingleTet();
  const NodalGas gas = loci::LinearGas(m, 90000);
  const std::string out = dir / "output";
  LociOutputOptions o;
  o.write_pambient = false;
  o.float64 = true;
  loci::WriteLociOutput(out, "c", "5", gas, 90000, 0.1, o);
  const std::string e = ErrorOf([&] { ReadLociSolution(out, "c", "5", m.num_nodes()); });
  CAPTURE(e);
  CHECK(Has(e, loci::LociOutputPath(out, "Pambient_par", "5", "c") + ": missing"));
  CHECK(Has(e, "P = pg + Pambient"));
  const LociSolution s = ReadLociSolution(out, "c", "5", m.num_nodes(), 90000.0);
  CHECK(s.pambient_Pa == 90000.0);
  CheckGas(s, gas, 90000, true);
  // a file present wins over the given value
  loci::WritePambient(loci::LociOutputPath(out, "Pambient_par", "5", "c"), 80000);
  CHECK(ReadLociSolution(out, "c", "5", m.num_nodes(), 90000.0).pambient_Pa == 80000.0);
}

TEST_CASE("Loci output: count mismatches, missing stores and the only-group fallback") {
  const TempDir dir("loci");
  const PolyMesh m = loci::HexBox(1, 1, 1);
  const NodalGas gas = loci::LinearGas(m);
  const std::string out = dir / "output";
  loci::WriteLociOutput(out, "c", "1", gas, 1e5, 0.1);
  const std::string r_path = loci::LociOutputPath(out, "r_sca", "1", "c");

  SUBCASE("num_nodes differs from the grid") {
    const std::string e = ErrorOf([&] { ReadLociSolution(out, "c", "1", 9); });
    CHECK(Has(e, r_path + ": /r/data has 8 values, expected one per grid node (9)"));
  }
  SUBCASE("the Interval Set disagrees with the data") {
    {
      namespace w = h5::write;
      const h5::Id file = w::CreateFile(r_path);
      const h5::Id g = w::CreateGroup(file.get(), "r");
      const std::int32_t iv[2] = {1, 9};
      w::Dataset(g.get(), "Interval Set", H5T_STD_I32LE, H5T_NATIVE_INT32, 2, iv);
      w::Dataset(g.get(), "data", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 8, gas.rho_kgpm3.data());
    }
    CHECK(Has(ErrorOf([&] { ReadLociSolution(out, "c", "1", 8); }),
              r_path + ": /r/data has 8 values but its Interval Set counts 9 entities"));
  }
  SUBCASE("a group named otherwise is the only group: accepted") {
    loci::WriteScalarStore(r_path, "rho", gas.rho_kgpm3, true);
    CHECK(ReadLociSolution(out, "c", "1", 8).gas.rho_kgpm3 == gas.rho_kgpm3);
  }
  SUBCASE("a missing store") {
    fs::remove(loci::LociOutputPath(out, "a_sca", "1", "c"));
    CHECK(Has(ErrorOf([&] { ReadLociSolution(out, "c", "1", 8); }),
              loci::LociOutputPath(out, "a_sca", "1", "c") + ": missing (expected the 'a' store of iteration 1"));
  }
  SUBCASE("a vector store without member z") {
    namespace w = h5::write;
    const h5::Id file = w::CreateFile(loci::LociOutputPath(out, "v_vec", "1", "c"));
    const h5::Id g = w::CreateGroup(file.get(), "v");
    w::Dataset(g.get(), "data", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 8, gas.vx_mps.data());
    CHECK(Has(ErrorOf([&] { ReadLociSolution(out, "c", "1", 8); }), "/v/data is not a compound {x,y,z}"));
  }
  SUBCASE("a malformed timestep file") {
    std::ofstream(loci::LociOutputPath(out, "timestep_txt", "1", "c")) << "12\n";
    CHECK(Has(ErrorOf([&] { ReadLociSolution(out, "c", "1", 8); }), "expected 'ncycle stime'"));
  }
}

TEST_CASE("Loci output: non-finite nodal values are errors naming the file, the store, the count and the node") {
  const TempDir dir("loci");
  const PolyMesh m = loci::HexBox(2, 1, 1);  // 12 nodes
  NodalGas gas = loci::LinearGas(m);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 2; i < 7; ++i) gas.rho_kgpm3[i] = nan;
  const std::string out = dir / "output";
  for (const bool float64 : {false, true}) {
    loci::LociOutputOptions o;
    o.float64 = float64;
    loci::WriteLociOutput(out, "c", "1", gas, 1e5, 0.1, o);
    CHECK(ErrorOf([&] { ReadLociSolution(out, "c", "1", 12); }) ==
          loci::LociOutputPath(out, "r_sca", "1", "c") +
              ": /r/data: 5 non-finite values (5 NaN), the first at node 2 (value NaN): expected finite solution values");
  }
  gas = loci::LinearGas(m);
  gas.vy_mps[9] = -inf;
  gas.vz_mps[4] = nan;
  loci::WriteLociOutput(out, "c", "1", gas, 1e5, 0.1);
  CHECK(Has(ErrorOf([&] { ReadLociSolution(out, "c", "1", 12); }),
            loci::LociOutputPath(out, "v_vec", "1", "c") +
                ": /v/data: 2 non-finite values (1 NaN, 1 infinite), the first at node 4 (z NaN)"));
  // grid positions too
  gas = loci::LinearGas(m);
  loci::LociOutputOptions o;
  o.grid_pos = m.p_W;
  o.grid_pos[11].x = inf;
  loci::WriteLociOutput(out, "c", "1", gas, 1e5, 0.1, o);
  CHECK(Has(ErrorOf([&] { ReadLociSolution(out, "c", "1", 12); }), "/pos/data: 1 non-finite values (1 infinite)"));
}

TEST_CASE("Loci: a damaged .vog fails with every HDF5 id dtraj opened closed") {
  const TempDir dir("loci");
  const PolyMesh m = loci::HexBox(2, 2, 1);
  for (const loci::VogDamage d : loci::kVogDamages) {
    INFO(loci::Name(d));
    const std::string path = dir / "damaged.vog";
    loci::WriteDamagedVog(path, m, d);
    CHECK(Has(ErrorOf([&] { ReadVog(path); }), path + ": "));
    CHECK(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) == 0);  // no file, group, dataset, type or attribute left open
  }
}

// Nodal iblank of HexBox(2, ny, nz): `blanked` (>= 2) on the nodes with i >= 1,
// 1 (a fringe value, live) on the others, so only the cells of i = 1 are blanked.
std::vector<std::uint8_t> BlankRightHalf(const PolyMesh& m, std::uint8_t blanked = 2) {
  std::vector<std::uint8_t> iblank(m.num_nodes());
  for (std::size_t i = 0; i < iblank.size(); ++i) iblank[i] = m.p_W[i].x > 0.25 ? blanked : std::uint8_t{1};
  return iblank;
}

TEST_CASE("Loci output: grid_iblank is read with its iteration; without the file nothing is blanked") {
  const TempDir dir("loci");
  const PolyMesh m = loci::HexBox(2, 1, 1);
  const NodalGas gas = loci::LinearGas(m);
  const std::string out = dir / "output";
  LociOutputOptions o;
  o.interval_first = 40;  // entity numbers need not start at 0
  o.iblank = BlankRightHalf(m, 3);
  o.iblank[0] = 0;
  loci::WriteLociOutput(out, "c", "1", gas, 1e5, 0.1, o);
  loci::WriteLociOutput(out, "c", "2", gas, 1e5, 0.2);
  const LociSolution with = ReadLociSolution(out, "c", "1", m.num_nodes());
  CHECK(with.iblank == o.iblank);
  CHECK(with.iblank_file == loci::LociOutputPath(out, "grid_iblank", "1", "c"));
  CHECK(with.extra_variables.empty());  // grid_iblank is not a nodal variable of its own
  const LociSolution without = ReadLociSolution(out, "c", "2", m.num_nodes());
  CHECK(without.iblank.empty());
  CHECK(without.iblank_file.empty());
}

TEST_CASE("Loci output: a bad grid_iblank is refused naming the file and what was expected") {
  const TempDir dir("loci");
  const PolyMesh m = loci::HexBox(2, 1, 1);  // 12 nodes
  const std::string out = dir / "output";
  LociOutputOptions o;
  o.iblank = BlankRightHalf(m);
  loci::WriteLociOutput(out, "c", "1", loci::LinearGas(m), 1e5, 0.1, o);
  const std::string path = loci::LociOutputPath(out, "grid_iblank", "1", "c");
  auto error = [&] { return ErrorOf([&] { ReadLociSolution(out, "c", "1", m.num_nodes()); }); };

  SUBCASE("one value short") {
    loci::WriteByteStore(path, "iblank", std::vector<std::uint8_t>(11, 0));
    CHECK(Has(error(), path + ": /iblank/data has 11 values, expected one per grid node (12)"));
  }
  SUBCASE("reals instead of uchar") {
    loci::WriteScalarStore(path, "iblank", std::vector<double>(12, 0.0), true);
    CHECK(Has(error(), path + ": dataset /iblank/data is not a byte (uint8) array"));
  }
  SUBCASE("not an HDF5 file") {
    std::ofstream(path, std::ios::trunc) << "0 0 2 2\n";
    CHECK(Has(error(), path + ": not an HDF5 file"));
  }
  SUBCASE("an empty file") {
    std::ofstream(path, std::ios::trunc).close();
    CHECK(Has(error(), path + ": not an HDF5 file"));
  }
}

TEST_CASE("Loci fixture: the topo file lists every cell and boundary face (docs/field_formats.md §2.3)") {
  const TempDir dir("loci");
  const PolyMesh m = loci::MixedShapes();
  loci::WriteLociTopo(dir / "mixed.topo", m, [](std::int32_t t) { return "BC_" + std::to_string(t); });
  const h5::File f(dir / "mixed.topo");
  const std::vector<std::int64_t> nf = f.ReadInts("/elements/GeneralCellNfaces");
  REQUIRE(nf.size() == 11);
  CHECK(nf[0] == 6);   // hex
  CHECK(nf[1] == 5);   // prism
  CHECK(nf[10] == 6);  // the general cell
  std::int64_t sides = 0;
  for (std::int64_t v : f.ReadInts("/elements/GeneralCellNsides")) sides += v;
  CHECK(f.Length("/elements/GeneralCellNodes") == static_cast<std::size_t>(sides));
  const std::vector<std::int64_t> nodes = f.ReadInts("/elements/GeneralCellNodes");
  CHECK(*std::min_element(nodes.begin(), nodes.end()) == 1);   // 1-based
  CHECK(*std::max_element(nodes.begin(), nodes.end()) == 20);
  // boundary faces: z = 1 (tag 6) has the pentagon of the general cell
  CHECK(f.Exists("/boundaries/BC_6/quads"));
  CHECK(f.ReadInts("/boundaries/BC_6/nside_sizes") == std::vector<std::int64_t>{5});
  CHECK(!f.Exists("/boundaries/BC_1/triangles"));  // empty arrays are not written
  std::size_t total = 0;
  for (const std::string& b : f.Children("/boundaries")) {
    for (const char* id : {"triangles_id", "quads_id", "nside_id"}) {
      if (f.Exists("/boundaries/" + b + "/" + id)) total += f.Length("/boundaries/" + b + "/" + id);
    }
  }
  std::size_t boundary_faces = 0;
  for (std::int32_t cr : m.face_cr) boundary_faces += cr < 0;
  CHECK(total == boundary_faces);
}

TEST_CASE("Loci: DescribeVog with solutions: the range of each variable") {
  const TempDir dir("loci");
  const PolyMesh m = loci::HexBox(2, 2, 2);
  loci::WriteVog(dir / "box.vog", m);
  const VogGrid g = ReadVog(dir / "box.vog");
  const NodalGas gas = loci::LinearGas(m, 1e5);
  LociOutputOptions o;
  o.float64 = true;
  o.extra_scalars = {"k"};
  loci::WriteLociOutput(dir / "output", "box", "40", gas, 1e5, 2.5, o);
  const LociSolution s = ReadLociSolution(dir / "output", "box", "40", g.mesh.num_nodes());
  const std::string text = DescribeVog(g, {s});
  CAPTURE(text);
  CHECK(Has(text, "solution 40 (t = 2.5 s), 27 nodes"));
  CHECK(Has(text, "P   [99750, 101125] Pa"));   // 1e5 + 1000x - 250y + 125z on the unit cube
  CHECK(Has(text, "t   [299, 307] K"));
  CHECK(Has(text, "other variables (not read): k_sca"));
}

TEST_CASE("Loci: DescribeVog counts the nodes and cells a grid_iblank blanks") {
  const TempDir dir("loci");
  const PolyMesh m = loci::HexBox(2, 2, 2);  // 27 nodes, 8 cells; i >= 1: 18 nodes, the 4 cells of i = 1
  loci::WriteVog(dir / "box.vog", m);
  const VogGrid g = ReadVog(dir / "box.vog");
  LociOutputOptions o;
  o.iblank = BlankRightHalf(m);
  loci::WriteLociOutput(dir / "output", "box", "40", loci::LinearGas(m), 1e5, 2.5, o);
  const LociSolution s = ReadLociSolution(dir / "output", "box", "40", g.mesh.num_nodes());
  const std::string text = DescribeVog(g, {s});
  CAPTURE(text);
  CHECK(Has(text, "iblank " + s.iblank_file + ": 18 of 27 nodes >= 2, 4 of 8 cells blanked"));
  loci::WriteLociOutput(dir / "plain", "box", "40", loci::LinearGas(m), 1e5, 2.5);
  CHECK(!Has(DescribeVog(g, {ReadLociSolution(dir / "plain", "box", "40", g.mesh.num_nodes())}), "iblank"));
}

}  // namespace
}  // namespace dtraj::test
