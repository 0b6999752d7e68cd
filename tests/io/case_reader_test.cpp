// Case file reader (io/case_reader.hpp, docs/case_format.md): the bundled
// examples parse to the values they state, defaults hold, every validation
// error names the file, the line and the key, and CSV releases apply their
// per-row overrides and fall back to [initial] and [debris].
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "io/aero_db_io.hpp"
#include "io/case_reader.hpp"
#include "kernel/euler.hpp"
#include "kernel/trajectory.hpp"
#include "support/freestream_pad.hpp"
#include "support/plot3d_fixture.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

const std::string kSourceDir = DTRAJ_SOURCE_DIR;

// A small database: no static loads, constant damping, lengths in SI.
constexpr const char* kAeroText = R"(dtraj-aero 1
shape test block
provenance case_reader_test
units SI
ref_area 0.02
ref_length 0.1
ref_point 0 0 0
alpha_deg 1 0
beta_deg 1 0
mach 1 0
CX constant 0
CY constant 0
CZ constant 0
Cl constant 0
Cm constant 0
Cn constant 0
Clp constant -1
)";

const std::string kDebris =
    "[debris]\n"
    "aero = \"block.aero\"\n"
    "mass = 2.0\n"
    "inertia = [0.01, 0.02, 0.025]\n";
const std::string kInitial =
    "[initial]\n"
    "position = [0.0, 0.0, 100.0]\n";

// A folder holding block.aero, where each test writes its case.toml.
struct Fixture {
  TempDir dir{"dtraj-case"};
  Fixture() { dir.Write("block.aero", kAeroText); }
  std::string WriteCase(const std::string& text) const { return dir.Write("case.toml", text); }
  Case Read(const std::string& text) const { return ReadCase(WriteCase(text)); }
};

// 1-based line of `text` holding `needle` (0 if none).
int LineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  if (at == std::string::npos) return 0;
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return line;
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadCase(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Reading `text` fails with "FILE:LINE: ..." where FILE is `file` (default:
// the case file), LINE the line of `text` (or of `file`'s text) holding
// `at`, and the message holds every one of `parts`.
void CheckError(const Fixture& f, const std::string& text, const std::string& at, const std::vector<std::string>& parts,
                const std::string& file = "", const std::string& file_text = "") {
  const std::string path = f.WriteCase(text);
  const std::string msg = ErrorOf(path);
  const std::string where_file = file.empty() ? path : file;
  const int line = LineOf(file_text.empty() ? text : file_text, at);
  REQUIRE_MESSAGE(line > 0, "test bug: '" << at << "' not in the text");
  const std::string prefix = where_file + ":" + std::to_string(line) + ": ";
  CHECK_MESSAGE(msg.rfind(prefix, 0) == 0, "expected prefix '" << prefix << "' in: " << msg);
  for (const std::string& p : parts) CHECK_MESSAGE(msg.find(p) != std::string::npos, "'" << p << "' not in: " << msg);
}

// Same, for an error about the file as a whole ("FILE: ...").
void CheckFileError(const Fixture& f, const std::string& text, const std::vector<std::string>& parts) {
  const std::string path = f.WriteCase(text);
  const std::string msg = ErrorOf(path);
  CHECK_MESSAGE(msg.rfind(path + ": ", 0) == 0, msg);
  for (const std::string& p : parts) CHECK_MESSAGE(msg.find(p) != std::string::npos, "'" << p << "' not in: " << msg);
}

void CheckVec(const Vec3d& a, const Vec3d& b) {
  CHECK(a.x == b.x);
  CHECK(a.y == b.y);
  CHECK(a.z == b.z);
}

void CheckQuat(const Quatd& a, const Quatd& b) {
  CHECK(a.w == doctest::Approx(b.w).epsilon(1e-15));
  CHECK(a.x == doctest::Approx(b.x).epsilon(1e-15));
  CHECK(a.y == doctest::Approx(b.y).epsilon(1e-15));
  CHECK(a.z == doctest::Approx(b.z).epsilon(1e-15));
}

Quatd Attitude(double psi_deg, double theta_deg, double phi_deg, const Vec3d& g_W = {0, 0, -kStandardGravity}) {
  return LevelFrameFromGravity(g_W) * QuatFromEuler321({psi_deg * kDegToRad, theta_deg * kDegToRad, phi_deg * kDegToRad});
}

}  // namespace

TEST_CASE("io case: the default example parses with the values it states") {
  const std::string path = kSourceDir + "/examples/default/case.toml";
  const Case c = ReadCase(path);
  CHECK(c.name == "default");
  CHECK(c.output.dir == (std::filesystem::path(kSourceDir) / "examples/default/out/default").lexically_normal().string());
  CHECK(c.output.history);
  CHECK(c.output.history_every == 1);

  REQUIRE(c.debris.size() == 1);
  const DebrisSpec& d = c.debris[0];
  CHECK(d.name == "sphere10cm");
  CHECK(d.mass_kg == 0.5);
  CHECK(d.I_B.m[0] == 5e-4);
  CHECK(d.I_B.m[4] == 5e-4);
  CHECK(d.I_B.m[8] == 5e-4);
  CHECK(std::isnan(d.cd_3dof));
  REQUIRE(c.databases.size() == 1);
  CHECK(c.model.tables.size() == 1);
  CHECK(d.aero_id == 0);
  CHECK(c.databases[0].shape == "sphere");
  CHECK(d.ref_area_m2 == c.databases[0].ref_area_m2);  // defaults to the database's
  CHECK(d.ref_length_m == 0.1);
  CHECK(d.ref_area_m2 == doctest::Approx(kPi / 4 * 0.01).epsilon(1e-15));

  const Environment& env = c.model.env;
  CHECK(env.atmosphere == AtmosphereKind::kUs76);
  CHECK(env.origin_altitude_m == 0.0);
  CHECK(env.wind.kind == WindKind::kPowerLaw);
  CheckVec(env.wind.v_ref_W, {10.0, 0.0, 0.0});
  CHECK(env.wind.ref_height_m == 10.0);
  CHECK(env.wind.exponent == 0.142857);
  CHECK(env.gravity.kind == GravityKind::kConstant);
  CheckVec(env.gravity.g_W, {0.0, 0.0, -9.80665});

  const IntegratorSettings& in = c.model.integrator;
  CHECK(in.method == Method::kRk4Doubling);
  CHECK(c.model.dynamics.dof == Dof::k6);
  CHECK(in.dt_s == 0.01);
  CHECK(in.dt_min_s == 1e-5);
  CHECK(in.dt_max_s == 0.1);
  CHECK(in.safety == 0.9);
  for (int i = 0; i < 3; ++i) CHECK(in.tol.abs[BodyState<double>::kPos + i] == 1e-6);
  for (int i = 0; i < 4; ++i) CHECK(in.tol.abs[BodyState<double>::kQuat + i] == 1e-8);
  for (int i = 0; i < 13; ++i) CHECK(in.tol.rel[i] == 1e-8);
  CHECK(c.model.dynamics.aero.out_of_table == OutOfTablePolicy::kClamp);
  CHECK(c.model.dynamics.aero.v_min_damping_mps == 0.0);  // the exact damping, no guard

  const EndConditions& end = c.model.end;
  CHECK(end.t_max_s == 30.0);
  CHECK(end.ground);
  CHECK(end.box);
  CheckVec(end.box_min_W, {-100.0, -100.0, -10.0});
  CheckVec(end.box_max_W, {500.0, 100.0, 200.0});

  // the five rows of releases.csv
  REQUIRE(c.releases.size() == 5);
  const std::vector<std::string> ids = {"drop_top", "toss_downwind", "fling_side", "tumble_low", "steel_ball"};
  for (std::size_t i = 0; i < ids.size(); ++i) CHECK(c.releases[i].id == ids[i]);
  const ReleaseSpec& toss = c.releases[1];
  CheckVec(toss.init.x0.p_W(), {0.5, 0.0, 60.0});
  CheckVec(toss.init.x0.v_W(), {3.0, 0.0, 1.0});
  CheckQuat(toss.init.x0.q_WB(), Attitude(30, 10, 0));
  CheckVec(toss.init.x0.w_B(), {0.0, 90.0 * kDegToRad, 0.0});
  CHECK(toss.init.params.mass_kg == 0.5);
  CHECK(toss.init.params.aero_id == 0.0);
  CHECK(toss.where.line == 5);
  const ReleaseSpec& steel = c.releases[4];
  CHECK(steel.init.params.mass_kg == 4.11);
  CHECK(steel.init.params.I_B.m[0] == 0.00411);
  CHECK(steel.init.params.I_inv_B.m[8] == doctest::Approx(1.0 / 0.00411));
  CheckVec(steel.init.x0.w_B(), {0.0, 0.0, 360.0 * kDegToRad});
  CHECK(c.model.dynamics.inertia_diagonal);
}

TEST_CASE("io case: the tumbling brick example converts its check-case numbers") {
  const Case c = ReadCase(kSourceDir + "/examples/tumbling_brick/case.toml");
  REQUIRE(c.debris.size() == 1);
  const DebrisSpec& d = c.debris[0];
  CHECK(d.mass_kg == doctest::Approx(0.155404754 * 14.5939029372).epsilon(1e-7));
  CHECK(d.I_B.m[0] == doctest::Approx(0.001894220 * 1.3558179483).epsilon(1e-9));
  CHECK(d.I_B.m[4] == doctest::Approx(0.006211019 * 1.3558179483).epsilon(1e-9));
  CHECK(d.I_B.m[8] == doctest::Approx(0.007194665 * 1.3558179483).epsilon(1e-9));
  CHECK(d.ref_area_m2 == doctest::Approx(0.22222 * 0.09290304).epsilon(1e-15));
  CHECK(d.ref_length_m == doctest::Approx(0.33333 * 0.3048).epsilon(1e-15));
  CHECK(c.model.env.gravity.kind == GravityKind::kInverseSquare);
  CHECK(c.model.env.wind.kind == WindKind::kNone);
  CHECK(c.model.integrator.method == Method::kRk4);
  CHECK(c.model.end.t_max_s == 30.0);
  REQUIRE(c.releases.size() == 1);
  CHECK(c.releases[0].id == "brick");
  CheckVec(c.releases[0].init.x0.p_W(), {0.0, 0.0, 9144.0});
  CheckVec(c.releases[0].init.x0.w_B(), {10 * kDegToRad, 20 * kDegToRad, 30 * kDegToRad});
  CHECK(c.output.history_every == 10);
  const AeroDatabase& db = c.databases[0];
  CHECK(db.damping[kClp].value == -1.0);
  CHECK(db.damping[kCmq].value == -1.0);
  CHECK(db.damping[kCnr].value == -1.0);
}

TEST_CASE("io case: a minimal case takes the documented defaults") {
  Fixture f;
  const Case c = f.Read(kDebris + kInitial);
  CHECK(c.name == "case");
  CHECK(c.output.dir == (f.dir.path() / "out" / "case").string());
  const SimulationModel& m = c.model;
  CHECK(m.env.atmosphere == AtmosphereKind::kUs76);
  CHECK(m.env.wind.kind == WindKind::kNone);
  CHECK(m.env.gravity.kind == GravityKind::kConstant);
  CheckVec(m.env.gravity.g_W, {0, 0, -kStandardGravity});
  CHECK(m.integrator.method == Method::kRk4);
  CHECK(m.integrator.dt_s == 0.01);
  CHECK(m.integrator.steps_per_cell == 0.0);
  for (int i = 0; i < 13; ++i) {
    CHECK(m.integrator.tol.abs[i] == 1e-6);
    CHECK(m.integrator.tol.rel[i] == 1e-6);
  }
  CHECK(m.dynamics.dof == Dof::k6);
  CHECK(m.dynamics.inertia_diagonal);
  CHECK(m.end.t_max_s == 60.0);
  CHECK(m.end.ground);
  CHECK(m.end.ground_altitude_m == 0.0);
  CHECK_FALSE(m.end.box);
  REQUIRE(c.releases.size() == 1);
  const ReleaseSpec& r = c.releases[0];
  CHECK(r.id == "1");
  CheckVec(r.init.x0.v_W(), {0, 0, 0});
  CheckQuat(r.init.x0.q_WB(), Attitude(0, 0, 0));
  const BodyParams<double>& b = r.init.params;
  CHECK(b.ref_area_m2 == 0.02);
  CHECK(b.ref_length_m == 0.1);
  CHECK(std::isnan(b.cd_3dof));
  CHECK(c.output.history);
  CHECK(c.output.history_every == 1);
}

TEST_CASE("io case: explicit settings reach the model") {
  Fixture f;
  const std::string text = R"(units = "SI"
name = "explicit"
[debris]
aero = "block.aero"
mass = 3.0
inertia = [0.1, 0.2, 0.25]
products = [0.01, 0.0, -0.02]
ref_area = 0.5
ref_length = 0.7
cm_offset = [0.1, -0.2, 0.3]
cd_3dof = 0.8
[environment]
atmosphere = "uniform"
density = 1.1
pressure = 90000
temperature = 280
speed_of_sound = 335
origin_altitude = 12.5
[environment.wind]
model = "linear_shear"
velocity = [1, 2, 0]
shear = [0.1, 0, 0]
ref_height = 5
[environment.gravity]
model = "inverse_square"
vector = [0, 0, -9.8]
radius = 6.4e6
[integrator]
method = "dopri54"
dof = 3
dt = 0.002
dt_min = 1e-7
dt_max = 0.25
safety = 0.8
min_factor = 0.1
max_factor = 4
abs_tol = 1e-9
rel_tol = { position = 1e-10, rate = 0 }
steps_per_cell = 4
[aero]
out_of_table = "stop"
v_min_damping = 2.5
v_zero = 0.001
[end]
t_max = 12
ground = true
ground_altitude = 10
max_steps = 5000
[initial]
id = "only"
position = [1, 2, 3]
velocity = [4, 5, 6]
euler_deg = [10, 20, 30]
body_rates_deg = [90, -45, 180]
[output]
dir = "results/here"
history = false
history_every = 7
)";
  const Case c = f.Read(text);
  CHECK(c.name == "explicit");
  const DebrisSpec& d = c.debris[0];
  // products of inertia enter the tensor negated
  CHECK(d.I_B.m[1] == -0.01);
  CHECK(d.I_B.m[3] == -0.01);
  CHECK(d.I_B.m[2] == 0.0);
  CHECK(d.I_B.m[5] == 0.02);
  CHECK(d.I_B.m[7] == 0.02);
  CHECK_FALSE(c.model.dynamics.inertia_diagonal);
  const ReleaseSpec& r = c.releases[0];
  CHECK(r.id == "only");
  const BodyParams<double>& b = r.init.params;
  CHECK(b.mass_kg == 3.0);
  CHECK(b.ref_area_m2 == 0.5);
  CHECK(b.ref_length_m == 0.7);
  CheckVec(b.p_BcmRef_B, {-0.1, 0.2, -0.3});  // the reference point seen from the CM
  CHECK(b.cd_3dof == 0.8);
  const Environment& env = c.model.env;
  CHECK(env.atmosphere == AtmosphereKind::kUniform);
  CHECK(env.uniform.rho_kgpm3 == 1.1);
  CHECK(env.uniform.p_Pa == 90000.0);
  CHECK(env.uniform.T_K == 280.0);
  CHECK(env.uniform.a_mps == 335.0);
  CHECK(env.origin_altitude_m == 12.5);
  CHECK(env.wind.kind == WindKind::kLinearShear);
  CheckVec(env.wind.v_ref_W, {1, 2, 0});
  CheckVec(env.wind.shear_W, {0.1, 0, 0});
  CHECK(env.wind.ref_height_m == 5.0);
  CHECK(env.gravity.kind == GravityKind::kInverseSquare);
  CHECK(env.gravity.r0_m == 6.4e6);
  const IntegratorSettings& in = c.model.integrator;
  CHECK(in.method == Method::kDormandPrince54);
  CHECK(c.model.dynamics.dof == Dof::k3);
  CHECK(in.dt_s == 0.002);
  CHECK(in.dt_min_s == 1e-7);
  CHECK(in.dt_max_s == 0.25);
  CHECK(in.safety == 0.8);
  CHECK(in.min_factor == 0.1);
  CHECK(in.max_factor == 4.0);
  CHECK(in.steps_per_cell == 4.0);
  for (int i = 0; i < 13; ++i) CHECK(in.tol.abs[i] == 1e-9);
  CHECK(in.tol.rel[0] == 1e-10);
  CHECK(in.tol.rel[3] == 1e-6);  // velocity: the default
  CHECK(in.tol.rel[6] == 1e-6);
  CHECK(in.tol.rel[12] == 0.0);
  CHECK(c.model.dynamics.aero.out_of_table == OutOfTablePolicy::kStop);
  CHECK(c.model.dynamics.aero.v_min_damping_mps == 2.5);
  CHECK(c.model.dynamics.aero.v_zero_mps == 0.001);
  CHECK(c.model.end.t_max_s == 12.0);
  CHECK(c.model.end.ground_altitude_m == 10.0);
  CHECK(c.model.end.max_steps == 5000.0);
  CheckVec(r.init.x0.p_W(), {1, 2, 3});
  CheckVec(r.init.x0.v_W(), {4, 5, 6});
  CheckQuat(r.init.x0.q_WB(), Attitude(10, 20, 30, {0, 0, -9.8}));
  CheckVec(r.init.x0.w_B(), {90 * kDegToRad, -45 * kDegToRad, 180 * kDegToRad});
  CHECK(c.output.dir == (f.dir.path() / "results/here").string());
  CHECK_FALSE(c.output.history);
  CHECK(c.output.history_every == 7);
  CHECK(c.output.history_dt_s == 0.0);  // rows by steps
  CHECK(c.model.integrator.output_dt_s == 0.0);
}

TEST_CASE("io case: a 3x3 inertia, and a level frame from a tilted gravity") {
  Fixture f;
  const Case c = f.Read(
      "[debris]\naero = \"block.aero\"\nmass = 1\n"
      "inertia = [[0.1, -0.01, 0], [-0.01, 0.2, 0], [0, 0, 0.25]]\n"
      "[environment.gravity]\nvector = [0, -9.8, 0]\n"
      "[initial]\nposition = [0, 5, 0]\neuler_deg = [45, 0, 0]\n");
  const Mat3d& I = c.debris[0].I_B;
  CHECK(I.m[1] == -0.01);
  CHECK(I.m[3] == -0.01);
  CHECK_FALSE(c.model.dynamics.inertia_diagonal);
  CheckQuat(c.releases[0].init.x0.q_WB(), Attitude(45, 0, 0, {0, -9.8, 0}));
}

TEST_CASE("io case: wind tables inline and from a CSV file") {
  Fixture f;
  SUBCASE("inline") {
    const Case c = f.Read(kDebris + kInitial +
                          "[environment.wind]\nmodel = \"table\"\naltitude = [0, 100, 1000]\nvx = [1, 2, 3]\n"
                          "vz = [0, 0, -1]\n");
    const WindModel& w = c.model.env.wind;
    CHECK(w.kind == WindKind::kTable);
    CHECK(w.table_h_m == std::vector<double>{0, 100, 1000});
    CHECK(w.table_vx_W == std::vector<double>{1, 2, 3});
    CHECK(w.table_vy_W == std::vector<double>{0, 0, 0});
    CHECK(w.table_vz_W == std::vector<double>{0, 0, -1});
  }
  SUBCASE("file") {
    f.dir.Write("wind.csv", "# a profile\naltitude,vx,vy\n0,1,0.5\n50,2,0.25\n");
    const Case c = f.Read(kDebris + kInitial + "[environment.wind]\nmodel = \"table\"\nfile = \"wind.csv\"\n");
    const WindModel& w = c.model.env.wind;
    CHECK(w.table_h_m == std::vector<double>{0, 50});
    CHECK(w.table_vx_W == std::vector<double>{1, 2});
    CHECK(w.table_vy_W == std::vector<double>{0.5, 0.25});
    CHECK(w.table_vz_W == std::vector<double>{0, 0});
  }
  SUBCASE("file errors name the CSV line") {
    const std::string csv = "altitude,vx\n0,1\n0,2\n";
    const std::string path = f.dir.Write("wind.csv", csv);
    CheckError(f, kDebris + kInitial + "[environment.wind]\nmodel = \"table\"\nfile = \"wind.csv\"\n", "0,2",
               {"strictly increasing"}, path, csv);
  }
}

TEST_CASE("io case: every validation error names the file, the line and the key") {
  Fixture f;
  const std::string base = kDebris + kInitial;
  auto check = [&](const std::string& text, const std::string& at, const std::vector<std::string>& parts) {
    CAPTURE(text);
    CheckError(f, text, at, parts);
  };

  SUBCASE("unknown keys") {
    check("unitz = \"SI\"\n" + base, "unitz", {"unknown key \"unitz\"", "top level", "units"});
    check(base + "[integrator]\nmethod = \"rk4\"\ndtt = 0.1\n", "dtt", {"unknown key \"dtt\"", "[integrator]", "dt"});
    check(base + "[environment.wind]\nmodel = \"constant\"\nvelocty = [1, 0, 0]\n", "velocty",
          {"unknown key \"velocty\"", "[environment.wind]"});
    check(kDebris + "masss = 1\n" + kInitial, "masss", {"unknown key \"masss\"", "[debris]"});
    check(base + "[end]\nt_maxx = 1\n", "t_maxx", {"unknown key \"t_maxx\"", "[end]"});
    check(base + "[output]\nhistroy = true\n", "histroy", {"histroy", "[output]"});
    check(base + "[integrator]\nmethod = \"dopri54\"\nabs_tol = { posiiton = 1e-6 }\n", "posiiton",
          {"unknown key \"posiiton\"", "[integrator.abs_tol]"});
    check(base + "[gravity]\nmodel = \"constant\"\n", "[gravity]", {"unknown key \"gravity\""});
  }
  SUBCASE("units") {
    check("units = \"furlongs\"\n" + base, "units", {"units", "\"furlongs\"", "\"SI\""});
  }
  SUBCASE("TOML syntax") { check(base + "[end]\nt_max = = 3\n", "t_max", {"invalid TOML"}); }
  SUBCASE("mass") {
    const std::string d = "[debris]\naero = \"block.aero\"\ninertia = [0.01, 0.02, 0.025]\n";
    check(d + "mass = 0\n" + kInitial, "mass", {"debris.mass", "> 0", "got 0"});
    check(d + "mass = -1.5\n" + kInitial, "mass", {"debris.mass", "> 0", "got -1.5"});
    check(d + "mass = \"heavy\"\n" + kInitial, "mass", {"debris.mass", "expected a number, got \"heavy\""});
    check(d + "mass = nan\n" + kInitial, "mass", {"debris.mass", "finite"});
    check(d + kInitial, "[debris]", {"missing required key \"debris.mass\""});
  }
  SUBCASE("inertia") {
    const std::string d = "[debris]\naero = \"block.aero\"\nmass = 1\n";
    check(d + "inertia = [1, -1, 1]\n" + kInitial, "inertia", {"debris.inertia", "not positive definite"});
    check(d + "inertia = [1, 1, 3]\n" + kInitial, "inertia", {"debris.inertia", "triangle inequality"});
    check(d + "inertia = [1, 2]\n" + kInitial, "inertia", {"debris.inertia", "[Ixx, Iyy, Izz]"});
    check(d + "inertia = [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]\n" + kInitial, "inertia",
          {"debris.inertia", "not symmetric"});
    check(d + "inertia = [1, 1, 1]\nproducts = [2, 0, 0]\n" + kInitial, "products",
          {"debris.products", "not positive definite"});
    check(d + "inertia = [1, inf, 1]\n" + kInitial, "inertia", {"debris.inertia", "finite"});
    check(d + kInitial, "[debris]", {"missing required key \"debris.inertia\""});
  }
  SUBCASE("reference values, aero file, debris") {
    check(kDebris + "ref_area = 0\n" + kInitial, "ref_area", {"debris.ref_area", "> 0"});
    check(kDebris + "ref_length = -2\n" + kInitial, "ref_length", {"debris.ref_length", "> 0"});
    check(kDebris + "cd_3dof = -0.1\n" + kInitial, "cd_3dof", {"debris.cd_3dof", ">= 0"});
    check(kDebris + "cm_offset = [0, 0]\n" + kInitial, "cm_offset", {"debris.cm_offset", "3 numbers"});
    check("[debris]\naero = \"nothere.aero\"\nmass = 1\ninertia = [1, 1, 1]\n" + kInitial, "aero",
          {"debris.aero", "nothere.aero", "not found"});
    check("[debris]\nmass = 1\ninertia = [1, 1, 1]\n" + kInitial, "[debris]", {"\"debris.aero\""});
    check(kDebris + "name = \"a/b\"\n" + kInitial, "name", {"debris.name", "a/b"});
  }
  SUBCASE("environment") {
    check(base + "[environment]\natmosphere = \"isa\"\n", "atmosphere",
          {"environment.atmosphere", "\"isa\"", "\"us76\", \"uniform\""});
    check(base + "[environment]\ndensity = 1.2\n", "density", {"environment.density", "uniform"});
    check(base + "[environment]\natmosphere = \"uniform\"\ndensity = 0\n", "density", {"environment.density", "> 0"});
    check(base + "[environment.wind]\nmodel = \"gusty\"\n", "model",
          {"environment.wind.model", "\"gusty\"", "\"none\", \"constant\", \"power_law\", \"linear_shear\", \"table\""});
    check(base + "[environment.wind]\nmodel = \"constant\"\nexponent = 0.2\n", "exponent",
          {"environment.wind.exponent", "not used with model = \"constant\"", "power_law"});
    check(base + "[environment.wind]\nmodel = \"constant\"\n", "[environment.wind]",
          {"missing required key \"environment.wind.velocity\""});
    check(base + "[environment.wind]\nmodel = \"power_law\"\nvelocity = [1, 0, 0]\nref_height = 0\n", "ref_height",
          {"environment.wind.ref_height", "> 0"});
    check(base + "[environment.wind]\nmodel = \"table\"\naltitude = [0, 10, 5]\n", "altitude",
          {"environment.wind.altitude", "strictly increasing"});
    check(base + "[environment.wind]\nmodel = \"table\"\naltitude = [0, 10]\nvx = [1]\n", "vx",
          {"environment.wind.vx", "expected 2 values"});
    check(base + "[environment.gravity]\nmodel = \"newton\"\n", "model",
          {"environment.gravity.model", "\"constant\", \"inverse_square\""});
    check(base + "[environment.gravity]\nradius = 6e6\n", "radius", {"environment.gravity.radius", "inverse_square"});
  }
  SUBCASE("integrator") {
    check(base + "[integrator]\nmethod = \"rk5\"\n", "method",
          {"integrator.method", "\"rk5\"", "\"rk4\", \"rk4_doubling\", \"dopri54\""});
    check(base + "[integrator]\ndof = 4\n", "dof", {"integrator.dof", "6 or 3"});
    check(base + "[integrator]\ndof = 6.0\n", "dof", {"integrator.dof", "integer"});
    check(base + "[integrator]\ndt = 0\n", "dt", {"integrator.dt", "> 0"});
    check(base + "[integrator]\ndt = -0.01\n", "dt", {"integrator.dt", "> 0"});
    check(base + "[integrator]\nabs_tol = 1e-6\n", "abs_tol", {"integrator.abs_tol", "rk4"});
    check(base + "[integrator]\nmethod = \"rk4_doubling\"\nabs_tol = 0\n", "abs_tol", {"integrator.abs_tol", "> 0"});
    check(base + "[integrator]\nmethod = \"rk4_doubling\"\nrel_tol = -1e-6\n", "rel_tol",
          {"integrator.rel_tol", ">= 0"});
    check(base + "[integrator]\nmethod = \"dopri54\"\nabs_tol = { position = -1 }\n", "abs_tol",
          {"integrator.abs_tol.position", "> 0"});
    check(base + "[integrator]\nmethod = \"dopri54\"\nabs_tol = \"tight\"\n", "abs_tol",
          {"integrator.abs_tol", "number or a table"});
    check(base + "[integrator]\nmethod = \"dopri54\"\ndt_min = 0.5\ndt_max = 0.1\n", "dt_min",
          {"integrator.dt_min", "dt_min <= dt_max"});
    check(base + "[integrator]\nmethod = \"dopri54\"\nsafety = 1.5\n", "safety", {"integrator.safety", "(0, 1]"});
    check(base + "[integrator]\nsteps_per_cell = 0.5\n", "steps_per_cell", {"integrator.steps_per_cell", ">= 1"});
  }
  SUBCASE("aero") {
    check(base + "[aero]\nout_of_table = \"wrap\"\n", "out_of_table",
          {"aero.out_of_table", "\"wrap\"", "\"clamp\", \"stop\""});
    check(base + "[aero]\nv_min_damping = -1\n", "v_min_damping", {"aero.v_min_damping", ">= 0", "got -1"});
  }
  SUBCASE("end") {
    check(base + "[end]\nt_max = 0\n", "t_max", {"end.t_max", "> 0"});
    check(base + "[end]\nground = \"yes\"\n", "ground", {"end.ground", "true or false"});
    check(base + "[end]\nground = false\nground_altitude = 3\n", "ground_altitude", {"end.ground_altitude"});
    check(base + "[end]\nbox_min = [0, 0, 0]\nbox_max = [10, 0, 200]\n", "box_max",
          {"end.box_max", "box_min < box_max", "y"});
    check(base + "[end]\nbox_min = [0, 0, 0]\n", "[end]", {"box_min and box_max"});
    check(base + "[end]\nmax_steps = 0\n", "max_steps", {"end.max_steps", ">= 1"});
    check(base + "[end]\nmax_steps = 2.5\n", "max_steps", {"end.max_steps", "whole number"});
  }
  SUBCASE("initial and output") {
    check(kDebris + "[initial]\nvelocity = [1, 0, 0]\n", "[initial]", {"initial.position"});
    check(kDebris + "[initial]\nposition = [0, 0, -5]\n", "[initial]", {"release '1'", "below the ground"});
    check(kDebris + "[initial]\nposition = [0, 0, 1]\neuler_deg = [0, 0]\n", "euler_deg",
          {"initial.euler_deg", "[psi, theta, phi]"});
    check(kDebris + "[initial]\nposition = [0, 0, 1]\nid = \"../x\"\n", "id", {"initial.id", "../x"});
    check(kDebris + "[initial]\nposition = [0, 0, 1]\ndebris = \"other\"\n", "debris = ",
          {"initial.debris", "\"other\"", "\"debris\""});
    check(kDebris + "[initial]\nposition = [0, 0, 1]\nreleases = \"missing.csv\"\n", "releases",
          {"initial.releases", "missing.csv", "not found"});
    check(base + "[end]\nbox_min = [-1, -1, 0]\nbox_max = [1, 1, 50]\n", "[initial]", {"outside the box"});
    check(base + "[output]\nhistory_every = 0\n", "history_every", {"output.history_every", ">= 1"});
    check(base + "[output]\nhistory_dt = 0\n", "history_dt", {"output.history_dt", "> 0", "got 0"});
    check(base + "[output]\nhistory_every = 2\nhistory_dt = 0.1\n", "history_dt",
          {"output.history_dt", "history_every or history_dt, not both"});
    check(base + "[output]\nhistory = 1\n", "history", {"output.history", "true or false"});
  }
}

TEST_CASE("io case: missing sections are errors about the file") {
  Fixture f;
  CheckFileError(f, kInitial, {"missing required section [debris]"});
  CheckFileError(f, kDebris, {"missing required section [initial]"});
  const std::string msg = ErrorOf((f.dir.path() / "nothere.toml").string());
  CHECK(msg.find("nothere.toml: case file not found") != std::string::npos);
}

TEST_CASE("io case: CSV releases with overrides and fallbacks") {
  Fixture f;
  const std::string csv =
      "# id, state and per-row overrides\n"
      "id,x,y,z,vx,psi,q,mass,Ixx,ref_area,cm_z,cd_3dof\n"
      "a,1,2,30,5,90,10,,,,,\n"
      "b,,,40,,,,7.5,0.03,0.3,0.02,1.1\n"
      "\n"
      ",3,3,50,,,,,,,,\n";
  f.dir.Write("rel.csv", csv);
  const Case c = f.Read(kDebris +
                        "cm_offset = [0.01, 0, 0]\n"
                        "[initial]\nreleases = \"rel.csv\"\nposition = [9, 8, 7]\nvelocity = [0, 1, 0]\n"
                        "euler_deg = [0, 5, 0]\nbody_rates_deg = [1, 2, 3]\n");
  REQUIRE(c.releases.size() == 3);
  const ReleaseSpec& a = c.releases[0];
  CHECK(a.id == "a");
  CheckVec(a.init.x0.p_W(), {1, 2, 30});
  CheckVec(a.init.x0.v_W(), {5, 1, 0});  // vy, vz from [initial]
  CheckQuat(a.init.x0.q_WB(), Attitude(90, 5, 0));
  CheckVec(a.init.x0.w_B(), {1 * kDegToRad, 10 * kDegToRad, 3 * kDegToRad});
  CHECK(a.init.params.mass_kg == 2.0);
  CHECK(a.init.params.ref_area_m2 == 0.02);
  CheckVec(a.init.params.p_BcmRef_B, {-0.01, -0.0, -0.0});
  CHECK(std::isnan(a.init.params.cd_3dof));
  CHECK(a.where.file.find("rel.csv") != std::string::npos);
  CHECK(a.where.line == 3);

  const ReleaseSpec& b = c.releases[1];
  CheckVec(b.init.x0.p_W(), {9, 8, 40});  // empty x, y fall back to initial.position
  CHECK(b.init.params.mass_kg == 7.5);
  CHECK(b.init.params.I_B.m[0] == 0.03);
  CHECK(b.init.params.I_B.m[4] == 0.02);  // Iyy from [debris]
  CHECK(b.init.params.ref_area_m2 == 0.3);
  CHECK(b.init.params.ref_length_m == 0.1);
  CheckVec(b.init.params.p_BcmRef_B, {-0.01, -0.0, -0.02});
  CHECK(b.init.params.cd_3dof == 1.1);

  CHECK(c.releases[2].id == "3");  // an empty id is the row's number
  CHECK(c.releases[2].where.line == 6);
}

TEST_CASE("io case: CSV release errors name the CSV file and line") {
  Fixture f;
  const std::string toml = kDebris + "[initial]\nreleases = \"rel.csv\"\n";
  auto check = [&](const std::string& csv, const std::string& at, const std::vector<std::string>& parts) {
    CAPTURE(csv);
    const std::string path = f.dir.Write("rel.csv", csv);
    CheckError(f, toml, at, parts, path, csv);
  };
  check("id,x,y,z\na,0,0,10\nb,0,zero,10\n", "zero", {"column 'y'", "finite number", "'zero'"});
  check("id,x,y,z,mass\na,0,0,10,-1\n", "-1", {"column 'mass'", "> 0"});
  check("id,x,y,z,Ixx\na,0,0,10,1\n", "a,0", {"triangle inequality"});
  check("id,x,y,z,colour\na,0,0,10,red\n", "colour", {"unknown column 'colour'", "Ixx"});
  check("id,x,y,z\na,0,0,10\na,1,0,10\n", "a,1", {"duplicate id 'a'", "line 2"});
  check("id,x,y,z\na,0,0,10,5\n", "a,0", {"expected 4 fields", "got 5"});
  check("id,x,y\na,0,0\n", "id,x", {"missing column 'z'", "initial.position"});
  check("id,x,y,z\nb/c,0,0,10\n", "b/c", {"invalid id 'b/c'"});
  check("id,x,y,z\na,0,0,-10\n", "a,0", {"release 'a'", "below the ground"});
  check("id,x,y,z,debris\na,0,0,10,other\n", "a,0", {"column 'debris'", "'other'"});
  check("id,x,X\n", "id,x", {"'X' appears twice"});
  const std::string empty = f.dir.Write("rel.csv", "# nothing but a header\nid,x,y,z\n");
  const std::string msg = ErrorOf(f.WriteCase(toml));
  CHECK_MESSAGE(msg.rfind(empty + ": no releases", 0) == 0, msg);
}

TEST_CASE("io case: several debris classes share one aero file") {
  Fixture f;
  f.dir.Write("rel.csv", "id,z,debris\nlight,10,\nheavy,20,big\n");
  const Case c = f.Read(
      "[[debris]]\nname = \"small\"\naero = \"block.aero\"\nmass = 1\ninertia = [1, 1, 1]\n"
      "[[debris]]\nname = \"big\"\naero = \"./block.aero\"\nmass = 10\ninertia = [2, 3, 4]\n"
      "[initial]\nreleases = \"rel.csv\"\nposition = [0, 0, 0]\n");
  REQUIRE(c.debris.size() == 2);
  CHECK(c.databases.size() == 1);  // loaded once
  CHECK(c.debris[0].aero_id == c.debris[1].aero_id);
  REQUIRE(c.releases.size() == 2);
  CHECK(c.releases[0].debris_index == 0);
  CHECK(c.releases[0].init.params.mass_kg == 1.0);
  CHECK(c.releases[1].debris_index == 1);
  CHECK(c.releases[1].init.params.mass_kg == 10.0);

  CheckError(f,
             "[[debris]]\nname = \"x\"\naero = \"block.aero\"\nmass = 1\ninertia = [1, 1, 1]\n"
             "[[debris]]\nname = \"x\"\naero = \"block.aero\"\nmass = 1\ninertia = [1, 1, 1]\n" +
                 kInitial,
             "name = \"x\"\naero = \"block.aero\"\nmass = 1\ninertia = [1, 1, 1]\n[initial]",
             {"debris[2].name", "already exists"});
}

TEST_CASE("io case: [statistics] zones, bins and envelope stations") {
  const Fixture f;
  const std::string base = kDebris + kInitial;
  const Case c = f.Read(base + "[statistics]\nbin = 2.5\nenvelope_step = 4.0\nenvelope_stations = 12\n"
                               "[[statistics.zones]]\nname = \"far\"\nsurface = \"ground\"\n"
                               "min = [10.0, -5.0, -1.0]\nmax = [50.0, 5.0, 1.0]\n");
  CHECK(c.statistics.enabled);
  CHECK(c.statistics.bin_m == 2.5);
  CHECK(c.statistics.envelope_step_m == 4.0);
  CHECK(c.statistics.envelope_stations == 12);
  REQUIRE(c.statistics.zones.size() == 1);
  CHECK(c.statistics.zones[0].surface == -1);
  CHECK(c.statistics.zones[0].max_W.x == 50.0);
  const Case d = f.Read(base);  // defaults: on, automatic bins and spacing
  CHECK(d.statistics.enabled);
  CHECK(d.statistics.bin_m == 0.0);
  CHECK(d.statistics.envelope_stations == 50);
  CHECK(d.output.paraview);
  CHECK(d.output.animation_dt_s == 0.1);

  const std::string zone = "[[statistics.zones]]\nname = \"z\"\n";
  CheckError(f, base + "[statistics]\n" + zone + "surface = \"deck\"\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n",
             "surface = \"deck\"", {"unknown surface", "deck", "ground"});
  CheckError(f, base + "[statistics]\n" + zone + "surface = \"ground\"\nmin = [0, 0, 0]\nmax = [1, -1, 1]\n",
             "max = [1, -1, 1]", {"max >= min"});
  CheckError(f, base + "[statistics]\nenvelope_stations = 0\n", "envelope_stations", {"from 1 to 100000"});
  CheckError(f, base + "[statistics]\nbins = 2\n", "bins", {"bins"});
  CheckError(f, base + "[output]\nanimation_dt = -1\n", "animation_dt", {"> 0"});
}

TEST_CASE("io case: [statistics] shadow_3dof asks for the paired 3-DOF run, only with [monte_carlo]") {
  const Fixture f;
  const std::string base = kDebris + kInitial;
  CHECK_FALSE(f.Read(base).statistics.shadow_3dof);
  CHECK(f.Read(base + "[monte_carlo]\nsamples = 4\nseed = 1\n[statistics]\nshadow_3dof = true\n").statistics.shadow_3dof);
  CheckError(f, base + "[statistics]\nshadow_3dof = true\n", "shadow_3dof", {"expected a [monte_carlo] section"});
  CheckError(f, base + "[monte_carlo]\nsamples = 4\nseed = 1\n[statistics]\nshadow_3dof = 3\n", "shadow_3dof", {"shadow_3dof"});
}

TEST_CASE("io case: [field.reference] freestream_box: the free-stream check's medians where the flow is undisturbed") {
  const Fixture f;
  const FreeStreamPad pad = MakeFreeStreamPad();
  P3dFormat format;
  format.real_bytes = 8;
  f.dir.Write("pad.x", WriteP3dGrid(pad.grid, format, false));
  f.dir.Write("pad.q", WriteP3dQ(pad.q, format));
  // length_unit and origin place the grid at x_W = 60 .. 150 m: the box stays in grid units
  const std::string base = kDebris + kInitial +
                           "[field]\nformat = \"plot3d\"\ngrid = \"pad.x\"\nsolutions = [\"pad.q\"]\n"
                           "length_unit = 10.0\norigin = [100.0, 0.0, 0.0]\n"
                           "[field.reference]\npressure = 101325.0\ntemperature = 288.15\n";
  auto count = [](const Case& c, const std::string& what) {
    return std::count_if(c.warnings.begin(), c.warnings.end(), [&](const std::string& w) { return w.find(what) != std::string::npos; });
  };
  // without a box the jet on block 0's outer faces warns
  const Case faces = f.Read(base);
  CHECK(count(faces, "block 0: outer-face median") == 3);
  CHECK_FALSE(faces.field_spec->reference.freestream_box);

  const std::string quiet = base + "freestream_box = [[0.5, 0.5, 0.5], [4.5, 4.5, 4.5]]\n";
  const Case boxed = f.Read(quiet);
  REQUIRE(boxed.field_spec);
  REQUIRE(boxed.field_spec->reference.freestream_box);
  const FreeStreamBox& box = *boxed.field_spec->reference.freestream_box;
  CheckVec(box.lo_grid, {0.5, 0.5, 0.5});
  CheckVec(box.hi_grid, {4.5, 4.5, 4.5});
  CHECK(box.name == "field.reference.freestream_box");
  CHECK(box.where.line == LineOf(quiet, "freestream_box"));
  CHECK(count(boxed, "median") == 0);

  const Case jet = f.Read(base + "freestream_box = [[-0.5, -0.5, -0.5], [0.5, 5.5, 5.5]]\n");
  CHECK(count(jet, "field.reference.freestream_box (36 valid points) median") == 3);
  CHECK(count(jet, "outer-face") == 0);

  const std::vector<std::string> shape = {"field.reference.freestream_box",
                                          "expected two corners [[x0, y0, z0], [x1, y1, z1]] in grid units"};
  CheckError(f, base + "freestream_box = [0.5, 0.5, 0.5]\n", "freestream_box", shape);
  CheckError(f, base + "freestream_box = [[0, 0, 0], [1, 1]]\n", "freestream_box", shape);
  CheckError(f, base + "freestream_box = [[0, 0, 0], [1, 1, 1], [2, 2, 2]]\n", "freestream_box", shape);
  CheckError(f, base + "freestream_box = \"everywhere\"\n", "freestream_box", shape);
  CheckError(f, base + "freestream_box = [[0, 0, 0], [1, \"a\", 1]]\n", "freestream_box",
             {"field.reference.freestream_box (element 5)", "expected a number, got \"a\""});
  CheckError(f, base + "freestream_box = [[0, 3, 0], [1, 1, 1]]\n", "freestream_box",
             {"field.reference.freestream_box", "expected the first corner <= the second", "y: 3 > 1"});
  // given in W metres by mistake: no grid point inside, an error at the key
  CheckError(f, base + "freestream_box = [[105, 5, 5], [145, 45, 45]]\n", "freestream_box",
             {"field.reference.freestream_box: no valid grid point", "grid coordinates and units",
              "span x [-4, 5] y [0, 5] z [0, 5]"});
}

}  // namespace dtraj::test

namespace dtraj::test {

TEST_CASE("io case: units = \"US\" converts every dimensional input to SI with exact factors") {
  const Fixture f;
  const Case c = f.Read("units = \"US\"\n"
                        "[debris]\naero = \"block.aero\"\nmass = 2.0\ninertia = [0.01, 0.02, 0.025]\n"
                        "ref_area = 0.5\nref_lengths = [0.25, 0.5, 0.25]\n"
                        "[environment.wind]\nmodel = \"constant\"\nvelocity = [10, 0, 0]\n"
                        "[end]\nground_altitude = 100\n"
                        "[initial]\nposition = [0.0, 0.0, 1000.0]\nvelocity = [1, 2, 3]\n");
  CHECK(c.units == UnitSystem::kUS);
  const BodyParams<double>& b = c.releases[0].init.params;
  CHECK(b.mass_kg == 2.0 * 14.59390293720636);
  CHECK(b.I_B.m[4] == 0.02 * (14.59390293720636 * (0.3048 * 0.3048)));
  CHECK(b.ref_area_m2 == 0.5 * (0.3048 * 0.3048));
  CheckVec(b.ref_lengths_B, {0.25 * 0.3048, 0.5 * 0.3048, 0.25 * 0.3048});
  CHECK(b.ref_length_m == 0.5 * 0.3048);
  CHECK(c.model.dynamics.aero.axis_lengths);
  CheckVec(c.model.env.wind.v_ref_W, {10 * 0.3048, 0, 0});
  CHECK(c.model.end.ground_altitude_m == 100 * 0.3048);
  CheckVec(c.releases[0].init.x0.p_W(), {0, 0, 1000 * 0.3048});
  CheckVec(c.releases[0].init.x0.v_W(), {0.3048, 2 * 0.3048, 3 * 0.3048});
  // an SI default stays exactly itself
  CHECK(c.model.dynamics.aero.v_zero_mps == 1e-6);
  // equal per-axis lengths leave the one-length path on
  const Case same = f.Read(kDebris + "ref_lengths = [0.1, 0.1, 0.1]\n" + kInitial);
  CHECK_FALSE(same.model.dynamics.aero.axis_lengths);
}

TEST_CASE("io case: [earth] anchors W; geodetic release, NED velocity and Earth-relative rates") {
  const Fixture f;
  const Case c = f.Read(kDebris +
                        "[earth]\nmodel = \"wgs84\"\nlatitude_deg = 28.5\nlongitude_deg = -80.6\nheight = 3\n"
                        "azimuth_deg = 90\n"
                        "[environment.wind]\nmodel = \"constant\"\nframe = \"ned\"\nvelocity = [0, 5, 0]\n"
                        "[initial]\nlatitude_deg = 28.5\nlongitude_deg = -80.6\naltitude = 103\n"
                        "velocity_ned = [1, 2, 3]\neuler_deg = [30, 0, 0]\nbody_rates_frame = \"earth\"\n");
  const Environment& env = c.model.env;
  REQUIRE(env.earth.on);
  CHECK(env.earth.rotating);
  CHECK(env.wind.frame == WindFrame::kNed);
  const BodyState<double>& x = c.releases[0].init.x0;
  // 100 m straight above the anchor along its normal: W's z axis
  CHECK(std::fabs(x.p_W().x) < 1e-8);
  CHECK(std::fabs(x.p_W().y) < 1e-8);
  CHECK(x.p_W().z == doctest::Approx(100.0).epsilon(1e-10));  // the ECEF round trip: ulp(6.4e6 m) = 9e-10 m
  // velocity_ned (1, 2, 3) in W = east-north-up: (east, north, up) = (2, 1, -3)
  CHECK(x.v_W().x == doctest::Approx(2.0).epsilon(1e-12));
  CHECK(x.v_W().y == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(x.v_W().z == doctest::Approx(-3.0).epsilon(1e-12));
  // Euler angles relative to NED: yaw 30 from north
  const Quatd q_NB = Conj(NedFrameAt(env.earth, x.p_W())) * x.q_WB();
  CHECK(Euler321FromQuat(q_NB).psi * kRadToDeg == doctest::Approx(30.0).epsilon(1e-12));
  // zero rates relative to the Earth: w_B is the Earth rate in body axes
  const Vec3d w_E_B = RotateInv(ToMatrix(x.q_WB()), EarthRateW(env.earth));
  CHECK(Norm(x.w_B() - w_E_B) < 1e-20);
}

// A release on the ground (geodetic altitude 0) comes back from the W round
// trip within round-off of it, below it at some latitudes (-6.3e-13 m at 60
// and 89 deg): within the event tolerance it is on the ground, accepted by the
// reader and free to fly off it (issue 14 item 4).
TEST_CASE("io case: a release on the WGS-84 ground is accepted and flies off it at any latitude") {
  const Fixture f;
  for (const char* lat : {"0", "28.5", "60", "89", "-45"}) {
    CAPTURE(lat);
    const std::string earth = std::string("[earth]\nmodel = \"wgs84\"\nlatitude_deg = ") + lat + "\n";
    // on the anchor, and away from it (anchored at the equator)
    for (const std::string& e : {earth, std::string("[earth]\nmodel = \"wgs84\"\n")}) {
      const Case c = f.Read(kDebris + e + "[end]\nt_max = 0.5\n[initial]\nlatitude_deg = " + lat +
                            "\naltitude = 0\nvelocity_ned = [0, 0, -10]\n");
      const TrajectoryResult r = SimulateTrajectory(c.model, c.releases[0].init);
      CHECK(r.status == LaneStatus::kTimeLimit);
      CHECK(r.lane.t_s == 0.5);
      // below the ground by more than the tolerance is still refused
      CheckError(f, kDebris + e + "[initial]\nlatitude_deg = " + lat + "\naltitude = -1e-6\n", "[initial]",
                 {"starts below the ground"});
    }
  }
}

// Every type or range error quotes what the file holds at the key, as written:
// numbers keep their spelling, strings are quoted with control bytes escaped
// and long values cut (issue 14 item 10).
TEST_CASE("io case: an error quotes the offending value as written") {
  const Fixture f;
  CheckError(f, kDebris + kInitial + "[output]\nhistory_every = 100.0\n", "history_every",
             {"output.history_every: expected an integer, got 100.0"});
  CheckError(f, kDebris + kInitial + "[output]\nhistory_every = 1e2\n", "history_every",
             {"expected an integer, got 1e2"});
  CheckError(f, kDebris + kInitial + "[output]\nhistory = \"yes\"\n", "history =",
             {"output.history: expected true or false, got \"yes\""});
  CheckError(f, kDebris + kInitial + "[integrator]\ndt = true\n", "dt =", {"integrator.dt: expected a number, got true"});
  CheckError(f, kDebris + kInitial + "[integrator]\ndt = 1979-05-27\n", "dt =", {"got 1979-05-27"});
  CheckError(f, kDebris + kInitial + "[integrator]\nmethod = 4\n", "method", {"integrator.method: expected a string, got 4"});
  CheckError(f, kDebris + kInitial + "[integrator]\nmethod = \"rk\\u0001\\\"5\"\n", "method",
             {"unknown value \"rk\\x01\\\"5\""});
  const std::string long_name(200, 'z');
  const std::string msg = ErrorOf(f.WriteCase(kDebris + kInitial + "[integrator]\nmethod = \"" + long_name + "\"\n"));
  CHECK(msg.find("unknown value \"" + std::string(37, 'z') + "...\"") != std::string::npos);
  CHECK(msg.find(std::string(38, 'z')) == std::string::npos);
  CheckError(f, kDebris + "[initial]\nposition = [0, 0]\n", "position",
             {"initial.position: expected an array of 3 numbers", "got 2: [ 0, 0 ]"});
  CheckError(f, kDebris + "[initial]\nposition = \"up\"\n", "position", {"expected an array of numbers, got \"up\""});
  CheckError(f, "[debris]\naero = \"block.aero\"\nmass = 2\ninertia = [1, 2]\n" + kInitial, "inertia",
             {"debris.inertia: expected [Ixx, Iyy, Izz]", "got [ 1, 2 ]"});
  CheckError(f, kDebris + kInitial + "[environment]\nwind = 3\n", "wind", {"environment.wind: expected a table, got 3"});
  CheckError(f, kDebris + kInitial + "[end]\nt_max = -2.50\n", "t_max", {"end.t_max: expected a number > 0, got -2.5"});
}

TEST_CASE("io case: Earth-model key errors") {
  const Fixture f;
  const std::string earth = "[earth]\nmodel = \"wgs84\"\n";
  CheckError(f, kDebris + "[environment.wind]\nmodel = \"constant\"\nframe = \"ned\"\nvelocity = [1, 0, 0]\n" + kInitial,
             "frame", {"environment.wind.frame", "Earth model"});
  CheckError(f, kDebris + "[initial]\nvelocity_ned = [1, 0, 0]\nposition = [0, 0, 1]\n", "velocity_ned",
             {"initial.velocity_ned", "needs the Earth model"});
  CheckError(f, kDebris + earth + "[environment]\norigin_altitude = 3\n" + kInitial, "origin_altitude",
             {"environment.origin_altitude", "not used with the Earth model"});
  CheckError(f, kDebris + earth + "latitude_deg = 95\n" + kInitial, "latitude_deg", {"earth.latitude_deg", "[-90, 90]"});
  CheckError(f, kDebris + earth + "radius = 6e6\n" + kInitial, "radius", {"earth.radius", "only used with model = \"round\""});
  CheckError(f, kDebris + earth + "[initial]\nposition = [0, 0, 1]\naltitude = 3\n", "position",
             {"initial.position", "not both"});
  CheckError(f, kDebris + earth + "[initial]\nposition = [0, 0, 1]\nvelocity = [1, 0, 0]\nvelocity_ned = [1, 0, 0]\n",
             "velocity =", {"initial.velocity", "not both"});
  CheckError(f, kDebris + "ref_lengths = [0.1, 0, 0.1]\n" + kInitial, "ref_lengths", {"debris.ref_lengths", "> 0"});
  CheckError(f, kDebris + "ref_length = 0.1\nref_lengths = [0.1, 0.2, 0.1]\n" + kInitial, "ref_length =",
             {"debris.ref_length", "not both"});
}

}  // namespace dtraj::test

namespace dtraj::test {
namespace {

// ScenarioInputs: tables and meshes held in memory, named where a case text
// names files (what the Python package's dtraj.scenario passes).
TEST_CASE("io case: aero tables and meshes in memory are taken by name; other names are paths") {
  ScenarioInputs in;
  in.aero["<ball>"] = ParseAeroDatabase(kAeroText, "block.aero");
  in.meshes["<plate>"] = TriangleMesh{"plate", {{-5, -5, 1}, {5, -5, 1}, {5, 5, 1}, {-5, 5, 1}}, {{{0, 1, 2}}, {{0, 2, 3}}}};
  const std::string text = std::string("[debris]\naero = \"<ball>\"\nmass = 2.0\ninertia = [0.01, 0.02, 0.025]\n") +
                           kInitial + "[[surfaces]]\nname = \"deck\"\nmesh = \"<plate>\"\nscale = 2.0\n";
  const Case c = ParseCase(text, "/nowhere/case.toml", &in);
  REQUIRE(c.databases.size() == 1);
  CHECK(c.databases[0].ref_length_m == 0.1);
  CHECK(c.debris[0].aero_path == "<ball>");
  REQUIRE(c.facility);
  REQUIRE(c.surface_specs.size() == 1);
  CHECK(c.surface_specs[0].mesh == "<plate>");
  // scale applies to an in-memory mesh as to a file's: the plate spans +-10 m at z = 2 m
  SurfaceHit hit;
  REQUIRE(c.facility->FirstHit({9, 0, 5}, {9, 0, -5}, &hit));
  CHECK(hit.p_W.z == doctest::Approx(2.0).epsilon(1e-12));
  CHECK_FALSE(c.facility->FirstHit({11, 0, 5}, {11, 0, -5}, &hit));

  // a name not held is a path, which must exist
  std::string e;
  try {
    ParseCase(text, "/nowhere/case.toml", nullptr);
  } catch (const InputError& err) {
    e = err.what();
  }
  CHECK(e.find("/nowhere/case.toml:2:") != std::string::npos);
  CHECK(e.find("<ball>") != std::string::npos);
}

}  // namespace
}  // namespace dtraj::test
