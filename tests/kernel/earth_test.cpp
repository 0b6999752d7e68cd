// The Earth model (kernel/earth.hpp; docs/physics.md §4, issue 7): geodetic <->
// ECEF conversions, the anchor frame, J2 gravity against Somigliana, the flat
// default, and the batch engine against the scalar path with the model on.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "kernel/ensemble.hpp"
#include "support/native_lanes.hpp"
#include "support/simd_targets.hpp"
#include "support/lane_groups.hpp"
#include "support/models.hpp"

namespace dtraj::test {
namespace {

using LD = long double;

EarthModel Wgs84(double lat_deg, double lon_deg, double h_m, double azimuth_deg, bool rotating = true,
                 EarthGravity g = EarthGravity::kJ2) {
  EarthSpec s;
  s.shape = EarthShape::kWgs84;
  s.rotating = rotating;
  s.gravity = g;
  s.anchor = {lat_deg * kDegToRad, lon_deg * kDegToRad, h_m};
  s.azimuth_rad = azimuth_deg * kDegToRad;
  return MakeEarthModel(s);
}

// Independent geodetic -> ECEF of the test, in long double, on the model's
// ellipsoid (a_m, b_m).
void EcefLD(const EarthModel& e, const Geodetic& g, LD out[3]) {
  const LD a = e.a_m, q = LD(e.b_m) / a, e2 = 1 - q * q;
  const LD s = std::sin(LD(g.lat_rad)), c = std::cos(LD(g.lat_rad));
  const LD N = a / std::sqrt(1 - e2 * s * s);
  out[0] = (N + g.h_m) * c * std::cos(LD(g.lon_rad));
  out[1] = (N + g.h_m) * c * std::sin(LD(g.lon_rad));
  out[2] = (N * (1 - e2) + g.h_m) * s;
}

LD Dist(const LD a[3], const LD b[3]) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

const std::vector<double> kLatsDeg = {-90, -89.9999, -89, -75, -60, -45, -28.5, -10, -1e-9, 0, 1e-9, 5,
                                      28.5, 45, 52.3, 60, 75, 88, 89.9999, 90};
const std::vector<double> kLonsDeg = {-180, -179.99, -135, -90, -45, -1e-7, 0, 1e-7, 30, 90, 120, 179.99, 180};
const std::vector<double> kHeights = {-1e4, -100, 0, 1e-3, 1, 1e3, 9144, 3e4, 1e5, 3e5, 1e6};

}  // namespace

TEST_CASE("the flat Earth is the default and stays off") {
  const Environment env;
  CHECK_FALSE(env.earth.on);
  CHECK_FALSE(env.earth.rotating);
  CHECK_FALSE(MakeEarthModel(EarthSpec{}).on);
  CHECK(env.up_W().z == 1.0);
  CHECK(Altitude(env, Vec3d{1, 2, 3}) == 3.0);
}

TEST_CASE("geodetic -> ECEF -> geodetic round trip over latitudes, longitudes and heights") {
  EarthSpec round_spec;
  round_spec.shape = EarthShape::kRound;
  for (const EarthModel& e : {Wgs84(0, 0, 0, 0), MakeEarthModel(round_spec)}) {
    LD worst_h = 0, worst_pos = 0, worst_lane_h = 0;
    for (double lat : kLatsDeg)
      for (double lon : kLonsDeg)
        for (double h : kHeights) {
          const Geodetic g{lat * kDegToRad, lon * kDegToRad, h};
          const Vec3d r_E = EcefFromGeodetic(e, g);
          const Geodetic back = GeodeticFromEcef(e, r_E);
          // the round trip as a distance: both coordinate triples mapped to
          // ECEF by the test's own long double conversion
          LD want[3], got[3];
          EcefLD(e, g, want);
          EcefLD(e, back, got);
          const LD d_h = std::fabs(LD(back.h_m) - LD(h));
          const LD d = Dist(want, got);
          worst_h = std::max(worst_h, d_h);
          worst_pos = std::max(worst_pos, d);
          // The tolerance, 1e-9 m, is the issue's. What it leaves: the ECEF
          // point is rounded once (<= sqrt(3)/2 ulp(6.4e6 m) = 8.1e-10 m
          // along any direction), and the recovered angles, correctly rounded
          // from long double, are within 1e-16 rad of the input angles, so
          // they come back exactly or one ulp off. One ulp of a radian angle
          // of magnitude >= 1 is 2.2e-16 rad = 1.4e-9 m on the Earth's
          // surface (4.4e-16 rad = 2.8e-9 m for |lon| >= 2): where an angle
          // comes back one ulp off, its own spacing, not the conversion,
          // bounds the error, and the check allows that spacing.
          const LD ulp_lat = std::nextafter(std::fabs(g.lat_rad), 10.0) - std::fabs(g.lat_rad);
          const LD ulp_lon = std::nextafter(std::fabs(g.lon_rad), 10.0) - std::fabs(g.lon_rad);
          const LD repr = (back.lat_rad == g.lat_rad ? 0 : ulp_lat * (e.a_m * 1.01L + h)) +
                          (back.lon_rad == g.lon_rad ? 0 : ulp_lon * (e.a_m + h) * std::cos(LD(g.lat_rad)));
          CHECK(double(d_h) <= 1e-9);
          CHECK(double(d) <= 1e-9 + double(repr));
          // the lane kernel's height (double arithmetic) from the same rounded point
          const double h_lane = GeodeticPointFromEcef<double>(e, r_E).h_m;
          worst_lane_h = std::max(worst_lane_h, std::fabs(LD(h_lane) - LD(back.h_m)));
          CHECK(std::fabs(h_lane - back.h_m) <= 1e-9);
        }
    MESSAGE("round trip (a = " << e.a_m << "): height " << double(worst_h) << " m, position " << double(worst_pos)
                               << " m; lane-kernel height vs long double " << double(worst_lane_h) << " m (tolerance 1e-9 m)");
    // the lane kernel's own error stays well below ulp(a) = 9.3e-10 m (measured
    // 3.5e-10 m; without the rounding error of p = sqrt(p^2) in p - a cos beta, 7.4e-10 m)
    CHECK(double(worst_lane_h) <= 6e-10);
  }
}

TEST_CASE("ECEF -> geodetic -> ECEF: the lane kernel's height and NED axes at random points") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const EarthModel e = Wgs84(28.5, -80.6, 3.0, 30.0);
  double worst_h = 0, worst_axes = 0;
  for (int i = 0; i < 20000; ++i) {
    // within 15 deg (1700 km) of the anchor, h in [-1e4, 1e6] m: W coordinates
    // up to ~2e6 m, whose own spacing (2.3e-10 m) stays below the tolerance
    const double h = 4.95e5 + 5.05e5 * u(rng);
    const Geodetic g{(28.5 + 15 * u(rng)) * kDegToRad, (-80.6 + 15 * u(rng)) * kDegToRad, h};
    const Vec3d p_W = WorldFromGeodetic(e, g);
    const Geodetic ref = GeodeticFromWorld(e, p_W);
    const GeodeticPoint<double> k = GeodeticPointFromWorld(e, p_W);
    worst_h = std::max(worst_h, std::fabs(k.h_m - ref.h_m));
    const Mat3d R = NedAxesW(e, k);
    // the down axis is the ellipsoid normal of the point (along -grad of the ellipsoid
    // function through it) and the axes are orthonormal
    const Vec3d N{R.m[0], R.m[3], R.m[6]}, E{R.m[1], R.m[4], R.m[7]}, D{R.m[2], R.m[5], R.m[8]};
    const double lat = Atan2(k.tan_num, k.tan_den);
    worst_axes = std::max({worst_axes, std::fabs(Dot(N, E)), std::fabs(Dot(N, D)), std::fabs(Norm(D) - 1.0),
                           Norm(Cross(N, E) - D), std::fabs(lat - ref.lat_rad)});
  }
  MESSAGE("lane kernel vs long double: height " << worst_h << " m, axes/latitude " << worst_axes);
  CHECK(worst_h <= 1e-9);
  CHECK(worst_h <= 7e-10);  // measured 4.7e-10 m; 9.3e-10 m without p's rounding error (above)
  CHECK(worst_axes <= 1e-15);
}

// Far points: an iteration multiplies the size of the unnormalised (C, S) by
// about its cube times r/a; unless it is rescaled, a point at 1e20 m came back
// at height 0 and one at 1e30 m as NaN. Every lane width gives the scalar
// path's bits there too.
TEST_CASE_TEMPLATE("the lane kernel's geodetic solution of far points: the long double one, every lane width", V,
                   FixedLanes<2>, SimdD) {
  constexpr int W = LaneTraits<V>::kWidth;
  const EarthModel e = Wgs84(0, 0, 0, 0);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 400; ++n) {
    alignas(64) double x[W], y[W], z[W];
    for (int i = 0; i < W; ++i) {
      const double r = std::pow(10.0, 7.0 + 143.0 * (u(rng) + 1.0) / 2.0);  // 1e7 .. 1e150 m
      const double lat = 1.5707963267948966 * u(rng), lon = 3.141592653589793 * u(rng);
      x[i] = r * std::cos(lat) * std::cos(lon), y[i] = r * std::cos(lat) * std::sin(lon), z[i] = r * std::sin(lat);
    }
    const GeodeticPoint<V> g = GeodeticPointFromEcef(e, Vec3<V>{LoadLanes<V>(x), LoadLanes<V>(y), LoadLanes<V>(z)});
    alignas(64) double h[W], cl[W], sl[W];
    StoreLanes(g.h_m, h);
    StoreLanes(g.cos_lat, cl);
    StoreLanes(g.sin_lat, sl);
    for (int i = 0; i < W; ++i) {
      const Vec3d r_E{x[i], y[i], z[i]};
      const Geodetic ref = GeodeticFromEcef(e, r_E);
      const GeodeticPoint<double> s = GeodeticPointFromEcef<double>(e, r_E);
      INFO("r = " << Norm(r_E) << " m");
      REQUIRE(std::isfinite(h[i]));
      CHECK(std::fabs(h[i] - ref.h_m) <= 1e-15 * std::fabs(ref.h_m));
      CHECK(std::fabs(std::atan2(sl[i], cl[i]) - ref.lat_rad) <= 1e-15);
      CHECK(std::memcmp(&h[i], &s.h_m, sizeof(double)) == 0);
      CHECK(std::memcmp(&cl[i], &s.cos_lat, sizeof(double)) == 0);
      CHECK(std::memcmp(&sl[i], &s.sin_lat, sizeof(double)) == 0);
    }
  }
}

TEST_CASE("the anchor: W = ENU rotated by the azimuth, the normal through the anchor") {
  const double lat = 30 * kDegToRad, lon = 40 * kDegToRad;
  SUBCASE("azimuth 90 deg: W is east-north-up") {
    const EarthModel e = Wgs84(30, 40, 100, 90);
    const double* R = e.R_EW.m;  // columns x_W, y_W, z_W in E
    const Vec3d east{-std::sin(lon), std::cos(lon), 0}, north{-std::sin(lat) * std::cos(lon),
                                                               -std::sin(lat) * std::sin(lon), std::cos(lat)};
    CHECK(Norm(Vec3d{R[0], R[3], R[6]} - east) <= 1e-15);
    CHECK(Norm(Vec3d{R[1], R[4], R[7]} - north) <= 1e-15);
    CHECK(Norm(Cross(east, north) - Vec3d{R[2], R[5], R[8]}) <= 1e-15);
  }
  SUBCASE("azimuth 30 deg: north = (cos A, sin A, 0), east = (sin A, -cos A, 0), down = -z_W in W") {
    const double A = 30 * kDegToRad;
    const EarthModel e = Wgs84(30, 40, 100, 30);
    const Mat3d R = ToMatrix(NedFrameAt(e, {0, 0, 0}));  // R_WN
    CHECK(Norm(Vec3d{R.m[0], R.m[3], R.m[6]} - Vec3d{std::cos(A), std::sin(A), 0}) <= 1e-15);
    CHECK(Norm(Vec3d{R.m[1], R.m[4], R.m[7]} - Vec3d{std::sin(A), -std::cos(A), 0}) <= 1e-15);
    CHECK(Norm(Vec3d{R.m[2], R.m[5], R.m[8]} - Vec3d{0, 0, -1}) <= 1e-15);
    // a body with B = (x_W, -y_W, -z_W) (level, nose along x_W) has yaw A relative to NED
    const Quatd q_WB{0, 1, 0, 0};
    const Euler321 ang = Euler321FromQuat(Conj(NedFrameAt(e, {0, 0, 0})) * q_WB);
    CHECK(std::fabs(ang.psi - A) <= 1e-15);
    CHECK(std::fabs(ang.theta) <= 1e-15);
    CHECK(std::fabs(ang.phi) <= 1e-15);
    // the level frame of the environment is NED with the model on
    Environment env;
    env.earth = e;
    CHECK(AttitudeError(LevelFrameAt(env, {0, 0, 0}), NedFrameAt(e, {0, 0, 0})) == 0.0);
    // Earth rate: omega (cos lat north + sin lat up)
    const Vec3d w = EarthRateW(e), want = kWgs84Omega_radps * Vec3d{std::cos(lat) * std::cos(A),
                                                                     std::cos(lat) * std::sin(A), std::sin(lat)};
    CHECK(Norm(w - want) <= 1e-20);
  }
  SUBCASE("points on the anchor's normal keep its latitude and longitude") {
    const EarthModel e = Wgs84(30, 40, 100, 17);
    for (double dz : {-1e4, 0.0, 1234.5, 1e6}) {
      const Geodetic g = GeodeticFromWorld(e, {0, 0, dz});
      CHECK(std::fabs(g.lat_rad - lat) <= 2e-16);
      CHECK(std::fabs(g.lon_rad - lon) <= 2e-16);
      CHECK(std::fabs(g.h_m - (100 + dz)) <= 1e-9);
      CHECK(std::fabs(GeodeticPointFromWorld(e, Vec3d{0, 0, dz}).h_m - (100 + dz)) <= 1e-9);
      const Vec3d p = WorldFromGeodetic(e, {lat, lon, 100 + dz});
      CHECK(Norm(p) - std::fabs(dz) <= 2e-9);
    }
    Environment env;
    env.earth = e;
    CHECK(std::fabs(Altitude(env, Vec3d{0, 0, 50}) - 150.0) <= 1e-9);
  }
}

TEST_CASE("round Earth: height |r| - R, inverse-square gravitation GM/r^2") {
  EarthSpec s;
  s.shape = EarthShape::kRound;
  s.gravity = EarthGravity::kInverseSquare;
  s.anchor = {0.3, -1.2, 50.0};
  const EarthModel e = MakeEarthModel(s);
  CHECK(e.b_m == e.a_m);
  const Vec3d p_W{1e4, -3e4, 2e3};
  const Vec3d r = e.p_EoWo_W + p_W;
  CHECK(std::fabs(GeodeticPointFromWorld(e, p_W).h_m - (Norm(r) - kRoundEarthRadius_m)) <= 1e-8);
  const Vec3d g = EarthGravitationW(e, p_W);
  CHECK(RelErr(Norm(g), kWgs84Gm_m3ps2 / Dot(r, r)) <= 1e-15);
  CHECK(Norm(Cross(g, r)) <= 1e-15 * Norm(g) * Norm(r));
}

TEST_CASE("J2 gravity against Somigliana (the check table of docs/verification.md §5)") {
  struct Row {
    double lat_deg, somigliana0, somigliana1000, j2_centrifugal;
  };
  const Row rows[] = {{0, 9.7803253, 9.7772384, 9.7802816},
                      {28.5, 9.7920925, 9.7890065, 9.7921214},
                      {45, 9.8061978, 9.8031129, 9.8062457},
                      {90, 9.8321849, 9.8291023, 9.8320668}};
  // the published constants: gamma_e and gamma_p to 1e-9 relative
  CHECK(RelErr(SomiglianaGravity(0, 0), kWgs84GammaE_mps2) <= 1e-9);
  CHECK(RelErr(SomiglianaGravity(kPi / 2, 0), 9.8321849378) <= 1e-9);
  double worst_table = 0, worst_diff = 0;
  for (const Row& r : rows) {
    CAPTURE(r.lat_deg);
    // the table prints 8 digits: its values are within 5e-8 m/s^2 of ours
    CHECK(std::fabs(SomiglianaGravity(r.lat_deg * kDegToRad, 0) - r.somigliana0) <= 5e-8);
    CHECK(std::fabs(SomiglianaGravity(r.lat_deg * kDegToRad, 1000) - r.somigliana1000) <= 5e-8);
    for (double h : {0.0, 1000.0}) {
      // |J2 gravitation + centrifugal| at a point of latitude lat and height h, from W
      const EarthModel e = Wgs84(r.lat_deg, 0, h, 0);
      const Vec3d g = ApparentGravityW(e, {0, 0, 0});
      if (h == 0) {
        CHECK(std::fabs(Norm(g) - r.j2_centrifugal) <= 5e-8);
        worst_table = std::max(worst_table, std::fabs(Norm(g) - r.j2_centrifugal));
      }
      // J2 vs Somigliana within 2e-4 (the J4-and-higher terms)
      const double diff = Norm(g) - SomiglianaGravity(r.lat_deg * kDegToRad, h);
      CHECK(std::fabs(diff) <= 2e-4);
      worst_diff = std::max(worst_diff, std::fabs(diff));
      // the same from the ECEF formulas of docs/physics.md §4, evaluated directly
      const Vec3d rE = EcefFromGeodetic(e, {r.lat_deg * kDegToRad, 0, h});
      const double R = Norm(rE), c = 1.5 * kWgs84J2 * (kWgs84A_m / R) * (kWgs84A_m / R), z2 = rE.z * rE.z / (R * R);
      const double k = -kWgs84Gm_m3ps2 / (R * R * R), w2 = kWgs84Omega_radps * kWgs84Omega_radps;
      const Vec3d gE{k * rE.x * (1 + c * (1 - 5 * z2)) + w2 * rE.x, k * rE.y * (1 + c * (1 - 5 * z2)) + w2 * rE.y,
                     k * rE.z * (1 + c * (3 - 5 * z2))};
      CHECK(std::fabs(Norm(gE) - Norm(g)) <= 1e-13);
    }
  }
  MESSAGE("|J2 + centrifugal| vs the table: " << worst_table << " m/s^2 (5e-8); vs Somigliana: " << worst_diff
                                              << " m/s^2 (2e-4)");
}

TEST_CASE("inertial (ECI) state of a point at rest on the Earth") {
  const EarthModel e = Wgs84(10, 20, 0, 45);
  const InertialState s0 = InertialFromWorld(e, 0.0, {0, 0, 0}, {0, 0, 0});
  CHECK(Norm(s0.p_I - e.p_EoWo_E) == 0.0);
  const double p = std::hypot(e.p_EoWo_E.x, e.p_EoWo_E.y);
  CHECK(RelErr(Norm(s0.v_I), kWgs84Omega_radps * p) <= 1e-15);
  const double t = 3600.0;
  const InertialState s = InertialFromWorld(e, t, {0, 0, 0}, {0, 0, 0});
  CHECK(std::fabs(Norm(s.p_I) - Norm(s0.p_I)) <= 1e-8);
  CHECK(std::fabs(std::atan2(s.p_I.y, s.p_I.x) - std::atan2(s0.p_I.y, s0.p_I.x) - kWgs84Omega_radps * t) <= 1e-15);
}

TEST_CASE("invalid Earth specs are refused at load time") {
  EarthSpec s;
  s.shape = EarthShape::kWgs84;
  s.anchor.lat_rad = 2.0;
  CHECK_THROWS_AS(MakeEarthModel(s), std::invalid_argument);
  s.anchor.lat_rad = 0.0;
  s.shape = EarthShape::kRound;
  s.round_radius_m = -1.0;
  CHECK_THROWS_AS(MakeEarthModel(s), std::invalid_argument);
}

// --- batch engine against the scalar path with the Earth model on -------------

namespace {

SimulationModel EarthPadModel(Method method, EarthShape shape) {
  SimulationModel m = BaseModel({0, 0, -kStandardGravity}, 0.01, 12.0);
  m.env.atmosphere = AtmosphereKind::kUs76;
  m.env.wind.kind = WindKind::kPowerLaw;
  m.env.wind.frame = WindFrame::kNed;
  m.env.wind.v_ref_W = {3.0, 8.0, 0.0};  // north, east, down
  PrepareWind(m.env.wind);
  EarthSpec s;
  s.shape = shape;
  s.anchor = {28.5 * kDegToRad, -80.6 * kDegToRad, 2.0};
  s.azimuth_rad = 0.4;
  m.env.earth = MakeEarthModel(s);
  m.integrator.method = method;
  for (int i = 0; i < 13; ++i) m.integrator.tol.abs[i] = m.integrator.tol.rel[i] = 1e-7;
  m.integrator.dt_max_s = 0.2;
  m.end.ground = true;
  m.end.ground_altitude_m = 2.0;
  m.tables.Add(TumblingBodyAero());
  m.tables.Add(MakeSphereDatabase({0.0, 1.0}, {0.45, 0.9}, 0.01, 0.1, 15.0, 15.0, "test"));
  return m;
}

}  // namespace

TEST_CASE_TEMPLATE("Earth model on: every lane width flies each body exactly like the scalar path", V, FixedLanes<2>,
                   FixedLanes<4>, SimdD) {
  constexpr int W = LaneTraits<V>::kWidth;
  for (EarthShape shape : {EarthShape::kWgs84, EarthShape::kRound})
    for (Method method : {Method::kRk4, Method::kRk4Doubling, Method::kDormandPrince54}) {
      const SimulationModel m = EarthPadModel(method, shape);
      const std::vector<BodyInit> bodies = RandomBodies(W, 31u + static_cast<unsigned>(W));
      const std::vector<LaneIntegrator<double>> lanes = FlyGroup<V>(m, bodies);
      for (int j = 0; j < W; ++j) {
        LaneIntegrator<double> a = lanes[static_cast<std::size_t>(j)];
        LaneIntegrator<double> b = SimulateTrajectory(m, bodies[static_cast<std::size_t>(j)]).lane;
        CHECK(b.status == double(LaneStatus::kGround));
        std::vector<double> va, vb;
        ForEachLaneValue(a, [&](double& x) { va.push_back(x); });
        ForEachLaneValue(b, [&](double& x) { vb.push_back(x); });
        for (std::size_t i = 0; i < va.size(); ++i) CHECK(Same(va[i], vb[i]));
      }
    }
}

TEST_CASE("Earth model on: the batch engine equals the scalar path bit for bit, on every SIMD target") {
  ForEachSimdTarget([](int W) {
  for (Method method : {Method::kRk4, Method::kDormandPrince54}) {
    const SimulationModel m = EarthPadModel(method, EarthShape::kWgs84);
    for (int n : {1, W + 1, 3 * W + 5}) {
      CAPTURE(n);
      const ListSampleSource src(RandomBodies(n, 5u + static_cast<unsigned>(n)));
      const EnsembleResult ref = RunEnsembleScalar(m, src);
      EnsembleOptions opt;
      opt.threads = 2;
      opt.tile_lanes = 8;
      const EnsembleResult r = RunEnsemble(m, src, opt);
      REQUIRE(r.finished == static_cast<std::size_t>(n));
      for (int k = 0; k < n; ++k) {
        const SampleOutcome& a = r.outcomes[static_cast<std::size_t>(k)];
        const SampleOutcome& b = ref.outcomes[static_cast<std::size_t>(k)];
        CHECK(a.status == b.status);
        CHECK(Same(a.t_s, b.t_s));
        for (int i = 0; i < 13; ++i) CHECK(Same(a.x.s[i], b.x.s[i]));
        CHECK(Same(a.evals, b.evals));
      }
    }
  }
  });
}

}  // namespace dtraj::test
