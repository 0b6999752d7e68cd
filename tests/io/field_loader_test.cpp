// Flow fields built from files as a case names them (io/field_loader): the
// whole chain reader -> dimensional state -> world placement -> field, and
// trajectories flown through it.
#include "io/field_loader.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "geometry/unstructured_field.hpp"
#include "io/loci_reader.hpp"
#include "kernel/trajectory.hpp"
#include "support/errors.hpp"
#include "support/grids.hpp"
#include "support/loci_fixture.hpp"
#include "support/models.hpp"
#include "support/plot3d_fixture.hpp"
#include "support/temp_dir.hpp"

namespace dtraj {
namespace {

constexpr double kGamma = 1.4, kR = 287.05;

// Sea-level-like reference state, self-consistent (p = rho R T, a^2 = gamma R T).
struct Reference {
  double p = 101325, T = 288.15;
  double rho() const { return p / (kR * T); }
  double a() const { return std::sqrt(kGamma * kR * T); }
  ReferenceState State() const {
    ReferenceState r;
    r.p_inf_Pa = p;
    r.T_inf_K = T;
    return r;
  }
};

// Nondimensional Q (a-infinity scaling, docs/field_formats.md §1.5) of a dimensional state.
Plot3dQBlock ToQ(const StructuredBlock& b, const NodalGas& g, const Reference& ref, double time = 0) {
  Plot3dQBlock q;
  q.ni = b.ni, q.nj = b.nj, q.nk = b.nk;
  q.nvar = 5;
  q.time = time;
  const std::size_t n = b.num_nodes();
  q.q.resize(5 * n);
  const double rho_inf = ref.rho(), a_inf = ref.a();
  for (std::size_t i = 0; i < n; ++i) {
    const double r = g.rho_kgpm3[i] / rho_inf;
    const Vec3d V{g.vx_mps[i] / a_inf, g.vy_mps[i] / a_inf, g.vz_mps[i] / a_inf};
    const double p_star = g.p_Pa[i] / (rho_inf * a_inf * a_inf);
    q.q[i] = r;
    q.q[n + i] = r * V.x;
    q.q[2 * n + i] = r * V.y;
    q.q[3 * n + i] = r * V.z;
    q.q[4 * n + i] = p_star / (kGamma - 1) + 0.5 * r * Dot(V, V);
  }
  return q;
}

// A gas state consistent with the reference gas law at every node.
NodalGas UniformAirGas(std::size_t n, const Reference& ref, const Vec3d& wind) {
  return test::UniformGas(n, ref.rho(), ref.p, ref.T, ref.a(), wind);
}

// The same flight in uniform air with a constant wind (`field` = nullptr), or
// through a field that carries that air and wind (outside it: no wind).
SimulationModel UniformModel(const Reference& ref, const Vec3d& wind, double t_max_s, const FlowField* field) {
  SimulationModel m = test::BaseModel({0, 0, -kStandardGravity}, 1e-3, t_max_s);
  m.env.uniform.rho_kgpm3 = ref.rho();
  m.env.uniform.p_Pa = ref.p;
  m.env.uniform.T_K = ref.T;
  m.env.uniform.a_mps = ref.a();
  m.env.wind.kind = field ? WindKind::kNone : WindKind::kConstant;
  m.env.wind.v_ref_W = wind;
  m.env.field = field;
  m.tables.Add(test::TumblingBodyAero());
  return m;
}

// Largest difference of the final states of two flights of one body.
double FlightDifference(const SimulationModel& a, const SimulationModel& b, const BodyInit& init) {
  const TrajectoryResult ra = SimulateTrajectory(a, init), rb = SimulateTrajectory(b, init);
  REQUIRE(ra.status == rb.status);
  double err = 0;
  for (int i = 0; i < BodyState<double>::kSize; ++i) err = std::max(err, std::abs(ra.lane.x.s[i] - rb.lane.x.s[i]));
  return err;
}

test::P3dFormat Fortran64() {
  test::P3dFormat f;
  f.real_bytes = 8;
  return f;
}

TEST_CASE("field loader: a trajectory through a uniform field read from Plot3D equals the run in the uniform air") {
  test::TempDir dir("dtraj-field");
  const Reference ref;
  const Vec3d wind{12, -4, 1.5};
  // Grid units of 0.5 m, the grid origin at (-20, -20, 0) m: a 60 x 60 x 80 m box.
  StructuredBlock b = test::DistortedBlock(13, 13, 17, 10.0, {0, 0, 0}, 60.0);
  const NodalGas g = UniformAirGas(b.num_nodes(), ref, wind);
  dir.Write("uniform.xyz", test::WriteP3dGrid({b}, Fortran64(), false));
  dir.Write("uniform.q", test::WriteP3dQ({ToQ(b, g, ref)}, Fortran64()));
  FieldSpec spec;
  spec.grid = dir / "uniform.xyz";
  spec.solutions = {dir / "uniform.q"};
  spec.reference = ref.State();
  spec.length_unit_m = 0.5;
  spec.origin_W = {-20, -20, 0};
  const LoadedField field = LoadField(spec);
  REQUIRE(field.field);

  const SimulationModel analytic = UniformModel(ref, wind, 2.0, nullptr);
  const SimulationModel cfd = UniformModel(ref, wind, 2.0, field.field.get());

  const BodyParams<double> p = MakeBodyParams(1.5, test::Diag(0.002, 0.006, 0.007), 0.02, 0.2, {0, 0, 0}, 0, NAN);
  const BodyInit init = test::MakeBody(p, {0, 0, 40}, {20, 5, 10}, Normalized(Quatd{1, 0.2, -0.3, 0.1}), {3, -2, 4});
  const double err = FlightDifference(analytic, cfd, init);
  // The field returns the uniform state to round-off (weights sum to 1 +- 1e-16).
  std::printf("uniform Plot3D field vs uniform air after 2 s: max state difference %.2e\n", err);
  CHECK(err < 1e-9);
}

TEST_CASE("field loader: Plot3D is placed by length unit and origin, converted, and interpolated in time") {
  test::TempDir dir("dtraj-field");
  const Reference ref;
  const test::LinearGas lin;
  StructuredBlock b = test::DistortedBlock(9, 9, 9, 0.25);
  // the linear state in world coordinates x_W = origin + 2 x_grid
  const Vec3d origin{100, -50, 3};
  std::vector<Vec3d> x_W;
  for (const Vec3d& x : b.p_W) x_W.push_back(origin + x * 2.0);
  NodalGas g0 = lin.At(x_W), g1 = g0;
  for (double& v : g1.vx_mps) v += 40.0;
  dir.Write("f.xyz", test::WriteP3dGrid({b}, Fortran64(), false));
  dir.Write("f0.q", test::WriteP3dQ({ToQ(b, g0, ref, 0.0)}, Fortran64()));
  dir.Write("f1.q", test::WriteP3dQ({ToQ(b, g1, ref, 0.5)}, Fortran64()));
  FieldSpec spec;
  spec.grid = dir / "f.xyz";
  spec.solutions = {dir / "f0.q", dir / "f1.q"};
  spec.reference = ref.State();
  spec.length_unit_m = 2.0;
  spec.origin_W = origin;
  const LoadedField field = LoadField(spec);  // times from the Q headers: 0 and 0.5 s
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.1, 1.9);
  FieldHint h;
  double err = 0;
  for (int n = 0; n < 500; ++n) {
    const Vec3d x = origin + test::Distort(u(rng), u(rng), u(rng)) * 2.0;
    GasSample s0, s;
    REQUIRE(field.field->Sample(x, 0.0, &h, &s0));
    REQUIRE(field.field->Sample(x, 0.125, &h, &s));
    // T and a follow from p and rho (the gas law), so only rho, p and v are linear
    const Vec3d v = lin.V(x);
    err = std::max({err, std::abs(s0.rho_kgpm3 - lin.Rho(x)), std::abs(s0.p_Pa - lin.P(x)) / lin.p0,
                    std::abs(s0.v_air_W.x - v.x), std::abs(s0.v_air_W.y - v.y), std::abs(s0.v_air_W.z - v.z)});
    err = std::max(err, std::abs(s.v_air_W.x - (v.x + 10.0)));
  }
  std::printf("Plot3D linear field, placed and converted: max error %.2e\n", err);
  CHECK(err < 1e-9);

  SUBCASE("the user's times replace the headers'; their count must match") {
    spec.times_s = {1.0};
    CHECK_THROWS_WITH_AS(LoadField(spec), doctest::Contains("field.times has 1 entries for 2 Q files"), InputError);
  }
}

TEST_CASE("field loader: a .p3d series whose grid files move rigidly moves the field; a warped one is refused") {
  // two snapshots 2 s apart: the second grid file is the first shifted by
  // 2 U and turned 0.2 rad about z; the same gas on both (carried by the grid)
  test::TempDir dir("dtraj-field");
  const Reference ref;
  const test::LinearGas lin;
  const StructuredBlock b = test::DistortedBlock(9, 9, 9, 0.25);
  const Vec3d U{15, 4, -2};
  auto place = [&](const Vec3d& x, double t) { return ToMatrix(AxisAngle({0, 0, 1}, 0.1 * t)) * x + t * U; };
  StructuredBlock moved = b, warped = b;
  for (Vec3d& p : moved.p_W) p = place(p, 2.0);
  for (Vec3d& p : warped.p_W) p = place(p, 2.0) + Vec3d{0, 0, 1e-3 * p.x * p.x};
  const NodalGas g = lin.At(b.p_W);
  dir.Write("g0.xyz", test::WriteP3dGrid({b}, Fortran64(), false));
  dir.Write("g1.xyz", test::WriteP3dGrid({moved}, Fortran64(), false));
  dir.Write("g2.xyz", test::WriteP3dGrid({warped}, Fortran64(), false));
  dir.Write("f.q", test::WriteP3dQ({ToQ(b, g, ref, 0.0)}, Fortran64()));
  auto meta = [&](const char* second) {
    return dir.Write("series.p3d", std::string("{\"filenames\": [ {\"time\": 0.0, \"xyz\": \"g0.xyz\", \"q\": \"f.q\"},"
                                               " {\"time\": 2.0, \"xyz\": \"") + second + "\", \"q\": \"f.q\"} ] }");
  };
  FieldSpec spec;
  spec.meta = meta("g1.xyz");
  spec.reference = ref.State();
  const LoadedField field = LoadField(spec);
  REQUIRE(field.motion);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(0.2, 1.8);
  double err = 0;
  for (int n = 0; n < 300; ++n) {
    const double t = 2.0 * u(rng) / 1.8;
    const Vec3d x = test::Distort(u(rng), u(rng), u(rng));
    FieldHint h;
    GasSample s;
    REQUIRE(field.field->Sample(place(x, t), t, &h, &s));
    err = std::max({err, std::abs(s.rho_kgpm3 - lin.Rho(x)), std::abs(s.p_Pa - lin.P(x)) / lin.p0});
  }
  std::printf("Plot3D grid series moving rigidly: max error %.2e\n", err);
  CHECK(err < 1e-9);
  spec.meta = meta("g2.xyz");
  const std::string e = test::ErrorOf([&] { LoadField(spec); });
  CHECK(test::Has(e, "g2.xyz"));
  CHECK(test::Has(e, "not rigidly"));
}

TEST_CASE("field loader: motion_blocks moves one Plot3D block over the fixed others") {
  // block 1: a 20 m box of still air; block 2: a 4 m box of moving air inside
  // it at first, rising at 10 m/s from t = 0
  test::TempDir dir("dtraj-field");
  const Reference ref;
  const StructuredBlock pad = test::DistortedBlock(9, 9, 9, 2.5, {0, 0, 0}, 0.2);
  const StructuredBlock jet = test::DistortedBlock(5, 5, 5, 1.0, {8, 8, 2}, 0.2);
  const NodalGas still = UniformAirGas(pad.num_nodes(), ref, {0, 0, 0});
  const NodalGas wind = UniformAirGas(jet.num_nodes(), ref, {30, 0, 0});
  dir.Write("two.xyz", test::WriteP3dGrid({pad, jet}, Fortran64(), false));
  dir.Write("two.q", test::WriteP3dQ({ToQ(pad, still, ref), ToQ(jet, wind, ref)}, Fortran64()));
  FieldSpec spec;
  spec.grid = dir / "two.xyz";
  spec.solutions = {dir / "two.q"};
  spec.reference = ref.State();
  spec.motion = 0;
  spec.motion_blocks = {1};
  const std::vector<Motion> motions = {Motion::Table("rise", {0.0, 1.0}, {{0, 0, 0}, {0, 0, 10}},
                                                     {test::kIdentity, test::kIdentity}, {{0, 0, 10}, {0, 0, 10}})};
  const LoadedField field = LoadField(spec, motions);
  REQUIRE(field.motion);
  auto wind_x = [&](const Vec3d& p, double t) {
    FieldHint h;
    GasSample g;
    REQUIRE(field.field->Sample(p, t, &h, &g));
    return g.v_air_W.x;
  };
  CHECK(wind_x({10, 10, 4}, 0.0) == doctest::Approx(30.0));  // in the jet block at its start
  CHECK(wind_x({10, 10, 4}, 1.0) == doctest::Approx(0.0));   // it has risen 10 m: the fixed pad serves
  CHECK(wind_x({10, 10, 14}, 1.0) == doctest::Approx(30.0));  // the jet block, 10 m up
  CHECK(wind_x({3, 3, 3}, 1.0) == doctest::Approx(0.0));
  spec.motion_blocks = {2};
  CHECK(test::Has(test::ErrorOf([&] { LoadField(spec, motions); }), "field.motion_blocks: block 3 of 2"));
}

TEST_CASE("field loader: a linear field on the real mixed tet/prism/pyramid Loci grid is interpolated exactly") {
  test::TempDir dir("dtraj-field");
  const std::string vog = std::string(DTRAJ_TEST_DATA_DIR) + "/loci/quickTest_FVM_tests_fixedMass.vog";
  const VogGrid grid = ReadVog(vog);
  const test::LinearGas lin;
  test::loci::LociOutputOptions o;
  o.float64 = true;
  test::loci::WriteLociOutput(dir / "output", "fixedMass", "100", lin.At(grid.mesh.p_W), 101325.0, 0.01, o);
  FieldSpec spec;
  spec.format = FieldFormat::kLoci;
  spec.grid = vog;
  spec.output_dir = dir / "output";
  spec.case_name = "fixedMass";
  const LoadedField field = LoadField(spec);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);  // the grid is the unit cube
  FieldHint h;
  double err = 0;
  int served = 0;
  for (int n = 0; n < 3000; ++n) {
    const Vec3d x{u(rng), u(rng), u(rng)};
    GasSample s;
    if (!field.field->Sample(x, 0.01, &h, &s)) continue;
    ++served;
    err = std::max(err, lin.Error(s, x));
  }
  std::printf("Loci fixedMass linear field: %d of 3000 served, max error %.2e\n", served, err);
  CHECK(served == 3000);
  CHECK(err < 1e-9);
}

TEST_CASE("field loader: a Loci grid that moves rigidly between iterations moves the field; a stretched one is refused") {
  // three iterations 1 s apart: the grid shifts at U and turns about z at w;
  // the gas is the same linear function of the grid's own coordinates
  test::TempDir dir("dtraj-field");
  const PolyMesh mesh = test::loci::HexBox(4, 4, 4);
  test::loci::WriteVog(dir / "box.vog", mesh);
  const test::LinearGas lin;
  const Vec3d U{20, -5, 8};
  const double w = 0.1;
  auto place = [&](const Vec3d& x, double t) { return ToMatrix(AxisAngle({0, 0, 1}, w * t)) * x + t * U; };
  for (int it = 0; it < 3; ++it) {
    test::loci::LociOutputOptions o;
    o.float64 = true;
    for (const Vec3d& x : mesh.p_W) o.grid_pos.push_back(place(x, it));
    test::loci::WriteLociOutput(dir / "output", "box", std::to_string(it), lin.At(mesh.p_W), 101325.0, it, o);
  }
  FieldSpec spec;
  spec.format = FieldFormat::kLoci;
  spec.grid = dir / "box.vog";
  spec.output_dir = dir / "output";
  const LoadedField field = LoadField(spec);
  REQUIRE(field.motion);
  CHECK(test::Has(field.summary, "moving with motion 'field grid'"));
  // between the snapshots the fitted table interpolates the motion exactly
  // (linear shift, constant turn rate); velocities are absolute, in grid axes
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.1, 0.9);
  double err = 0;
  for (int n = 0; n < 500; ++n) {
    const double t = 2.0 * u(rng);
    const Vec3d x{u(rng), u(rng), u(rng)};
    FieldHint h;
    GasSample g;
    REQUIRE(field.field->Sample(place(x, t), t, &h, &g));
    g.v_air_W = RotateInv(ToMatrix(AxisAngle({0, 0, 1}, w * t)), g.v_air_W);  // back to grid axes
    err = std::max(err, lin.Error(g, x));
  }
  std::printf("Loci grid moving rigidly between iterations: largest error %.2e\n", err);
  CHECK(err < 1e-9);

  // a grid that stretches is not a rigid motion: refused, naming the file
  test::loci::LociOutputOptions o;
  o.float64 = true;
  for (const Vec3d& x : mesh.p_W) o.grid_pos.push_back(place(x, 2) * 1.01);
  test::loci::WriteLociOutput(dir / "output", "box", "2", lin.At(mesh.p_W), 101325.0, 2, o);
  const std::string e = test::ErrorOf([&] { LoadField(spec); });
  CHECK(test::Has(e, test::loci::LociOutputPath(dir / "output", "grid_pos", "2", "box")));
  CHECK(test::Has(e, "not rigidly"));
}

TEST_CASE("field loader: a trajectory through a uniform Loci field equals the run in the uniform air") {
  test::TempDir dir("dtraj-field");
  const Reference ref;
  const Vec3d wind{-6, 3, 0.5};
  const PolyMesh mesh = test::MixedMesh(6, 10.0, false, 30.0);  // a 60 m box of every cell shape
  test::loci::WriteVog(dir / "box.vog", mesh);
  test::loci::LociOutputOptions o;
  o.float64 = true;
  test::loci::WriteLociOutput(dir / "output", "box", "0", UniformAirGas(mesh.num_nodes(), ref, wind), ref.p, 0.0, o);
  FieldSpec spec;
  spec.format = FieldFormat::kLoci;
  spec.grid = dir / "box.vog";
  spec.output_dir = dir / "output";
  spec.origin_W = {-30, -30, 0};
  const LoadedField field = LoadField(spec);

  const SimulationModel analytic = UniformModel(ref, wind, 1.5, nullptr);
  const SimulationModel cfd = UniformModel(ref, wind, 1.5, field.field.get());
  const BodyParams<double> p = MakeBodyParams(1.5, test::Diag(0.002, 0.006, 0.007), 0.02, 0.2, {0, 0, 0}, 0, NAN);
  const BodyInit init = test::MakeBody(p, {0, 0, 30}, {15, -5, 8}, Normalized(Quatd{1, -0.2, 0.3, 0.1}), {-3, 2, 4});
  const double err = FlightDifference(analytic, cfd, init);
  std::printf("uniform Loci field vs uniform air after 1.5 s: max state difference %.2e\n", err);
  CHECK(err < 1e-9);
}

TEST_CASE("field loader: a Loci grid_iblank blanks its cells in every snapshot; one that changes is refused") {
  test::TempDir dir("dtraj-field");
  const PolyMesh mesh = test::loci::HexBox(2, 1, 1);  // cells [0, 0.5] and [0.5, 1] in x
  test::loci::WriteVog(dir / "box.vog", mesh);
  test::loci::LociOutputOptions o;
  o.iblank.resize(mesh.num_nodes());
  for (std::size_t i = 0; i < mesh.num_nodes(); ++i)
    o.iblank[i] = static_cast<std::uint8_t>(mesh.p_W[i].x > 0.25 ? 2 : 0);  // blanks cell 1
  const NodalGas gas = test::loci::LinearGas(mesh);
  const std::string out = dir / "output";
  test::loci::WriteLociOutput(out, "box", "1", gas, 1e5, 0.0, o);
  test::loci::WriteLociOutput(out, "box", "2", gas, 1e5, 1.0, o);
  FieldSpec spec;
  spec.format = FieldFormat::kLoci;
  spec.grid = dir / "box.vog";
  spec.output_dir = out;
  {
    const LoadedField field = LoadField(spec);
    CAPTURE(field.summary);
    CHECK(field.summary.find("2 cells (1 blanked by " + test::loci::LociOutputPath(out, "grid_iblank", "1", "box") +
                             ")") != std::string::npos);
    for (const double t : {0.0, 0.5, 1.0}) {
      FieldHint h;
      GasSample g;
      CHECK(field.field->Sample({0.25, 0.5, 0.5}, t, &h, &g));
      CHECK_FALSE(field.field->Sample({0.75, 0.5, 0.5}, t, &h, &g));  // from the live cell's hint
      FieldHint none;
      CHECK_FALSE(field.field->Sample({0.75, 0.5, 0.5}, t, &none, &g));  // by the search
    }
  }
  const std::string second = test::loci::LociOutputPath(out, "grid_iblank", "2", "box");
  SUBCASE("the second iteration blanks other nodes") {
    std::vector<std::uint8_t> moved = o.iblank;
    moved[0] = 2;
    test::loci::WriteByteStore(second, "iblank", moved);
    const std::string e = test::ErrorOf([&] { LoadField(spec); });
    CAPTURE(e);
    CHECK(test::Has(e, second + ": the iblank differs between iterations (iteration 2's differs from iteration 1's); "
                                "a moving overset assembly is not supported"));
  }
  SUBCASE("only the second iteration has a grid_iblank") {
    std::filesystem::remove(test::loci::LociOutputPath(out, "grid_iblank", "1", "box"));
    const std::string e = test::ErrorOf([&] { LoadField(spec); });
    CAPTURE(e);
    CHECK(test::Has(e, second + ": the iblank differs between iterations (iteration 1 has no grid_iblank file, "
                                "iteration 2 has)"));
  }
  SUBCASE("the second iteration has no grid_iblank") {
    std::filesystem::remove(second);
    const std::string e = test::ErrorOf([&] { LoadField(spec); });
    CAPTURE(e);
    CHECK(test::Has(e, test::loci::LociOutputPath(out, "grid_iblank", "1", "box") +
                           ": the iblank differs between iterations (iteration 2 has no grid_iblank file"));
  }
}

}  // namespace
}  // namespace dtraj
