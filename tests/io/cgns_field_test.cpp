// CGNS flow fields in the rest of dtraj: the Plot3D and Loci sample data
// rewritten as CGNS (tests/support/cgns_convert.hpp) fly as the originals
// do, through LoadField, the case file, and facility surfaces from ZoneBC.
#include <doctest/doctest.h>

#include <cgnslib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "geometry/surface_from_grid.hpp"
#include "io/case_reader.hpp"
#include "io/facility_loader.hpp"
#include "io/field_loader.hpp"
#include "kernel/ensemble.hpp"
#include "support/cgns_convert.hpp"
#include "support/cgns_structured_fixtures.hpp"
#include "support/errors.hpp"
#include "support/grids.hpp"
#include "support/loci_fixture.hpp"
#include "support/models.hpp"
#include "support/plot3d_fixture.hpp"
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

// --- the sample data flown both ways ------------------------------------------------------

bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// `n` tumbling bodies about `centre` (+- `half`), velocities up to `speed`;
// vz scaled by `vz` (a thin grid keeps its bodies in its slab).
std::vector<BodyInit> Bodies(int n, const Vec3d& centre, const Vec3d& half, double speed, double vz = 1.0) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const BodyParams<double> p = MakeBodyParams(1.0, Diag(0.002, 0.006, 0.007), 0.02, 0.2, {0.01, 0, 0}, 0, NAN);
  std::vector<BodyInit> out;
  for (int i = 0; i < n; ++i)
    out.push_back(MakeBody(p, {centre.x + half.x * u(rng), centre.y + half.y * u(rng), centre.z + half.z * u(rng)},
                           {speed * u(rng), speed * u(rng), vz * speed * u(rng)},
                           Normalized(Quatd{u(rng), u(rng), u(rng), 1.0}), {4 * u(rng), 4 * u(rng), 4 * u(rng)}));
  return out;
}

EnsembleResult Fly(const FlowField& field, const std::vector<BodyInit>& bodies, double t_max_s, bool batch) {
  SimulationModel m = BaseModel({0, 0, -kStandardGravity}, 1e-3, t_max_s);
  m.tables.Add(TumblingBodyAero());
  m.env.field = &field;
  m.integrator.method = Method::kDormandPrince54;
  m.integrator.steps_per_cell = 2.0;
  SetTolerances(&m, 1e-8);
  const ListSampleSource src(bodies);
  EnsembleOptions opt;
  opt.threads = 2;
  return batch ? RunEnsemble(m, src, opt) : RunEnsembleScalar(m, src);
}

// Every body's end state, time and step count bit for bit alike; returns how
// many bodies flew to the time limit and ended inside `field` (in it all along).
int CheckSameFlights(const EnsembleResult& a, const EnsembleResult& b, const FlowField& field) {
  REQUIRE(a.outcomes.size() == b.outcomes.size());
  int through = 0;
  for (std::size_t k = 0; k < a.outcomes.size(); ++k) {
    const SampleOutcome &x = a.outcomes[k], &y = b.outcomes[k];
    CAPTURE(k);
    CHECK(x.status == y.status);
    CHECK(Same(x.t_s, y.t_s));
    CHECK(Same(x.steps, y.steps));
    for (int i = 0; i < BodyState<double>::kSize; ++i) CHECK(Same(x.x.s[i], y.x.s[i]));
    FieldHint hint;
    GasSample g;
    through += x.status == LaneStatus::kTimeLimit && field.Sample(x.x.p_W(), x.t_s, &hint, &g);
  }
  return through;
}

// The sample's Q with the momentum scaled by `f`: a second snapshot that differs.
std::string ScaledQ(const TempDir& tmp, const std::string& grid_path, const std::string& q_path, double f) {
  const Plot3dGrid g = ReadPlot3dGrid(grid_path);
  Plot3dSolution s = ReadPlot3dSolution(q_path, g);
  for (Plot3dQBlock& b : s.blocks)
    for (std::size_t i = b.num_points(); i < 4 * b.num_points(); ++i) b.q[i] *= f;
  P3dFormat fmt;
  fmt.encoding = g.layout.encoding;
  fmt.order = g.layout.byte_order;
  fmt.marker_bytes = g.layout.marker_bytes;
  fmt.multi = g.layout.multi;
  fmt.ndim = g.layout.ndim;
  fmt.real_bytes = s.layout.real_bytes;
  return tmp.Write("scaled.q", WriteP3dQ(s.blocks, fmt));
}

TEST_CASE("CGNS field: the Plot3D sample converted to CGNS flies as the Plot3D files do, bit for bit") {
  TempDir tmp("dtraj-cgns");
  const std::string xyz = kData + "/plot3d/vtkdata_multi-bin.xyz", q = kData + "/plot3d/vtkdata_multi-bin.q";
  const std::string q2 = ScaledQ(tmp, xyz, q, 0.7);
  cgns::WriteOptions o;
  o.times_s = {0.0, 0.2};
  cgns::Plot3dToCgns(tmp / "multi.cgns", xyz, {q, q2}, SeaLevel(), o);
  FieldSpec plot3d;
  plot3d.grid = xyz;
  plot3d.solutions = {q, q2};
  plot3d.times_s = o.times_s;
  plot3d.reference = SeaLevel();
  plot3d.length_unit_m = 10;
  plot3d.origin_W = {1, 2, 3};
  FieldSpec cg = plot3d;
  cg.format = FieldFormat::kCgns;
  cg.grid = tmp / "multi.cgns";
  cg.solutions.clear();
  cg.times_s.clear();  // from BaseIterativeData
  cg.reference_given = false;
  const LoadedField a = LoadField(plot3d), b = LoadField(cg);
  INFO(b.summary);
  CHECK(b.summary.find("2 structured zone(s), 1694 cells, 2 snapshot(s)") != std::string::npos);
  // (the grid: x [-78, 144] y [0, 83] z [0, 57] m at 10 m per grid unit; Mach 3 inside)
  const std::vector<BodyInit> bodies = Bodies(24, {21, 42, 33}, {15, 20, 15}, 20);
  for (bool batch : {false, true}) {
    CAPTURE(batch);
    const int through = CheckSameFlights(Fly(*a.field, bodies, 0.12, batch), Fly(*b.field, bodies, 0.12, batch), *a.field);
    CHECK(through >= 12);
  }
}

// The quickTest cylinder's real extract output (P, t, u at every node) as a
// Loci output/ directory of two iterations (the second with 0.8 of the velocity).
void WriteCylinderOutput(const std::string& dir, const VogGrid& grid) {
  std::ifstream in(kData + "/loci/quickTest_ref_cylinder.dat");
  NodalGas g;
  g.Resize(grid.mesh.num_nodes());
  for (std::size_t i = 0; i < g.size(); ++i) {
    double P = 0, T = 0, u = 0;
    REQUIRE(static_cast<bool>(in >> P >> T >> u));
    g.p_Pa[i] = P, g.T_K[i] = T, g.rho_kgpm3[i] = P / (287.05 * T), g.a_mps[i] = std::sqrt(1.4 * 287.05 * T);
    g.vx_mps[i] = u, g.vy_mps[i] = 0.1 * u, g.vz_mps[i] = 0;
  }
  loci::LociOutputOptions o;
  o.float64 = true;
  loci::WriteLociOutput(dir, "cylinder", "10", g, 101325, 0.0, o);
  for (auto* v : {&g.vx_mps, &g.vy_mps})
    for (double& x : *v) x *= 0.8;
  o.ncycle = 20;
  loci::WriteLociOutput(dir, "cylinder", "20", g, 101325, 0.25, o);
}

TEST_CASE("CGNS field: the Loci cylinder sample converted to CGNS (NGON_n/NFACE_n) flies as the Loci files do, bit for bit") {
  TempDir tmp("dtraj-cgns");
  const std::string vog = kData + "/loci/quickTest_FVM_tests_cylinder.vog";
  const VogGrid grid = ReadVog(vog);
  WriteCylinderOutput(tmp / "output", grid);
  std::vector<LociSolution> sols;
  for (const std::string& it : ListLociIterations(tmp / "output", "cylinder"))
    sols.push_back(ReadLociSolution(tmp / "output", "cylinder", it, grid.mesh.num_nodes()));
  REQUIRE(sols.size() == 2);
  cgns::WriteOptions o;
  o.times_s = {sols[0].time_s, sols[1].time_s};
  cgns::LociToCgns(tmp / "cylinder.cgns", grid, sols, o);
  FieldSpec loci;
  loci.format = FieldFormat::kLoci;
  loci.grid = vog;
  loci.output_dir = tmp / "output";
  loci.case_name = "cylinder";
  loci.length_unit_m = 10;  // 100 x 50 x 4 m
  FieldSpec cg;
  cg.format = FieldFormat::kCgns;
  cg.grid = tmp / "cylinder.cgns";
  cg.length_unit_m = 10;
  const LoadedField a = LoadField(loci), b = LoadField(cg);
  INFO(b.summary);
  CHECK(b.summary.find("1 unstructured zone(s), 3200 cells, 2 snapshot(s)") != std::string::npos);
  const std::vector<BodyInit> bodies = Bodies(24, {0, 25, 2}, {30, 15, 1}, 10, 0.0);
  for (bool batch : {false, true}) {
    CAPTURE(batch);
    const int through = CheckSameFlights(Fly(*a.field, bodies, 0.25, batch), Fly(*b.field, bodies, 0.25, batch), *a.field);
    CHECK(through >= 12);
  }
}

// --- uniform fields -------------------------------------------------------------------------

constexpr double kRho = 101325.0 / (287.05 * 288.15);
const double kA = std::sqrt(1.4 * 287.05 * 288.15);

SimulationModel UniformModel(const Vec3d& wind, const FlowField* field) {
  SimulationModel m = BaseModel({0, 0, -kStandardGravity}, 1e-3, 1.5);
  m.env.uniform.rho_kgpm3 = kRho;
  m.env.uniform.p_Pa = 101325.0;
  m.env.uniform.T_K = 288.15;
  m.env.uniform.a_mps = kA;
  m.env.wind.kind = field ? WindKind::kNone : WindKind::kConstant;
  m.env.wind.v_ref_W = wind;
  m.env.field = field;
  m.tables.Add(TumblingBodyAero());
  return m;
}

double FlightDifference(const FlowField& field, const Vec3d& wind, const BodyInit& init) {
  const TrajectoryResult ra = SimulateTrajectory(UniformModel(wind, nullptr), init);
  const TrajectoryResult rb = SimulateTrajectory(UniformModel(wind, &field), init);
  REQUIRE(ra.status == rb.status);
  double err = 0;
  for (int i = 0; i < BodyState<double>::kSize; ++i) err = std::max(err, std::abs(ra.lane.x.s[i] - rb.lane.x.s[i]));
  return err;
}

TEST_CASE("CGNS field: a body through a uniform CGNS field equals uniform air (structured and NGON, HDF5 and ADF)") {
  TempDir tmp("dtraj-cgns");
  const Vec3d wind{12, -4, 1.5};
  const BodyParams<double> p = MakeBodyParams(1.5, Diag(0.002, 0.006, 0.007), 0.02, 0.2, {0, 0, 0}, 0, NAN);
  const BodyInit init = MakeBody(p, {0, 0, 30}, {20, 5, 10}, Normalized(Quatd{1, 0.2, -0.3, 0.1}), {3, -2, 4});
  const StructuredBlock block = DistortedBlock(13, 13, 17, 10.0, {0, 0, 0}, 60.0);  // 120 x 120 x 160 grid units
  const PolyMesh mesh = MixedMesh(6, 10.0, false, 30.0);                             // 60 grid units
  for (int type : {CG_FILE_HDF5, CG_FILE_ADF}) {
    CAPTURE(type);
    cgns::WriteOptions o;
    o.file_type = type;
    cgns::WriteStructured(tmp / "s.cgns", {block}, {{UniformGas(block.num_nodes(), kRho, 101325, 288.15, kA, wind)}}, o);
    cgns::WritePoly(tmp / "u.cgns", mesh, {UniformGas(mesh.num_nodes(), kRho, 101325, 288.15, kA, wind)}, o);
    FieldSpec s;
    s.format = FieldFormat::kCgns;
    s.grid = tmp / "s.cgns";
    s.length_unit_m = 0.5;
    s.origin_W = {-20, -20, 0};
    FieldSpec u = s;
    u.grid = tmp / "u.cgns";
    u.length_unit_m = 2.0;  // a 120 m box: the flight stays inside
    u.origin_W = {-60, -60, 0};
    for (const FieldSpec& spec : {s, u}) {
      CAPTURE(spec.grid);
      const LoadedField f = LoadField(spec);
      const double err = FlightDifference(*f.field, wind, init);
      std::printf("uniform CGNS field (%s) vs uniform air after 1.5 s: max state difference %.2e\n", f.summary.c_str(), err);
      CHECK(err < 1e-9);  // the weights sum to 1 to round-off, as for Plot3D and Loci
    }
  }
}

TEST_CASE("CGNS field: GridCoordinatesPointers that shift the grid rigidly move the field with the fitted motion") {
  TempDir tmp("dtraj-cgns");
  CgStructured spec;
  spec.snapshots = 3;                  // at 0, 0.5 and 1 s
  spec.move_dx_per_snapshot_m = 5.0;   // the grid's x + 5 m per snapshot
  WriteCgStructured(tmp / "moving.cgns", spec);
  FieldSpec f;
  f.format = FieldFormat::kCgns;
  f.grid = tmp / "moving.cgns";
  f.origin_W = {100, 0, 0};
  const LoadedField field = LoadField(f);
  INFO(field.summary);
  REQUIRE(field.motion);
  CHECK(field.summary.find("moving with motion") != std::string::npos);
  const Vec3d at0 = field.motion->At(0.0).p_W, at1 = field.motion->At(1.0).p_W;
  CHECK(at1.x - at0.x == doctest::Approx(10.0).epsilon(1e-12));
  CHECK(std::abs(at1.y - at0.y) < 1e-12);
  CHECK(std::abs(at1.z - at0.z) < 1e-12);
  // a grid fixed in the case's motion as well is refused: it moves by itself
  f.motion = 0;
  CHECK(Has(ErrorOf([&] { LoadField(f, {Motion::Table("m", {0.0, 1.0}, {Vec3d{0, 0, 0}, Vec3d{1, 0, 0}},
                                                         {Quatd{1, 0, 0, 0}, Quatd{1, 0, 0, 0}})}); }),
            "moves between snapshots by itself"));
  // a grid that deforms between snapshots is refused: dtraj moves a grid only as a rigid body
  spec.stretch_per_snapshot = 0.01;
  WriteCgStructured(tmp / "deforming.cgns", spec);
  FieldSpec d;
  d.format = FieldFormat::kCgns;
  d.grid = tmp / "deforming.cgns";
  const std::string e = ErrorOf([&] { LoadField(d); });
  CHECK(Has(e, "deforming.cgns"));
  CHECK(Has(e, "not rigidly"));
}

// --- zones of both kinds, the case file, surfaces -------------------------------------------

TEST_CASE("CGNS field: structured and unstructured zones in one file serve points from both, structured first") {
  TempDir tmp("dtraj-cgns");
  // a structured box over [0, 20]^3 and an NGON box over [30, 50] x [0, 20]^2, each with its own uniform state
  const StructuredBlock block = DistortedBlock(5, 5, 5, 5.0, {0, 0, 0}, 10.0);
  const PolyMesh mesh = loci::HexBox(3, 3, 3, {30, 0, 0}, {50, 20, 20});
  const NodalGas gs = UniformGas(block.num_nodes(), 1.0, 9e4, 300, 347, {1, 0, 0});
  const NodalGas gu = UniformGas(mesh.num_nodes(), 1.1, 9.5e4, 301, 348, {0, 2, 0});
  cgns::WriteZones(tmp / "both.cgns", {block}, {{gs}}, {{"poly", mesh, {gu}, {}, {}}});
  FieldSpec spec;
  spec.format = FieldFormat::kCgns;
  spec.grid = tmp / "both.cgns";
  const LoadedField f = LoadField(spec);
  INFO(f.summary);
  CHECK(f.summary.find("1 structured zone(s)") != std::string::npos);
  CHECK(f.summary.find("1 unstructured zone(s)") != std::string::npos);
  FieldHint h1, h2;
  GasSample a, b;
  REQUIRE(f.field->Sample({10, 10, 10}, 0, &h1, &a));
  REQUIRE(f.field->Sample({40, 10, 10}, 0, &h2, &b));
  CHECK(a.rho_kgpm3 == doctest::Approx(1.0).epsilon(1e-14));
  CHECK(b.rho_kgpm3 == doctest::Approx(1.1).epsilon(1e-14));
  CHECK(b.v_air_W.y == doctest::Approx(2.0).epsilon(1e-14));
}

// A case flying the default example's sphere through the given [field] and [[surfaces]].
std::string FieldCase(const std::string& rest) {
  return "name = \"cgns\"\n[debris]\nname = \"ball\"\naero = \"" + std::string(DTRAJ_SOURCE_DIR) +
         "/examples/default/sphere.aero\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n"
         "[integrator]\nmethod = \"rk4_doubling\"\ndt = 1e-3\n[end]\nt_max = 0.5\nground = false\n"
         "[initial]\nposition = [20.0, 40.0, 30.0]\nvelocity = [0, 0, 0]\n" + rest;
}

TEST_CASE("CGNS field: format = \"cgns\" in a case file, its walls by ZoneBC name and by family; located errors") {
  TempDir tmp("dtraj-cgns");
  const std::string xyz = kData + "/plot3d/vtkdata_multi-bin.xyz", q = kData + "/plot3d/vtkdata_multi-bin.q";
  // block 1's k = 0 face (the floor) by name; block 2's k = 0 face and block 1's i = last face in family "deck"
  cgns::Plot3dToCgns(tmp / "multi.cgns", xyz, {q}, SeaLevel(), {},
                     {{0, "floor", {0, 0, 0}, {7, 11, 0}, ""},
                      {1, "floor2", {0, 0, 0}, {7, 11, 0}, "deck"},
                      {0, "end", {7, 0, 0}, {7, 11, 11}, "deck"}});
  const std::string field = "[field]\nformat = \"cgns\"\ngrid = \"multi.cgns\"\nlength_unit = 10.0\norigin = [1, 2, 3]\n";
  const std::string surfaces = "[[surfaces]]\nname = \"floor\"\ngrid_boundary = \"floor\"\n"
                               "[[surfaces]]\nname = \"deck\"\ngrid_boundary = \"deck\"\n"
                               "[[surfaces]]\nname = \"wall\"\ngrid_wall = { block = 1, axis = \"i\", index = -1 }\n";
  const Scenario sc = ParseScenario(FieldCase(field + surfaces), tmp / "case.toml");
  REQUIRE(sc.field);
  REQUIRE(sc.facility);
  const Plot3dGrid grid = ReadPlot3dGrid(xyz);
  auto placed = [](TriangleMesh m) {
    for (Vec3d& v : m.vertices) v = Vec3d{1, 2, 3} + v * 10.0;
    return m;
  };
  auto same = [](const TriangleMesh& a, const TriangleMesh& b) {
    if (a.triangles != b.triangles || a.vertices.size() != b.vertices.size()) return false;
    for (std::size_t i = 0; i < a.vertices.size(); ++i)
      if (!(a.vertices[i].x == b.vertices[i].x && a.vertices[i].y == b.vertices[i].y && a.vertices[i].z == b.vertices[i].z))
        return false;
    return true;
  };
  const std::vector<TriangleMesh>& s = sc.facility->surfaces();
  REQUIRE(s.size() == 3);
  // the patch on the block's k = 0 face is that grid_wall of the Plot3D grid: same triangles, outward normals
  CHECK(same(s[0], placed(Plot3dWall(grid.blocks[0], 'k', 0, "floor"))));
  // the family holds two patches of two zones, in file order
  TriangleMesh deck = placed(Plot3dWall(grid.blocks[0], 'i', 7, "deck"));
  const TriangleMesh floor2 = placed(Plot3dWall(grid.blocks[1], 'k', 0, "deck"));
  CHECK(s[1].triangles.size() == deck.triangles.size() + floor2.triangles.size());
  CHECK(s[1].vertices.size() == deck.vertices.size() + floor2.vertices.size());
  CHECK(same(s[2], placed(Plot3dWall(grid.blocks[0], 'i', 7, "wall"))));
  CHECK(s[0].name == "floor");

  // without format, the grid is detected as CGNS; a Plot3D grid still needs its format named
  const std::string detected = "[field]\ngrid = \"multi.cgns\"\nlength_unit = 10.0\norigin = [1, 2, 3]\n";
  const Scenario sd = ParseScenario(FieldCase(detected), tmp / "case.toml");
  REQUIRE(sd.field);
  REQUIRE(sd.field_spec);
  CHECK(sd.field_spec->format == FieldFormat::kCgns);
  const std::string p3d = ErrorOf([&] {
    ParseScenario(FieldCase("[field]\ngrid = \"" + xyz + "\"\nsolutions = [\"" + q + "\"]\n"), tmp / "p3d.toml");
  });
  CHECK(Has(p3d, "p3d.toml:"));
  CHECK(Has(p3d, "format"));

  // Plot3D-only reference keys are refused, not ignored
  const std::string box = ErrorOf([&] {
    ParseScenario(FieldCase(field + "[field.reference]\npressure = 1e5\ntemperature = 300.0\n"
                                    "freestream_box = [[0, 0, 0], [1, 1, 1]]\n"),
                  tmp / "box.toml");
  });
  CHECK(Has(box, "box.toml:"));
  CHECK(Has(box, "field.reference.freestream_box is not used with format = \"cgns\""));

  // errors name the case file's line
  CHECK(Has(ErrorOf([&] { ParseScenario(FieldCase(field + "solutions = [\"multi.cgns\"]\n"), tmp / "bad.toml"); }),
            "bad.toml:"));
  CHECK(Has(ErrorOf([&] { ParseScenario(FieldCase(field + "solutions = [\"multi.cgns\"]\n"), tmp / "bad.toml"); }),
            "format = \"cgns\""));
  const std::string none = ErrorOf([&] {
    ParseScenario(FieldCase(field + "[[surfaces]]\nname = \"x\"\ngrid_boundary = \"roof\"\n"), tmp / "bad.toml");
  });
  CHECK(Has(none, "bad.toml:"));
  CHECK(Has(none, "no ZoneBC patch or family 'roof'"));
  CHECK(Has(none, "floor2 (family deck)"));
}

// Triangles as a sorted list, each rotated to start at its smallest vertex (orientation kept).
std::vector<std::array<std::int32_t, 3>> Oriented(std::vector<std::array<std::int32_t, 3>> t) {
  for (auto& a : t)
    while (a[0] > a[1] || a[0] > a[2]) a = {a[1], a[2], a[0]};
  std::sort(t.begin(), t.end());
  return t;
}

TEST_CASE("CGNS field: a Loci boundary as a CGNS FaceCenter patch is the same facility surface as the .vog's") {
  TempDir tmp("dtraj-cgns");
  const std::string vog = kData + "/loci/flowPsi_oversetPiston_piston.vog";
  const VogGrid grid = ReadVog(vog);
  LociSolution sol;
  sol.gas = UniformGas(grid.mesh.num_nodes(), 1.2, 101325, 294, 343.7, {0, 0, 0});
  cgns::LociToCgns(tmp / "piston.cgns", grid, {sol});
  FieldSpec loci, cg;
  loci.format = FieldFormat::kLoci;
  loci.grid = vog;
  cg.format = FieldFormat::kCgns;
  cg.grid = tmp / "piston.cgns";
  for (const VogBoundary& b : grid.boundaries) {
    if (b.num_faces == 0) continue;
    CAPTURE(b.name);
    SurfaceSpec spec;
    spec.name = b.name;
    spec.source = SurfaceSource::kLociBoundary;
    spec.boundary = b.name;
    const LoadedFacility a = LoadFacility({spec}, &loci), c = LoadFacility({spec}, &cg);
    REQUIRE(a.facility->surfaces().size() == 1);
    REQUIRE(c.facility->surfaces().size() == 1);
    const TriangleMesh &x = a.facility->surfaces()[0], &y = c.facility->surfaces()[0];
    // the same triangles, each with its orientation, in another order (the reader builds the
    // faces from the cells, not in the .vog's face order)
    CHECK(Oriented(x.triangles) == Oriented(y.triangles));
    REQUIRE(x.vertices.size() == y.vertices.size());
    bool equal = true;
    for (std::size_t i = 0; i < x.vertices.size(); ++i)
      equal = equal && x.vertices[i].x == y.vertices[i].x && x.vertices[i].y == y.vertices[i].y &&
              x.vertices[i].z == y.vertices[i].z;
    CHECK(equal);
  }
}

}  // namespace
}  // namespace dtraj::test
