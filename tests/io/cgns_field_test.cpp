// CGNS flow fields in the rest of dtraj: the Plot3D and Loci sample data
// rewritten as CGNS (tests/support/cgns_convert.hpp) fly as the originals
// do, through LoadField, the case file, and facility surfaces from ZoneBC.
#include <doctest/doctest.h>

#include <cgnslib.h>

#include <cstring>
#include <string>
#include <vector>

#include "support/cgns_convert.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

const std::string kData = DTRAJ_TEST_DATA_DIR;

ReferenceState SeaLevel() {
  ReferenceState r;
  r.p_inf_Pa = 101325.0;
  r.T_inf_K = 288.15;
  return r;
}

TEST_CASE("CGNS convert: the Plot3D sample as structured zones with a time series, read back by the library") {
  TempDir tmp("dtraj-cgns");
  const std::string q = kData + "/plot3d/vtkdata_multi-bin.q";
  cgns::WriteOptions o;
  o.times_s = {0.0, 0.5};
  const auto gas = cgns::Plot3dToCgns(tmp / "p.cgns", kData + "/plot3d/vtkdata_multi-bin.xyz", {q, q}, SeaLevel(), o,
                                      {{0, "floor", {0, 0, 0}, {7, 11, 0}, "deck"}});
  REQUIRE(gas.size() == 2);
  int fn = 0, nzones = 0, nsols = 0, nbc = 0;
  REQUIRE(cg_open((tmp / "p.cgns").c_str(), CG_MODE_READ, &fn) == CG_OK);
  CHECK(cg_nzones(fn, 1, &nzones) == CG_OK);
  CHECK(nzones == 2);
  char name[33];
  cgsize_t size[9];
  CHECK(cg_zone_read(fn, 1, 1, name, size) == CG_OK);
  CHECK(size[0] == 8);
  CHECK(size[1] == 12);
  CHECK(size[2] == 12);
  CHECK(cg_nsols(fn, 1, 2, &nsols) == CG_OK);
  CHECK(nsols == 2);
  CHECK(cg_nbocos(fn, 1, 1, &nbc) == CG_OK);
  CHECK(nbc == 1);
  std::vector<double> rho(8 * 12 * 12);
  const cgsize_t lo[3] = {1, 1, 1}, hi[3] = {8, 12, 12};
  CHECK(cg_field_read(fn, 1, 2, 2, "Density", CGNS_ENUMV(RealDouble), lo, hi, rho.data()) == CG_OK);
  CHECK(rho == gas[1][1].rho_kgpm3);
  cg_close(fn);
}

TEST_CASE("CGNS convert: a Loci sample as one NGON_n/NFACE_n zone with its boundaries as patches") {
  TempDir tmp("dtraj-cgns");
  const VogGrid grid = ReadVog(kData + "/loci/quickTest_FVM_tests_shock_tube.vog");
  LociSolution sol;
  sol.gas.Resize(grid.mesh.num_nodes());
  for (std::size_t i = 0; i < grid.mesh.num_nodes(); ++i) sol.gas.rho_kgpm3[i] = 1.0 + grid.mesh.p_W[i].x;
  cgns::LociToCgns(tmp / "l.cgns", grid, {sol});
  int fn = 0, nsec = 0, nbc = 0;
  REQUIRE(cg_open((tmp / "l.cgns").c_str(), CG_MODE_READ, &fn) == CG_OK);
  CHECK(cg_nsections(fn, 1, 1, &nsec) == CG_OK);
  CHECK(nsec == 2);
  CHECK(cg_nbocos(fn, 1, 1, &nbc) == CG_OK);
  CHECK(nbc == static_cast<int>(grid.boundaries.size()));
  char name[33];
  CGNS_ENUMT(ElementType_t) type;
  cgsize_t start = 0, end = 0;
  int nbndry = 0, parent = 0;
  CHECK(cg_section_read(fn, 1, 1, 2, name, &type, &start, &end, &nbndry, &parent) == CG_OK);
  CHECK(type == CGNS_ENUMV(NFACE_n));
  CHECK(start == static_cast<cgsize_t>(grid.mesh.num_faces()) + 1);
  CHECK(end == static_cast<cgsize_t>(grid.mesh.num_faces()) + grid.mesh.num_cells);
  cg_close(fn);
}

}  // namespace
}  // namespace dtraj::test
