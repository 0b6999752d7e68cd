// The CGNS reader (io/cgns_reader.hpp) on structured fixtures written with the
// CGNS library: node positions and the dimensional gas reproduced to
// round-off from every variable set, unit system and storage, rind planes,
// time series and moving grids, blanking, boundary patches, and one located
// error per kind of bad input.
#include "io/cgns_reader.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "geometry/gas_snapshots.hpp"
#include "geometry/structured_field.hpp"
#include "geometry/unstructured_field.hpp"
#include "io/cgns_file.hpp"
#include "support/cgns_structured_fixtures.hpp"
#include "support/cgns_unstructured_fixtures.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj {
namespace {

using test::CgStructured;
using test::CgVars;
using test::CgZone;
using test::LinearGas;

// |a - b| within `rel` of |b| (or of 1 near zero).
bool Near(double a, double b, double rel = 1e-12) { return std::abs(a - b) <= rel * std::max(1.0, std::abs(b)); }

// Every node of every zone has the fixture's position and gas (snapshot t).
void CheckZones(const CgnsField& f, const CgStructured& s, double rel = 1e-12) {
  REQUIRE(f.zones.size() == s.zones.size());
  for (std::size_t zi = 0; zi < s.zones.size(); ++zi) {
    const CgZone& z = s.zones[zi];
    const CgnsZone& cz = f.zones[zi];
    CHECK(cz.name == z.name);
    REQUIRE(cz.kind == CgnsZoneKind::kStructured);
    const StructuredBlock& b = cz.block;
    const int nk = s.cell_dim == 2 ? 1 : z.nk;
    REQUIRE(b.ni == z.ni);
    REQUIRE(b.nj == z.nj);
    REQUIRE(b.nk == nk);
    CHECK(b.planar == (s.cell_dim == 2));
    REQUIRE(cz.gas.size() == static_cast<std::size_t>(s.snapshots));
    for (int t = 0; t < s.snapshots; ++t) {
      const NodalGas& g = cz.gas[static_cast<std::size_t>(t)];
      int bad = 0;
      for (int k = 0; k < nk; ++k)
        for (int j = 0; j < z.nj; ++j)
          for (int i = 0; i < z.ni; ++i) {
            const std::size_t n = b.Index(i, j, k);
            const Vec3d p = z.Node(i, j, s.cell_dim == 2 ? 0 : k);
            const test::CgGas e = LinearGas(p, 0.5 * t);
            const bool ok = Near(b.p_W[n].x, p.x, rel) && Near(b.p_W[n].y, p.y, rel) && Near(b.p_W[n].z, p.z, rel) &&
                            Near(g.rho_kgpm3[n], e.rho, rel) && Near(g.vx_mps[n], e.vx, rel) && Near(g.vy_mps[n], e.vy, rel) &&
                            Near(g.vz_mps[n], s.cell_dim == 2 ? 0.0 : e.vz, rel) && Near(g.p_Pa[n], e.p, rel) &&
                            Near(g.T_K[n], e.T(), rel) && Near(g.a_mps[n], e.a(), rel);
            if (!ok && bad++ == 0)
              FAIL_CHECK("zone " << zi << " snapshot " << t << " node (" << i << "," << j << "," << k << "): rho " << g.rho_kgpm3[n]
                                 << " vs " << e.rho << ", p " << g.p_Pa[n] << " vs " << e.p << ", T " << g.T_K[n] << " vs "
                                 << e.T() << ", x " << b.p_W[n].x << " vs " << p.x);
          }
      CHECK(bad == 0);
    }
  }
}

CgStructured TwoZones() {
  CgStructured s;
  CgZone a, b;
  a.name = "left", b.name = "right";
  a.ni = 4, a.nj = 3, a.nk = 3;
  b.ni = 3, b.nj = 5, b.nk = 2;
  b.origin_m = {3, -1, 0.5};
  b.h_m = 0.5;
  s.zones = {a, b};
  return s;
}

TEST_CASE("cgns: a structured multi-zone file gives every node's position and dimensional gas") {
  test::TempDir dir("cgns_struct");
  CgStructured s = TwoZones();
  const std::string path = (dir / "two.cgns");
  test::WriteCgStructured(path, s);
  const CgnsField f = ReadCgns(path);
  CHECK(f.storage == "HDF5");
  CHECK(f.base == "Base");
  CHECK(f.cell_dim == 3);
  CHECK_FALSE(f.nondimensional);
  CHECK(f.zones[0].num_cells == 3 * 2 * 2);
  CheckZones(f, s);
  CHECK(f.times_s.empty());
  CHECK(f.zones[0].solution_names == std::vector<std::string>{"FlowSolution"});
  CHECK(f.warnings.empty());
  const std::string text = DescribeCgns(f);
  CHECK(text.find("zone 'right': structured 3 x 5 x 2") != std::string::npos);
  CHECK(text.find("density [kg/m^3]") != std::string::npos);
}

TEST_CASE("cgns: ADF storage reads the same as HDF5") {
  test::TempDir dir("cgns_adf");
  CgStructured s = TwoZones();
  test::WriteCgStructured((dir / "h.cgns"), s);
  s.storage = CG_FILE_ADF;
  test::WriteCgStructured((dir / "a.cgns"), s);
  const CgnsField h = ReadCgns((dir / "h.cgns")), a = ReadCgns((dir / "a.cgns"));
  CHECK(a.storage == "ADF");
  for (std::size_t z = 0; z < 2; ++z) {
    CHECK(a.zones[z].gas[0].rho_kgpm3 == h.zones[z].gas[0].rho_kgpm3);
    CHECK(a.zones[z].gas[0].p_Pa == h.zones[z].gas[0].p_Pa);
    CHECK(a.zones[z].block.p_W.size() == h.zones[z].block.p_W.size());
  }
}

TEST_CASE("cgns: momentum and stagnation energy give the primitive state; a 2D base is planar") {
  test::TempDir dir("cgns_cons");
  CgStructured s = TwoZones();
  s.vars = CgVars::kConservative;
  test::WriteCgStructured((dir / "c.cgns"), s);
  CheckZones(ReadCgns((dir / "c.cgns")), s, 1e-11);
  s.cell_dim = 2;
  s.zones[1].origin_m.z = 0;  // a 2D zone lies in z = 0
  test::WriteCgStructured((dir / "c2.cgns"), s);
  CheckZones(ReadCgns((dir / "c2.cgns")), s, 1e-11);
}

TEST_CASE("cgns: rind planes are skipped") {
  test::TempDir dir("cgns_rind");
  CgStructured s = TwoZones();
  s.rind = true;
  test::WriteCgStructured((dir / "r.cgns"), s);
  CheckZones(ReadCgns((dir / "r.cgns")), s);
}

TEST_CASE("cgns: DimensionalUnits in slug, foot and Rankine are converted to SI") {
  test::TempDir dir("cgns_units");
  CgStructured s = TwoZones();
  s.imperial = true;
  test::WriteCgStructured((dir / "u.cgns"), s);
  CheckZones(ReadCgns((dir / "u.cgns")), s, 1e-12);
}

TEST_CASE("cgns: nondimensional solutions are converted with the case's or the file's reference state") {
  test::TempDir dir("cgns_nd");
  const double p = 101325, T = 288.15;
  CgStructured s = TwoZones();
  s.nondimensional = true;
  s.rho_inf = p / (test::kCgR * T), s.a_inf = std::sqrt(test::kCgGamma * test::kCgR * T);
  test::WriteCgStructured((dir / "n.cgns"), s);
  CgnsOptions opt;
  opt.reference.p_inf_Pa = p, opt.reference.T_inf_K = T;
  opt.reference_given = true;
  const CgnsField f = ReadCgns((dir / "n.cgns"), opt);
  CHECK(f.nondimensional);
  CheckZones(f, s, 1e-12);
  // no reference anywhere: a clear error asking for one
  CHECK(test::Has(test::ErrorOf([&] { ReadCgns((dir / "n.cgns")); }), "give [field.reference]"));
  // a dimensional ReferenceState converts by itself
  s.dimensional_reference = true;
  test::WriteCgStructured((dir / "d.cgns"), s);
  CheckZones(ReadCgns((dir / "d.cgns")), s, 1e-12);
}

TEST_CASE("cgns: the free-stream check warns when the reference state does not fit the data") {
  test::TempDir dir("cgns_fs");
  CgStructured s;
  s.zones[0].h_m = 0.01;  // a small zone: the linear gas is about uniform, the free stream everywhere
  s.nondimensional = true;
  s.rho_inf = 1.2, s.a_inf = std::sqrt(test::kCgGamma * 1.0e5 / 1.2);
  s.mach = std::sqrt(10.0 * 10 + 2 * 2 + 1) / s.a_inf;  // the linear gas's speed at the origin
  test::WriteCgStructured((dir / "n.cgns"), s);
  CgnsOptions opt;
  opt.reference_given = true;
  opt.reference.p_inf_Pa = 1.0e5, opt.reference.rho_inf_kgpm3 = 1.2;
  const std::vector<std::string> none = ReadCgns((dir / "n.cgns"), opt).warnings;
  CHECK_MESSAGE(none.empty(), (none.empty() ? "" : none.front()));
  // the data normalised by another density than its ReferenceState says
  s.rho_inf = 2.4;
  test::WriteCgStructured((dir / "off.cgns"), s);
  const CgnsField f = ReadCgns((dir / "off.cgns"), opt);
  REQUIRE_FALSE(f.warnings.empty());
  CHECK(f.warnings.front().find("outer-node median density = 0.5") != std::string::npos);
}

TEST_CASE("cgns: a time series gives one snapshot per FlowSolutionPointers entry with its time") {
  test::TempDir dir("cgns_time");
  CgStructured s = TwoZones();
  s.snapshots = 3;
  test::WriteCgStructured((dir / "t.cgns"), s);
  const CgnsField f = ReadCgns((dir / "t.cgns"));
  CHECK(f.times_s == std::vector<double>{0, 0.5, 1.0});
  CHECK(f.zones[1].solution_names == std::vector<std::string>{"FlowSolution1", "FlowSolution2", "FlowSolution3"});
  CheckZones(f, s);
  // without pointers, as many vertex solutions as steps are the snapshots in order
  s.pointers = false;
  test::WriteCgStructured((dir / "np.cgns"), s);
  CheckZones(ReadCgns((dir / "np.cgns")), s);
}

TEST_CASE("cgns: GridCoordinatesPointers give the node positions of every snapshot") {
  test::TempDir dir("cgns_move");
  CgStructured s;
  s.snapshots = 2;
  s.move_dx_per_snapshot_m = 0.25;
  test::WriteCgStructured((dir / "m.cgns"), s);
  const CgnsField f = ReadCgns((dir / "m.cgns"));
  const CgnsZone& z = f.zones[0];
  REQUIRE(z.p_snapshots.size() == 2);
  for (std::size_t n = 0; n < z.num_nodes; ++n) {
    CHECK(z.p_snapshots[0][n].x == z.block.p_W[n].x);
    CHECK(z.p_snapshots[1][n].x == doctest::Approx(z.block.p_W[n].x + 0.25).epsilon(1e-14));
  }
}

TEST_CASE("cgns: an Iblank field and OversetHoles blank nodes (Plot3D's 0)") {
  test::TempDir dir("cgns_blank");
  CgStructured s;
  s.iblank_field = true, s.holes = true;
  test::WriteCgStructured((dir / "b.cgns"), s);
  const CgnsField f = ReadCgns((dir / "b.cgns"));
  const StructuredBlock& b = f.zones[0].block;
  REQUIRE(b.iblank.size() == b.num_nodes());
  CHECK(b.iblank[b.Index(0, 0, 0)] == 0);  // the Iblank field
  CHECK(b.iblank[b.Index(1, 1, 1)] == 0);  // the hole
  CHECK(std::count(b.iblank.begin(), b.iblank.end(), 0) == 2);
  CHECK(DescribeCgns(f).find("2 blanked nodes") != std::string::npos);
}

TEST_CASE("cgns: ZoneBC patches become node ranges on the block's faces, with their family") {
  test::TempDir dir("cgns_bc");
  CgStructured s;
  s.bcs = true;
  test::WriteCgStructured((dir / "bc.cgns"), s);
  const CgnsField f = ReadCgns((dir / "bc.cgns"));
  const CgZone& z = s.zones[0];
  const std::vector<CgnsBoundary>& bc = f.zones[0].boundaries;
  REQUIRE(bc.size() == 2);
  CHECK(bc[0].name == "ground");
  CHECK(bc[0].family == "Pad");
  CHECK(bc[0].type == "FamilySpecified");
  CHECK(bc[0].lo == std::array<int, 3>{0, 0, 0});
  CHECK(bc[0].hi == std::array<int, 3>{z.ni - 1, z.nj - 1, 0});
  CHECK(bc[0].num_faces == (z.ni - 1) * (z.nj - 1));
  // a face-centred patch: its faces' nodes
  CHECK(bc[1].name == "outflow");
  CHECK(bc[1].type == "BCOutflow");
  CHECK(bc[1].lo == std::array<int, 3>{z.ni - 1, 0, 0});
  CHECK(bc[1].hi == std::array<int, 3>{z.ni - 1, z.nj - 1, z.nk - 1});
  CHECK(bc[1].num_faces == (z.nj - 1) * (z.nk - 1));
}

TEST_CASE("cgns: a linear field is reproduced to round-off by the structured field built from the zones") {
  test::TempDir dir("cgns_lin");
  CgStructured s;
  s.zones[0].ni = 5, s.zones[0].nj = 4, s.zones[0].nk = 4;
  test::WriteCgStructured((dir / "l.cgns"), s);
  CgnsField f = ReadCgns((dir / "l.cgns"));
  GasSnapshots snaps;
  snaps.Add(0, f.zones[0].gas[0], 0, f.zones[0].num_nodes);
  const StructuredField field({f.zones[0].block}, std::move(snaps));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.01, 0.99);
  for (int n = 0; n < 50; ++n) {
    const Vec3d p{4 * u(rng), 3 * u(rng), 3 * u(rng)};
    FieldHint hint;
    GasSample g;
    REQUIRE(field.Sample(p, 0, &hint, &g));
    const test::CgGas e = LinearGas(p);
    CHECK(Near(g.rho_kgpm3, e.rho, 1e-13));
    CHECK(Near(g.p_Pa, e.p, 1e-13));
    CHECK(Near(g.v_air_W.x, e.vx, 1e-13));
    CHECK(Near(g.v_air_W.z, e.vz, 1e-13));
  }
}

TEST_CASE("cgns: unstructured zones (MIXED cells, NGON polyhedra) carry the gas, and a linear field is reproduced") {
  test::TempDir dir("cgns_unst");
  for (int kind = 0; kind < 2; ++kind) {
    CAPTURE(kind);
    const std::string path = dir / (kind == 0 ? "mixed.cgns" : "ngon.cgns");
    if (kind == 0) test::WriteMixedMesh(path, true);
    else test::WriteNgonMesh(path);
    test::AddLinearCgSolution(path);
    const CgnsField f = ReadCgns(path);
    REQUIRE(f.zones.size() == 1);
    const CgnsZone& z = f.zones[0];
    CHECK(z.kind == CgnsZoneKind::kUnstructured);
    CHECK(z.num_cells == (kind == 0 ? 4 : 2));
    REQUIRE(z.gas.size() == 1);
    for (std::size_t i = 0; i < z.num_nodes; ++i) {
      const test::CgGas e = LinearGas(z.mesh.p_W[i]);
      CHECK(z.gas[0].rho_kgpm3[i] == e.rho);
      CHECK(Near(z.gas[0].T_K[i], e.T()));
      CHECK(Near(z.gas[0].a_mps[i], e.a()));
    }
    CHECK(DescribeCgns(f).find("unstructured") != std::string::npos);
    GasSnapshots snaps;
    snaps.Add(0, z.gas[0], 0, z.num_nodes);
    PolyMesh mesh = z.mesh;
    const UnstructuredField field(std::move(mesh), std::move(snaps));
    std::mt19937_64 rng(11);
    int served = 0;
    const Box3 box = field.bounds();
    std::uniform_real_distribution<double> u(0, 1);
    for (int n = 0; n < 200; ++n) {
      const Vec3d p{box.lo.x + (box.hi.x - box.lo.x) * u(rng), box.lo.y + (box.hi.y - box.lo.y) * u(rng),
                    box.lo.z + (box.hi.z - box.lo.z) * u(rng)};
      FieldHint hint;
      GasSample g;
      if (!field.Sample(p, 0, &hint, &g)) continue;
      ++served;
      const test::CgGas e = LinearGas(p);
      CHECK(Near(g.rho_kgpm3, e.rho, 1e-13));
      CHECK(Near(g.p_Pa, e.p, 1e-13));
      CHECK(Near(g.v_air_W.y, e.vy, 1e-13));
    }
    CHECK(served > 20);
  }
}

TEST_CASE("cgns: an unstructured patch naming more ids than the zone has is refused before anything is allocated") {
  test::TempDir dir("cgns_unst_huge");
  const std::string path = dir / "mixed.cgns";
  test::WriteMixedMesh(path, true);
  test::AddLinearCgSolution(path);
  {
    test::CgnsWriter w(path, CG_FILE_HDF5, CG_MODE_MODIFY);
    int BC = 0;
    const cgsize_t range[2] = {1, cgsize_t{1} << 30};
    test::CgOk(cg_boco_write(w.fn(), 1, 1, "huge", CGNS_ENUMV(BCWall), CGNS_ENUMV(PointRange), 2, range, &BC));
    test::CgOk(cg_boco_gridlocation_write(w.fn(), 1, 1, BC, CGNS_ENUMV(FaceCenter)));
  }
  const std::string e = test::ErrorOf([&] { ReadCgns(path); });
  CHECK(test::Has(e, "BC 'huge': PointRange 1..1073741824 leaves the zone's ids 1.."));
}

TEST_CASE("cgns: an Iblank on an unstructured zone blanks its nodes in Loci's convention") {
  test::TempDir dir("cgns_unst_blank");
  const std::string path = dir / "mixed.cgns";
  test::WriteMixedMesh(path, false);
  test::AddLinearCgSolution(path, true);
  const CgnsField f = ReadCgns(path);
  const std::vector<std::uint8_t>& ib = f.zones[0].node_iblank;
  REQUIRE(ib.size() == f.zones[0].num_nodes);
  CHECK(ib[0] == kLociBlankedIblank);
  CHECK(std::count(ib.begin(), ib.end(), 0) == static_cast<std::ptrdiff_t>(ib.size()) - 1);
}

TEST_CASE("cgns: a left-handed zone (every index running against its axis) serves the linear field too") {
  test::TempDir dir("cgns_left");
  CgStructured s;
  s.zones[0].ni = 4, s.zones[0].nj = 4, s.zones[0].nk = 3;
  s.zones[0].origin_m = {3, 3, 2};
  s.zones[0].h_m = -1;  // i, j, k toward -x, -y, -z: a left-handed index system
  test::WriteCgStructured((dir / "left.cgns"), s);
  CgnsField f = ReadCgns((dir / "left.cgns"));
  CheckZones(f, s);
  GasSnapshots snaps;
  snaps.Add(0, f.zones[0].gas[0], 0, f.zones[0].num_nodes);
  const StructuredField field({f.zones[0].block}, std::move(snaps));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.01, 0.99);
  for (int n = 0; n < 30; ++n) {
    const Vec3d p{3 * u(rng), 3 * u(rng), 2 * u(rng)};
    FieldHint hint;
    GasSample g;
    REQUIRE(field.Sample(p, 0, &hint, &g));
    CHECK(Near(g.p_Pa, LinearGas(p).p, 1e-13));
  }
}

TEST_CASE("cgns: cell-centred solutions are refused, or skipped with a warning beside vertex ones") {
  test::TempDir dir("cgns_cc");
  CgStructured s;
  s.cell_centred = true;
  test::WriteCgStructured((dir / "cc.cgns"), s);
  CHECK(test::Has(test::ErrorOf([&] { ReadCgns((dir / "cc.cgns")); }), "CellCenter and none at Vertex"));
  s.cell_centred = false, s.extra_cell_solution = true;
  test::WriteCgStructured((dir / "both.cgns"), s);
  const CgnsField f = ReadCgns((dir / "both.cgns"));
  REQUIRE(f.warnings.size() == 1);
  CHECK(f.warnings[0].find("CellData: a solution at CellCenter is not read") != std::string::npos);
}

TEST_CASE("cgns: the field read in the child process comes back whole; short or long bytes are refused") {
  test::TempDir dir("cgns_bytes");
  CgStructured s = TwoZones();
  s.snapshots = 2, s.bcs = true, s.iblank_field = true, s.move_dx_per_snapshot_m = 0.5;
  test::WriteCgStructured((dir / "s.cgns"), s);
  const CgnsField f = ReadCgns((dir / "s.cgns"));
  const std::string bytes = cgns::ToBytes(f);
  CHECK(cgns::ToBytes(cgns::FromBytes(bytes)) == bytes);
  const CgnsField back = cgns::FromBytes(bytes);
  CHECK(back.zones[1].gas[1].p_Pa == f.zones[1].gas[1].p_Pa);
  CHECK(back.zones[0].boundaries[0].family == "Pad");
  CHECK(back.zones[0].p_snapshots.size() == 2);
  for (std::size_t cut : {std::size_t{0}, std::size_t{7}, bytes.size() / 2, bytes.size() - 1})
    CHECK_THROWS_AS(cgns::FromBytes(bytes.substr(0, cut)), std::runtime_error);
  CHECK_THROWS_AS(cgns::FromBytes(bytes + "x"), std::runtime_error);
}

TEST_CASE("cgns: bad input gives one located error") {
  test::TempDir dir("cgns_bad");
  const std::string good = (dir / "good.cgns");
  test::WriteCgStructured(good, CgStructured{});
  CHECK(test::Has(test::ErrorOf([&] { ReadCgns((dir / "missing.cgns")); }), "missing.cgns: cannot open"));
  {
    std::ofstream((dir / "text.cgns")) << "not a CGNS file\n";
  }
  CHECK(test::Has(test::ErrorOf([&] { ReadCgns((dir / "text.cgns")); }), "text.cgns: not a CGNS file"));
  // truncated or overwritten, in both storages: an error, never a crash
  CgStructured adf;
  adf.storage = CG_FILE_ADF;
  test::WriteCgStructured((dir / "good.adf.cgns"), adf);
  // (the sanitizer build reads in-process, where what the libraries do with damaged bytes is
  // what ASan reports: there only the HDF5 file's truncations, which HDF5 refuses cleanly)
  const bool isolated = cgns::ReadsInChildProcess();
  std::vector<std::string> sources{good};
  if (isolated) sources.push_back(dir / "good.adf.cgns");
  for (const std::string& source : sources) {
    std::ifstream in(source, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const CgnsField whole = ReadCgns(source);
    for (std::size_t cut : {std::size_t{100}, bytes.size() / 3, bytes.size() / 2, bytes.size() - 200}) {
      const std::string t = (dir / "trunc.cgns");
      std::ofstream(t, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(cut));
      try {
        // ADF's last block may be free space: a cut there loses nothing, and the data must be whole
        const CgnsField f = ReadCgns(t);
        CHECK(f.zones[0].gas[0].p_Pa == whole.zones[0].gas[0].p_Pa);
        CHECK(cut > bytes.size() / 2);
      } catch (const InputError&) {
      }
    }
    for (std::size_t at = 64; isolated && at + 16 < bytes.size(); at += bytes.size() / 7) {
      std::string damaged = bytes;
      for (std::size_t k = at; k < at + 16; ++k) damaged[k] = static_cast<char>(0xA5);
      const std::string t = (dir / "damaged.cgns");
      std::ofstream(t, std::ios::binary) << damaged;
      try {
        (void)ReadCgns(t);  // damage where only values lie may still read
      } catch (const InputError&) {
      }
    }
  }
  CgStructured nan;
  nan.nan_at_node0 = true;
  test::WriteCgStructured((dir / "nan.cgns"), nan);
  CHECK(test::Has(test::ErrorOf([&] { ReadCgns((dir / "nan.cgns")); }), "zone 'Zone1'/FlowSolution: node 1: density nan"));
  // a solution without a pressure or energy
  {
    test::CgnsWriter w((dir / "nop.cgns"));
    int B = 0, Z = 0, C = 0, S = 0, F = 0;
    test::CgOk(cg_base_write(w.fn(), "Base", 3, 3, &B));
    const cgsize_t size[9] = {2, 2, 2, 1, 1, 1, 0, 0, 0};
    test::CgOk(cg_zone_write(w.fn(), B, "Z", size, CGNS_ENUMV(Structured), &Z));
    const double x[8] = {0, 1, 0, 1, 0, 1, 0, 1}, y[8] = {0, 0, 1, 1, 0, 0, 1, 1}, zz[8] = {0, 0, 0, 0, 1, 1, 1, 1};
    test::CgOk(cg_coord_write(w.fn(), B, Z, CGNS_ENUMV(RealDouble), "CoordinateX", x, &C));
    test::CgOk(cg_coord_write(w.fn(), B, Z, CGNS_ENUMV(RealDouble), "CoordinateY", y, &C));
    test::CgOk(cg_coord_write(w.fn(), B, Z, CGNS_ENUMV(RealDouble), "CoordinateZ", zz, &C));
    test::CgOk(cg_sol_write(w.fn(), B, Z, "Flow", CGNS_ENUMV(Vertex), &S));
    const double one[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    test::CgOk(cg_field_write(w.fn(), B, Z, S, CGNS_ENUMV(RealDouble), "Density", one, &F));
    test::CgOk(cg_field_write(w.fn(), B, Z, S, CGNS_ENUMV(RealDouble), "VelocityX", one, &F));
    test::CgOk(cg_field_write(w.fn(), B, Z, S, CGNS_ENUMV(RealDouble), "VelocityY", one, &F));
  }
  CHECK(test::Has(test::ErrorOf([&] { ReadCgns((dir / "nop.cgns")); }), "zone 'Z'/Flow: no VelocityZ or MomentumZ"));
  {
    test::CgnsWriter w((dir / "nop.cgns"), CG_FILE_HDF5, CG_MODE_MODIFY);
    int F = 0;
    const double one[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    test::CgOk(cg_field_write(w.fn(), 1, 1, 1, CGNS_ENUMV(RealDouble), "VelocityZ", one, &F));
  }
  CHECK(test::Has(test::ErrorOf([&] { ReadCgns((dir / "nop.cgns")); }), "zone 'Z'/Flow: no Pressure, EnergyStagnationDensity or Temperature"));
  // a zone without CoordinateY
  {
    test::CgnsWriter w((dir / "noy.cgns"));
    int B = 0, Z = 0, C = 0;
    test::CgOk(cg_base_write(w.fn(), "Base", 3, 3, &B));
    const cgsize_t size[9] = {2, 2, 2, 1, 1, 1, 0, 0, 0};
    test::CgOk(cg_zone_write(w.fn(), B, "Z", size, CGNS_ENUMV(Structured), &Z));
    const double x[8] = {0, 1, 0, 1, 0, 1, 0, 1};
    test::CgOk(cg_coord_write(w.fn(), B, Z, CGNS_ENUMV(RealDouble), "CoordinateX", x, &C));
    test::CgOk(cg_coord_write(w.fn(), B, Z, CGNS_ENUMV(RealDouble), "CoordinateZ", x, &C));
  }
  CHECK(test::Has(test::ErrorOf([&] { ReadCgns((dir / "noy.cgns")); }), "zone 'Z'/GridCoordinates: no CoordinateY"));
  // a surface base
  {
    test::CgnsWriter w((dir / "surf.cgns"));
    int B = 0;
    test::CgOk(cg_base_write(w.fn(), "Surf", 2, 3, &B));
  }
  CHECK(test::Has(test::ErrorOf([&] { ReadCgns((dir / "surf.cgns")); }), "is a surface, not a flow field"));
  CHECK(IsCgnsFile(good));
  CHECK_FALSE(IsCgnsFile((dir / "text.cgns")));
}

}  // namespace
}  // namespace dtraj
