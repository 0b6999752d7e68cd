// The ten NASA/TM-2015-218675 atmospheric check cases of examples/checkcases/
// (issue 7): every case file is read and flown to its end on the scalar
// reference path with its history, and the invariants that follow from the
// physics alone are checked. NASA's reference data are not available offline,
// so these are self-consistency checks, not a comparison with other tools.
#include <doctest/doctest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "io/case_reader.hpp"
#include "io/output_writers.hpp"
#include "io/units.hpp"
#include "kernel/atmosphere_us76.hpp"
#include "support/cli.hpp"

namespace dtraj::test {
namespace {

const std::string kCaseDir = std::string(DTRAJ_SOURCE_DIR) + "/examples/checkcases/";

struct Flown {
  Case c;
  TrajectoryResult r;
};

Flown Fly(const std::string& file) {
  Flown f{ReadCase(kCaseDir + file), {}};
  REQUIRE(f.c.releases.size() == 1);
  HistoryOptions h;
  h.enabled = true;
  h.every_n_steps = f.c.output.history_every;
  f.r = SimulateTrajectory(f.c.model, f.c.releases[0].init, h);
  return f;
}

// Every case flies 30 s at dt = 0.01 s with a row every 0.1 s.
void CheckRows(const Flown& f) {
  CHECK(f.r.status == LaneStatus::kTimeLimit);
  REQUIRE(f.r.history.size() == 301);
  for (std::size_t i = 0; i < f.r.history.size(); ++i) CHECK(f.r.history[i].t_s == doctest::Approx(0.1 * double(i)).epsilon(1e-12));
}

Vec3d FromEarthCentre(const EarthModel& e, const Vec3d& p_W) { return e.p_EoWo_W + p_W; }

}  // namespace

TEST_CASE("checkcases: all ten read in US units and fly 30 s with a row every 0.1 s") {
  const char* files[] = {"01_dragless_sphere.toml",          "02_tumbling_brick.toml",
                         "03_tumbling_brick_damping.toml",   "04_sphere_round_nonrotating.toml",
                         "05_sphere_round_rotating.toml",    "06_sphere_wgs84.toml",
                         "07_sphere_steady_wind.toml",       "08_sphere_wind_shear.toml",
                         "09_sphere_eastward.toml",          "10_sphere_northward.toml"};
  for (const char* file : files) {
    INFO(file);
    const Flown f = Fly(file);
    CHECK(f.c.units == UnitSystem::kUS);
    CHECK(f.c.model.env.earth.on);
    CheckRows(f);
    // the history is written in US units with the Earth columns
    std::ostringstream os;
    WriteHistoryCsv(os, f.c.model.env, f.r.history, f.c.units);
    const std::string text = os.str();
    const std::string header = text.substr(0, text.find('\n'));
    CHECK(header.rfind("t_s,x_ft,y_ft,z_ft,vx_ftps,vy_ftps,vz_ftps,", 0) == 0);
    CHECK(header.find(",altitude_ft,wall_distance_ft,lat_deg,lon_deg,vn_ftps,ve_ftps,vd_ftps,eci_x_ft,") !=
          std::string::npos);
    CHECK(header.find(",density_slugpft3,pressure_psf,temperature_R,sound_speed_ftps") != std::string::npos);
  }
}

TEST_CASE("checkcases 1: the dragless sphere keeps the Jacobi integral of the rotating frame") {
  const Flown f = Fly("01_dragless_sphere.toml");
  CheckRows(f);
  const EarthModel& e = f.c.model.env.earth;
  REQUIRE(e.rotating);
  REQUIRE(e.j2 > 0.0);
  // C = 1/2 |v_W|^2 - U - 1/2 |w x r|^2, with U the J2 potential
  // U = GM/r (1 - J2 (a/r)^2 (3 z^2/r^2 - 1)/2), is constant in the Earth-fixed frame.
  auto jacobi = [&](const HistoryRow& row) {
    const Vec3d r = FromEarthCentre(e, row.x.p_W());
    const double rn = Norm(r), z = Dot(r, e.k_W);
    const double U = e.gm_m3ps2 / rn * (1.0 - e.j2 * (e.a_m / rn) * (e.a_m / rn) * (3.0 * z * z / (rn * rn) - 1.0) / 2.0);
    const Vec3d wr = Cross(e.w_IE_W, r);
    return 0.5 * Dot(row.x.v_W(), row.x.v_W()) - U - 0.5 * Dot(wr, wr);
  };
  const double c0 = jacobi(f.r.history.front());
  double worst = 0.0;
  for (const HistoryRow& row : f.r.history) worst = std::max(worst, std::fabs(jacobi(row) - c0));
  // the sphere falls ~4.4 km (U changes by 4.3e4 J/kg); RK4 at 0.01 s keeps C to
  // round-off of U (6.3e7 J/kg * eps = 1.4e-8 J/kg per evaluation) times the steps
  MESSAGE("case 1: max |C - C0| = " << worst << " J/kg over 30 s (C0 = " << c0 << ")");
  CHECK(worst < 1e-6);  // measured 2.2e-8
  // and it fell 14,400 ft in 30 s: a vacuum fall with the apparent gravity at the
  // equator near 7 km, 9.780 - 3.086e-6 h = 9.758 m/s^2, to 1e-3
  const double h_end_ft = f.r.history.back().altitude_m / kFoot_m;
  CHECK(h_end_ft == doctest::Approx(30000.0 - 0.5 * 9.758 / kFoot_m * 900.0).epsilon(1e-3));
}

TEST_CASE("checkcases 2: the torque-free brick keeps its rotational energy and inertial angular momentum") {
  const Flown f = Fly("02_tumbling_brick.toml");
  CheckRows(f);
  const EarthModel& e = f.c.model.env.earth;
  const BodyParams<double>& b = f.c.releases[0].init.params;
  auto energy = [&](const HistoryRow& row) {
    const Vec3d w = row.x.w_B();
    return 0.5 * Dot(w, b.I_B * w);
  };
  // H_I = R_IE(t) R_EW R_WB I w_B, R_IE(t) the Earth's turn omega t about z
  auto momentum = [&](const HistoryRow& row) {
    const Vec3d H_W = Rotate(ToMatrix(row.x.q_WB()), b.I_B * row.x.w_B());
    const Vec3d H_E = e.R_EW * H_W;
    const double a = e.omega_radps * row.t_s, c = std::cos(a), s = std::sin(a);
    return Vec3d{c * H_E.x - s * H_E.y, s * H_E.x + c * H_E.y, H_E.z};
  };
  const double T0 = energy(f.r.history.front());
  const Vec3d H0 = momentum(f.r.history.front());
  double dT = 0.0, dH = 0.0;
  for (const HistoryRow& row : f.r.history) {
    dT = std::max(dT, std::fabs(energy(row) - T0) / T0);
    dH = std::max(dH, Norm(momentum(row) - H0) / Norm(H0));
  }
  MESSAGE("case 2: max relative change of T = " << dT << ", of |H_I - H_I0| / |H_I0| = " << dH);
  // RK4 at 0.01 s on rates of ~0.6 rad/s: (w h)^4 ~ 1e-10 per unit time
  CHECK(dT < 1e-8);
  CHECK(dH < 1e-8);
  // the rates really tumble (the intermediate axis makes them change)
  CHECK(Norm(f.r.history.back().x.w_B() - f.r.history.front().x.w_B()) > 1e-2);
}

TEST_CASE("checkcases 3: the damping-only brick loses rotational energy") {
  const Flown f = Fly("03_tumbling_brick_damping.toml");
  CheckRows(f);
  CHECK(f.c.model.dynamics.aero.axis_lengths);
  const Vec3d L = f.c.releases[0].init.params.ref_lengths_B;
  CHECK(L.x == doctest::Approx(0.33333 * kFoot_m));
  CHECK(L.y == doctest::Approx(0.66667 * kFoot_m));
  CHECK(L.z == doctest::Approx(0.33333 * kFoot_m));
  const BodyParams<double>& b = f.c.releases[0].init.params;
  double prev = 1e300;
  for (const HistoryRow& row : f.r.history) {
    // no static loads: the rates relative to the air are only damped (energy decreases
    // up to the tiny Earth-rate terms)
    const Vec3d w = row.x.w_B();
    const double T = 0.5 * Dot(w, b.I_B * w);
    CHECK(T <= prev * (1.0 + 1e-9));
    prev = T;
    // no static force: the aero force is zero
    CHECK(Norm(row.aero.F_B) == 0.0);
  }
  const Vec3d w0 = f.r.history.front().x.w_B(), w1 = f.r.history.back().x.w_B();
  MESSAGE("case 3: |w| from " << Norm(w0) * kRadToDeg << " to " << Norm(w1) * kRadToDeg << " deg/s");
  CHECK(Norm(w1) < 0.9 * Norm(w0));
}

TEST_CASE("checkcases 4: the sphere on a round non-rotating Earth falls as a 1-D vertical drop") {
  const Flown f = Fly("04_sphere_round_nonrotating.toml");
  CheckRows(f);
  const EarthModel& e = f.c.model.env.earth;
  REQUIRE_FALSE(e.rotating);
  // h'' = -GM/(R + h)^2 + D/m, D = 1/2 rho(h) v^2 S CD against the motion; RK4 at the same step
  const double GM = e.gm_m3ps2, R = e.a_m;
  const double m = 1.0 * kSlug_kg, S = 0.1963495 * kFoot_m * kFoot_m, CD = 0.1;
  auto accel = [&](double h, double v) {
    MaskOf<double> clamped = false;
    const double rho = Us76(h, &clamped).rho;
    return -GM / ((R + h) * (R + h)) - 0.5 * rho * v * std::fabs(v) * S * CD / m;
  };
  double h = 30000.0 * kFoot_m, v = 0.0;
  const double dt = 0.01;
  double worst_h = 0.0, worst_v = 0.0, worst_lateral = 0.0;
  for (std::size_t row = 0; row < f.r.history.size(); ++row) {
    const HistoryRow& r = f.r.history[row];
    worst_h = std::max(worst_h, std::fabs(r.altitude_m - h));
    worst_v = std::max(worst_v, std::fabs(r.x.v_W().z - v));
    worst_lateral = std::max(worst_lateral, std::hypot(r.x.p_W().x, r.x.p_W().y));
    for (int k = 0; k < 10; ++k) {
      const double k1v = accel(h, v), k1h = v;
      const double k2v = accel(h + 0.5 * dt * k1h, v + 0.5 * dt * k1v), k2h = v + 0.5 * dt * k1v;
      const double k3v = accel(h + 0.5 * dt * k2h, v + 0.5 * dt * k2v), k3h = v + 0.5 * dt * k2v;
      const double k4v = accel(h + dt * k3h, v + dt * k3v), k4h = v + dt * k3v;
      h += dt / 6.0 * (k1h + 2.0 * k2h + 2.0 * k3h + k4h);
      v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
  }
  MESSAGE("case 4: vs the 1-D drop: max |dh| = " << worst_h << " m, max |dv| = " << worst_v
                                                 << " m/s, max lateral drift = " << worst_lateral
                                                 << " m; final h = " << h / kFoot_m << " ft");
  // [aero] forces = "drag": the same drag along the relative wind, the same RK4
  // steps, so the two agree to round-off of positions ~6.4e6 m from the Earth's
  // centre (1e-9 m per ulp) accumulated over 3000 steps (measured: 6.4e-9 m,
  // 8.7e-10 m/s, 1.6e-9 m)
  CHECK(worst_h < 1e-6);
  CHECK(worst_v < 1e-7);
  CHECK(worst_lateral < 1e-6);
}

TEST_CASE("checkcases 9 and 10: the launches start at latitude 0, longitude 0 with the given NED velocity") {
  struct Expect {
    const char* file;
    Vec3d v_ned_ftps;
    double psi_deg;
  };
  for (const Expect& x : {Expect{"09_sphere_eastward.toml", {0, 1000, -1000}, 90.0},
                          Expect{"10_sphere_northward.toml", {1000, 0, -1000}, 0.0}}) {
    INFO(x.file);
    const Flown f = Fly(x.file);
    CheckRows(f);
    std::ostringstream os;
    WriteHistoryCsv(os, f.c.model.env, {f.r.history.front()}, f.c.units);
    std::istringstream in(os.str());
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);
    auto split = [](const std::string& s) {
      std::vector<std::string> out;
      std::istringstream ss(s);
      for (std::string t; std::getline(ss, t, ',');) out.push_back(t);
      return out;
    };
    const std::vector<std::string> names = split(header), values = split(row);
    REQUIRE(names.size() == values.size());
    auto col = [&](const std::string& name) {
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return std::stod(values[i]);
      FAIL("no column " << name);
      return 0.0;
    };
    CHECK(col("t_s") == 0.0);
    CHECK(std::fabs(col("lat_deg")) < 1e-12);
    CHECK(std::fabs(col("lon_deg")) < 1e-12);
    CHECK(std::fabs(col("altitude_ft")) < 1e-6);
    CHECK(col("vn_ftps") == doctest::Approx(x.v_ned_ftps.x).epsilon(1e-12));
    CHECK(col("ve_ftps") == doctest::Approx(x.v_ned_ftps.y).epsilon(1e-12));
    CHECK(col("vd_ftps") == doctest::Approx(x.v_ned_ftps.z).epsilon(1e-12));
    CHECK(col("psi_deg") == doctest::Approx(x.psi_deg).epsilon(1e-12));
    CHECK(std::fabs(col("theta_deg")) < 1e-9);
    CHECK(std::fabs(col("phi_deg")) < 1e-9);
    // zero rates relative to the Earth: the inertial body rates are the Earth rate
    const Vec3d w_B = f.r.history.front().x.w_B();
    CHECK(Norm(w_B) == doctest::Approx(kWgs84Omega_radps).epsilon(1e-12));
    // ECI velocity at t = 0: the Earth-relative one plus omega x r (east, 1524 ft/s at the equator)
    const double omega_r_ftps = kWgs84Omega_radps * kWgs84A_m / kFoot_m;
    CHECK(col("eci_vy_ftps") == doctest::Approx(x.v_ned_ftps.y + omega_r_ftps).epsilon(1e-9));
    CHECK(col("eci_vx_ftps") == doctest::Approx(-x.v_ned_ftps.z).epsilon(1e-9));  // up is +x_I at (0, 0)
    CHECK(col("eci_vz_ftps") == doctest::Approx(x.v_ned_ftps.x).epsilon(1e-9));   // north is +z_I
    CHECK(col("eci_x_ft") == doctest::Approx(kWgs84A_m / kFoot_m).epsilon(1e-12));
  }
}

TEST_CASE("checkcases: dtraj run writes the summary in the case's units, Euler angles relative to local NED") {
  TempDir dir;
  const Result r = Dtraj(dir, "run " + Quote(kCaseDir + "09_sphere_eastward.toml") + " --out " + Quote(dir / "out"));
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const std::vector<std::string> lines = Lines(ReadText(dir / "out/summary.csv"));
  REQUIRE(lines.size() == 2);
  CHECK(lines[0].find(",x_ft,y_ft,z_ft,vx_ftps,vy_ftps,vz_ftps,") != std::string::npos);
  CHECK(lines[0].find(",max_cross_range_ft") != std::string::npos);
  // the summary's end state is the history's last row, in the same units
  const std::vector<std::string> hist = Lines(ReadText(dir / "out/trajectories/" + Split(lines[1])[0] + ".csv"));
  const std::vector<std::string> last = Split(hist.back()), end = Split(lines[1]);
  CHECK(std::stod(end[4]) == doctest::Approx(std::stod(last[1])).epsilon(1e-12));  // x_ft
  CHECK(std::stod(end[9]) == doctest::Approx(std::stod(last[6])).epsilon(1e-12));  // vz_ftps
}

}  // namespace dtraj::test
