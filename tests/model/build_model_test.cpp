// BuildModel (model/scenario.hpp): a Scenario filled in code is validated and
// resolved as a case file is. The silent traps of a model built in code
// (zero tolerances, a full inertia tensor on the diagonal fast path, a
// singular inertia) are refused or defaulted as documented, every refusal
// names the field, and a scenario built in code flies bit for bit like the
// equivalent case file.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "io/aero_db_io.hpp"
#include "io/case_reader.hpp"
#include "kernel/aero_sphere.hpp"
#include "kernel/trajectory.hpp"
#include "model/sample_source.hpp"
#include "model/scenario.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

AeroDatabase Ball() { return MakeSphereDatabase({0.0, 2.0}, {0.47, 0.9}, kPi * 0.05 * 0.05, 0.1, 30, 45, "model test"); }

Mat3d Diagonal(double a, double b, double c) { return {{a, 0, 0, 0, b, 0, 0, 0, c}}; }

// One ball dropped from 20 m: the smallest valid scenario.
Scenario Drop() {
  Scenario s;
  s.name = "drop";
  s.databases.push_back(Ball());
  DebrisClass d;
  d.name = "ball";
  d.mass_kg = 0.5;
  d.I_B = Diagonal(5e-4, 5e-4, 5e-4);
  s.debris.push_back(d);
  Release r;
  r.id = "r1";
  r.position_W = {0, 0, 20};
  s.releases.push_back(r);
  return s;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void CheckSameState(const BodyState<double>& a, const BodyState<double>& b) {
  for (int i = 0; i < BodyState<double>::kSize; ++i) CHECK(SameBits(a.s[i], b.s[i]));
}

TEST_CASE("model: the smallest scenario builds with the documented defaults") {
  Scenario s = Drop();
  s.debris[0].cm_offset_B_m = {0.01, -0.02, 0.0};
  const Case c = BuildModel(s);
  // tolerances: 1e-6 for every component (the kernel's IntegratorSettings would hold zeros)
  for (int i = 0; i < BodyState<double>::kSize; ++i) {
    CHECK(c.model.integrator.tol.abs[i] == 1e-6);
    CHECK(c.model.integrator.tol.rel[i] == 1e-6);
  }
  // S and L from the table; one length for every axis
  const BodyParams<double>& p = c.releases[0].init.params;
  CHECK(p.ref_area_m2 == Ball().ref_area_m2);
  CHECK(p.ref_length_m == 0.1);
  CHECK_FALSE(c.model.dynamics.aero.axis_lengths);
  // the CM transfer sign: BodyParams holds the reference point seen from the CM
  CHECK(p.p_BcmRef_B.x == -0.01);
  CHECK(p.p_BcmRef_B.y == 0.02);
  CHECK(std::isnan(p.cd_3dof));  // -CX(0, 0, M) of the table
  CHECK(c.model.dynamics.inertia_diagonal);
  CHECK(c.output.history_samples == 1);  // every release of a plain case
  CHECK(c.output.dir == "out/drop");
  CHECK(c.model.env.field == nullptr);
  CHECK(c.model.env.surfaces == nullptr);
}

TEST_CASE("model: a zero absolute tolerance is refused, a zero relative one allowed") {
  Scenario s = Drop();
  s.integrator.method = Method::kDormandPrince54;
  s.integrator.abs_tol.position = 0.0;
  CHECK(ErrorOf([&] { BuildModel(s); }) == "integrator.abs_tol.position: expected a number > 0, got 0");
  s.integrator.abs_tol.position = 1e-8;
  s.integrator.rel_tol = {0, 0, 0, 0};
  const Case c = BuildModel(s);
  CHECK(c.model.integrator.tol.abs[BodyState<double>::kPos] == 1e-8);
  CHECK(c.model.integrator.tol.rel[BodyState<double>::kRate] == 0.0);
  s.integrator.rel_tol.rate = -1e-9;
  CHECK(ErrorOf([&] { BuildModel(s); }) == "integrator.rel_tol.rate: expected a number >= 0, got -1e-09");
  s.integrator.rel_tol.rate = 0;
  s.integrator.dt_min_s = 2.0;
  CHECK(ErrorOf([&] { BuildModel(s); }) == "integrator.dt_min: expected dt_min <= dt_max, got dt_min = 2 and dt_max = 1");
}

TEST_CASE("model: a full inertia tensor turns the diagonal fast path off, wherever it can fly") {
  Scenario s = Drop();
  CHECK(BuildModel(s).model.dynamics.inertia_diagonal);
  s.debris[0].I_B = {{5e-4, 1e-5, 0, 1e-5, 6e-4, 0, 0, 0, 7e-4}};
  CHECK_FALSE(BuildModel(s).model.dynamics.inertia_diagonal);
  // a release's own tensor (a release CSV's columns)
  s = Drop();
  s.releases[0].I_B = Mat3d{{5e-4, 0, 2e-5, 0, 6e-4, 0, 2e-5, 0, 7e-4}};
  CHECK_FALSE(BuildModel(s).model.dynamics.inertia_diagonal);
  // a class that only the dispersions draw
  s = Drop();
  DebrisClass full = s.debris[0];
  full.name = "tumbler";
  full.I_B = {{1e-3, 0, 0, 0, 2e-3, 3e-5, 0, 3e-5, 2.5e-3}};
  s.debris.push_back(full);
  s.monte_carlo = {true, 10, 1};
  s.dispersions.debris_classes = {0, 1};
  s.dispersions.debris_cumulative = {1, 2};
  CHECK_FALSE(BuildModel(s).model.dynamics.inertia_diagonal);
}

TEST_CASE("model: a singular, asymmetric or unphysical inertia is refused, naming the field") {
  Scenario s = Drop();
  s.debris[0].I_B = Diagonal(1e-3, 1e-3, 0.0);
  const std::string singular = ErrorOf([&] { BuildModel(s); });
  CHECK(singular.rfind("debris[1].inertia: the inertia tensor is not positive definite (principal moments 0, ", 0) == 0);
  s.debris[0].I_B = {{1e-3, 1e-4, 0, 0, 1e-3, 0, 0, 0, 1e-3}};
  CHECK(ErrorOf([&] { BuildModel(s); }) == "debris[1].inertia: the inertia tensor is not symmetric (I[1][2] = 1e-04 but I[2][1] = 0)");
  s.debris[0].I_B = Diagonal(1e-3, 1e-3, 3e-3);
  CHECK(Has(ErrorOf([&] { BuildModel(s); }), "debris[1].inertia: the inertia tensor violates the triangle inequality"));
  s = Drop();
  s.releases[0].I_B = Diagonal(1e-3, -1e-3, 1e-3);
  CHECK(Has(ErrorOf([&] { BuildModel(s); }), "releases[1].inertia: the inertia tensor is not positive definite"));
}

TEST_CASE("model: per-axis lengths, tables, the environment and releases are checked") {
  Scenario s = Drop();
  s.debris[0].ref_lengths_m = Vec3d{0.2, 0.1, 0.2};
  Case c = BuildModel(s);
  CHECK(c.model.dynamics.aero.axis_lengths);
  CHECK(c.releases[0].init.params.ref_lengths_B.x == 0.2);
  CHECK(c.debris[0].ref_length_m == 0.1);  // L: the pitch length
  s.releases[0].ref_length_m = 0.3;
  CHECK(ErrorOf([&] { BuildModel(s); }) ==
        "releases[1].ref_length: debris class 'ball' has per-axis ref_lengths, which one length cannot override");

  s = Drop();
  s.databases[0].statics[kCX].constant = false;
  s.databases[0].statics[kCX].table = {1.0, 2.0};
  CHECK(Has(ErrorOf([&] { BuildModel(s); }), "databases[1]: aero database 'sphere': CX table has 2 values, the grid has "));
  s = Drop();
  s.debris[0].aero = 1;
  CHECK(ErrorOf([&] { BuildModel(s); }) == "debris[1].aero: expected an index into the 1 aero databases, got 1");

  s = Drop();
  s.env.earth.on = true;  // the Earth model is made by BuildModel, not set by hand
  CHECK(Has(ErrorOf([&] { BuildModel(s); }), "env.earth: set Scenario::earth"));
  s = Drop();
  s.releases[0].position_W = {0, 0, -1};
  CHECK(ErrorOf([&] { BuildModel(s); }) == "releases[1]: release 'r1' starts below the ground: altitude -1 m < end.ground_altitude = 0 m");
  s = Drop();
  s.releases.push_back(s.releases[0]);
  CHECK(ErrorOf([&] { BuildModel(s); }) == "releases[2].id: duplicate id 'r1'");
  s = Drop();
  s.dispersions.mass_scale = Distribution{};
  CHECK(ErrorOf([&] { BuildModel(s); }) == "dispersions: dispersions need a [monte_carlo] section (samples, seed) to draw them");
  s.monte_carlo = {true, 10, 1};
  s.dispersions.mass_scale->kind = DistKind::kNormal;
  s.dispersions.mass_scale->sd = 0.1;
  CHECK(Has(ErrorOf([&] { BuildModel(s); }), "dispersions.mass_scale: a scale factor must stay > 0, but a normal distribution"));
}

TEST_CASE("model: a scenario read from a file keeps the file's lines in BuildModel's messages") {
  TempDir dir("dtraj-model");
  WriteAeroDatabaseFile(Ball(), dir / "ball.aero");
  const std::string text =
      "[debris]\naero = \"ball.aero\"\nmass = 0.5\ninertia = [1e-3, 1e-3, 0]\n"
      "[initial]\nposition = [0, 0, 10]\n";
  const std::string path = dir / "case.toml";
  CHECK(Has(ErrorOf([&] { ParseCase(text, path); }),
            path + ":4: debris.inertia: the inertia tensor is not positive definite (principal moments 0, "));
  // the Scenario, changed in code before it is built, still points into the file
  Scenario s = ParseScenario(text + "[integrator]\nmethod = \"dopri54\"\ndt_min = 0.5\n", path);
  s.integrator.dt_max_s = 0.1;
  s.debris[0].I_B = Diagonal(1e-3, 1e-3, 1e-3);
  CHECK(ErrorOf([&] { BuildModel(s); }) ==
        path + ":9: integrator.dt_min: expected dt_min <= dt_max, got dt_min = 0.5 and dt_max = 0.1");
}

// The equivalent of kEquivalentCase, built in code.
Scenario EquivalentInCode(const std::string& aero_path) {
  Scenario s;
  s.name = "eq";
  s.databases.push_back(ReadAeroDatabase(aero_path));
  DebrisClass a;
  a.name = "a";
  a.mass_kg = 0.5;
  a.I_B = Diagonal(5e-4, 6e-4, 7e-4);
  a.cm_offset_B_m = {0.01, 0, 0};
  DebrisClass b;
  b.name = "b";
  b.mass_kg = 0.8;
  b.I_B = {{1e-3, 1e-5, 0, 1e-5, 2e-3, 0, 0, 0, 2.5e-3}};
  b.ref_lengths_m = Vec3d{0.2, 0.1, 0.2};
  s.debris = {a, b};
  s.env.wind.kind = WindKind::kPowerLaw;
  s.env.wind.v_ref_W = {3, 1, 0};
  s.integrator.method = Method::kDormandPrince54;
  s.integrator.abs_tol.position = 1e-7;
  s.integrator.abs_tol.velocity = 1e-7;
  s.integrator.rel_tol = {1e-8, 1e-8, 1e-8, 1e-8};
  s.end.t_max_s = 5;
  Release r;
  r.id = "1";
  r.position_W = {0, 0, 30};
  r.velocity = {4, 0, 1};
  r.euler_deg = {10, 20, 30};
  r.rates_degps = {5, 0, 0};
  s.releases.push_back(r);
  s.monte_carlo = {true, 20, 7};
  Distribution dz;
  dz.kind = DistKind::kUniform;
  dz.min = -1;
  dz.max = 1;
  s.dispersions.position_m[2] = dz;
  Distribution psi;
  psi.kind = DistKind::kNormal;
  psi.sd = 5;
  s.dispersions.attitude = AttitudeDispersion::kEuler;
  s.dispersions.euler_deg[0] = psi;
  Distribution rate;
  rate.kind = DistKind::kUniform;
  rate.min = 1;
  rate.max = 20;
  s.dispersions.rate_magnitude_degps = rate;
  Distribution mass;
  mass.kind = DistKind::kTruncatedNormal;
  mass.mean = 1;
  mass.sd = 0.1;
  mass.min = 0.8;
  mass.max = 1.2;
  s.dispersions.mass_scale = mass;
  s.dispersions.debris_classes = {0, 1};
  s.dispersions.debris_cumulative = {1, 4};
  return s;
}

constexpr const char* kEquivalentCase = R"(name = "eq"
[[debris]]
name = "a"
aero = "ball.aero"
mass = 0.5
inertia = [5e-4, 6e-4, 7e-4]
cm_offset = [0.01, 0, 0]
[[debris]]
name = "b"
aero = "ball.aero"
mass = 0.8
inertia = [[1e-3, 1e-5, 0], [1e-5, 2e-3, 0], [0, 0, 2.5e-3]]
ref_lengths = [0.2, 0.1, 0.2]
[environment.wind]
model = "power_law"
velocity = [3, 1, 0]
[integrator]
method = "dopri54"
abs_tol = { position = 1e-7, velocity = 1e-7 }
rel_tol = 1e-8
[end]
t_max = 5
[initial]
position = [0, 0, 30]
velocity = [4, 0, 1]
euler_deg = [10, 20, 30]
body_rates_deg = [5, 0, 0]
[monte_carlo]
samples = 20
seed = 7
[dispersions]
position = { z = { dist = "uniform", min = -1, max = 1 } }
attitude = { psi = { dist = "normal", mean = 0, sd = 5 } }
rate_magnitude = { dist = "uniform", min = 1, max = 20 }
mass_scale = { dist = "truncated_normal", mean = 1, sd = 0.1, min = 0.8, max = 1.2 }
debris = { names = ["a", "b"], weights = [1, 3] }
)";

TEST_CASE("model: a scenario built in code flies bit for bit like the equivalent case file") {
  TempDir dir("dtraj-model");
  const std::string aero = dir / "ball.aero";
  WriteAeroDatabaseFile(Ball(), aero);
  const Case file = ReadCase(dir.Write("eq.toml", kEquivalentCase));
  const Case code = BuildModel(EquivalentInCode(aero));
  CHECK(file.model.dynamics.inertia_diagonal == code.model.dynamics.inertia_diagonal);
  CHECK_FALSE(code.model.dynamics.inertia_diagonal);
  CHECK(file.model.dynamics.aero.axis_lengths == code.model.dynamics.aero.axis_lengths);
  // both built the power law's table (PrepareWind): the runs below use it
  REQUIRE(code.model.env.wind.kind == WindKind::kPowerLaw);
  CHECK(code.model.env.wind.power_law != nullptr);
  CHECK(file.model.env.wind.power_law != nullptr);
  for (int i = 0; i < BodyState<double>::kSize; ++i) {
    CHECK(SameBits(file.model.integrator.tol.abs[i], code.model.integrator.tol.abs[i]));
    CHECK(SameBits(file.model.integrator.tol.rel[i], code.model.integrator.tol.rel[i]));
  }
  const CaseSampleSource from_file(file), from_code(code);
  REQUIRE(from_file.size() == 20);
  REQUIRE(from_code.size() == 20);
  CHECK(from_file.ParameterNames() == from_code.ParameterNames());
  int tumbled = 0;
  for (std::size_t k = 0; k < from_file.size(); ++k) {
    BodyInit a, b;
    std::vector<double> pa, pb;
    int ra = -1, rb = -1, da = -1, db = -1;
    from_file.Draw(k, &a, &pa, &ra, &da);
    from_code.Draw(k, &b, &pb, &rb, &db);
    CHECK(da == db);
    tumbled += da == 1;
    REQUIRE(pa.size() == pb.size());
    for (std::size_t j = 0; j < pa.size(); ++j) CHECK(SameBits(pa[j], pb[j]));
    CheckSameState(a.x0, b.x0);
    const TrajectoryResult ta = SimulateTrajectory(file.model, a);
    const TrajectoryResult tb = SimulateTrajectory(code.model, b);
    CHECK(ta.status == tb.status);
    CHECK(SameBits(ta.lane.t_s, tb.lane.t_s));
    CHECK(ta.lane.steps == tb.lane.steps);
    CheckSameState(ta.lane.x, tb.lane.x);
  }
  CHECK(tumbled > 0);  // both classes flew
}

}  // namespace
}  // namespace dtraj::test
