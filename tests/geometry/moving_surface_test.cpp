// Flights against moving facility surfaces (a rising vehicle): no tunnelling at
// any relative speed and step, the rebound on the relative velocity (a moving
// plate's analytic result, a spinning plate's friction), Galilean invariance,
// events in the surface's frame, and the batch engine equal to the scalar path.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>

#include "geometry/facility.hpp"
#include "kernel/ensemble.hpp"
#include "support/meshes.hpp"
#include "support/models.hpp"

namespace dtraj {
namespace {

bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

SurfaceBehaviour Role(SurfaceRole role) {
  SurfaceBehaviour b;
  b.role = role;
  return b;
}

SurfaceBehaviour Bounce(double e, const ReboundOptions& o = {}) {
  SurfaceBehaviour b;
  b.rebound = MakeGenericRebound(e, o);
  return b;
}

// A frame translating at the constant velocity u from p0 (the table's cubic
// Hermite is exact for it; after its last time it moves on at u).
std::shared_ptr<const Motion> Translating(const Vec3d& p0_W, const Vec3d& u_W) {
  return std::make_shared<const Motion>(
      Motion::Table("plate", {0.0, 1.0}, {p0_W, p0_W + u_W}, {test::kIdentity, test::kIdentity}, {u_W, u_W}));
}

// A drag-free ball (zero aero), fixed-step RK4 (exact for constant
// acceleration), no ground: only the facility stops it.
SimulationModel Free(const Facility& f, double dt_s, double t_max_s, Vec3d g = {0, 0, 0}) {
  SimulationModel m = test::BaseModel(g, dt_s, t_max_s);
  m.tables.Add(test::ZeroAero());
  m.env.surfaces = &f;
  return m;
}

BodyInit Ball(Vec3d p, Vec3d v, Vec3d w_B = {0, 0, 0}) {
  const BodyParams<double> prm = MakeBodyParams(0.5, test::Diag(5e-4, 5e-4, 5e-4), 0.00785, 0.1, {0, 0, 0}, 0, NAN);
  return test::MakeBody(prm, p, v, test::kIdentity, w_B);
}

TEST_CASE("moving surfaces: a plate closing on a body at rest at up to 1000 m/s meets it, at any step up to 1 s") {
  // the plate starts 50 m above the body and comes down at V; the body waits at rest
  int runs = 0;
  double worst_t = 0;
  for (double V : {1.0, 10.0, 100.0, 1000.0}) {
    for (double dt : {1e-3, 1e-2, 0.1, 1.0}) {
      const Facility f({test::Square(0, 0, 0, 5, "plate")}, {Role(SurfaceRole::kAbsorb)},
                       {Translating({0, 0, 50}, {0, 0, -V})});
      const double t_max = 50.0 / V + 3.0;
      const TrajectoryResult r = SimulateTrajectory(Free(f, dt, t_max), Ball({1, -2, 0}, {0, 0, 0}));
      CAPTURE(V);
      CAPTURE(dt);
      REQUIRE(r.status == LaneStatus::kImpact);
      REQUIRE(r.contacts.size() == 1);
      const ContactEvent& c = r.contacts[0];
      // met where the plate's event plane, a clearance below it, reaches the body
      const double t_hit = (50.0 - f.Clearance()) / V;
      worst_t = std::max(worst_t, std::abs(c.t_s - t_hit) * V);
      CHECK(std::abs(c.t_s - t_hit) * V <= 2e-9);  // located to the event tolerance (1e-9 m) over V
      // the relative speed, the energy in the plate's frame and the point on the plate
      CHECK(c.normal_speed_mps == doctest::Approx(V).epsilon(1e-12));
      CHECK(c.tangential_speed_mps <= 1e-9 * V);
      CHECK(c.kinetic_energy_J == doctest::Approx(0.5 * 0.5 * V * V).epsilon(1e-12));
      CHECK(c.incidence_deg <= 1e-6);
      CHECK(c.p_S.x == doctest::Approx(1.0).epsilon(1e-12));
      CHECK(c.p_S.y == doctest::Approx(-2.0).epsilon(1e-12));
      CHECK(std::abs(c.p_S.z) <= 1e-9);
      CHECK(c.n_W.z == doctest::Approx(-1.0));
      // never on the far side of the plate
      CHECK(r.lane.x.p_W().z <= f.SurfaceFrame(0, r.lane.t_s).p_W.z);
      ++runs;
    }
  }
  std::printf("plate closing at 1..1000 m/s, steps 1 ms..1 s: %d runs, all met, time error at most %.2e m / V\n", runs,
              worst_t);
}

TEST_CASE("moving surfaces: two plates closing on a body from both sides at 1000 m/s, 1 s steps, never passed") {
  // an elastic ball between two plates 200 m apart, each closing at 1000 m/s:
  // every bounce speeds the ball up by 2000 m/s relative to the world, and it
  // must stay between them until the limit on contacts ends the flight
  const std::vector<TriangleMesh> plates = {test::Square(0, 0, 0, 50, "top"), test::Square(0, 0, 0, 50, "bottom")};
  const Facility f(plates, {Bounce(1.0), Bounce(1.0)},
                   {Translating({0, 0, 100}, {0, 0, -1000}), Translating({0, 0, -100}, {0, 0, 1000})});
  SimulationModel m = Free(f, 1.0, 0.2);
  m.end.max_contacts = 12;
  const TrajectoryResult r = SimulateTrajectory(m, Ball({0, 0, 0}, {0, 0, 0}));
  REQUIRE(r.contacts.size() >= 2);
  for (const ContactEvent& c : r.contacts) {
    const double top = f.SurfaceFrame(0, c.t_s).p_W.z, bottom = f.SurfaceFrame(1, c.t_s).p_W.z;
    CHECK(c.p_W.z <= top + 1e-6);
    CHECK(c.p_W.z >= bottom - 1e-6);
  }
  const double top = f.SurfaceFrame(0, r.lane.t_s).p_W.z, bottom = f.SurfaceFrame(1, r.lane.t_s).p_W.z;
  CHECK(r.lane.x.p_W().z < top);
  CHECK(r.lane.x.p_W().z > bottom);
  // alternate plates, each bounce adding 2000 m/s (elastic, massive plates)
  for (std::size_t k = 1; k < r.contacts.size(); ++k) {
    CHECK(r.contacts[k].surface != r.contacts[k - 1].surface);
    CHECK(std::abs(r.contacts[k].v_out_W.z) == doctest::Approx(std::abs(r.contacts[k - 1].v_out_W.z) + 2000.0));
  }
}

TEST_CASE("moving surfaces: a moving plate's rebound is the analytic one, on the relative velocity") {
  // plate moving at u = (3, 0, -20): a body at rest meets it with relative
  // velocity -u; the generic model keeps the tangential part and reverses
  // e times the normal part, relative to the plate: v' = u + (3 -> -3 kept, 20 e)
  const double e = 0.6;
  const Vec3d u{3, 0, -20};
  const Facility f({test::Square(0, 0, 0, 50, "plate")}, {Bounce(e)}, {Translating({0, 0, 10}, u)});
  const TrajectoryResult r = SimulateTrajectory(Free(f, 0.01, 0.6), Ball({0, 0, 0}, {0, 0, 0}));
  REQUIRE(r.contacts.size() >= 1);
  const ContactEvent& c = r.contacts[0];
  CHECK(c.kind == ContactKind::kRebound);
  CHECK(c.normal_speed_mps == doctest::Approx(20.0).epsilon(1e-12));
  CHECK(c.tangential_speed_mps == doctest::Approx(3.0).epsilon(1e-12));
  // relative in: (-3, 0, 20); out: (-3, 0, -20 e); in W: + u
  CHECK(c.v_out_W.x == doctest::Approx(0.0).scale(1.0).epsilon(1e-12));
  CHECK(c.v_out_W.z == doctest::Approx(-20.0 - 20.0 * e).epsilon(1e-12));
  CHECK(std::abs(c.v_out_W.y) <= 1e-12);
  // the body leaves below the plate at 20 e relative to it: one contact only
  CHECK(r.contacts.size() == 1);
}

TEST_CASE("moving surfaces: friction on a spinning plate gives a body the velocity of the point it lands on") {
  // a plate spinning at 0.5 rad/s about its z axis (the lift-off law's roll,
  // no acceleration); a ball dropped at r = 3 m lands with the plate's point
  // moving at w r across it; Coulomb friction with a large mu stops the slide,
  // so the ball leaves with the point's velocity plus e times its fall speed
  const double w = 0.5, e = 0.5, h = 2.0;
  LiftoffLaw spin;
  spin.roll_rate_radps = w;
  const auto motion = std::make_shared<const Motion>(Motion::Liftoff("turntable", {0, 0, 0}, test::kIdentity, spin));
  ReboundOptions o;
  o.tangential.rule = TangentialRule::kCoulomb;
  o.tangential.mu = 2.0;
  const Facility f({test::Square(0, 0, 0, 10, "plate")}, {Bounce(e, o)}, {motion});
  const TrajectoryResult r =
      SimulateTrajectory(Free(f, 1e-3, 0.7, {0, 0, -kStandardGravity}), Ball({3, 0, h}, {0, 0, 0}));
  REQUIRE(r.contacts.size() >= 1);
  const ContactEvent& c = r.contacts[0];
  const double t = c.t_s, v_fall = kStandardGravity * t;
  // the contact point, in W and in the plate's frame (rotated back by w t)
  CHECK(c.p_W.x == doctest::Approx(3.0));
  CHECK(c.p_S.x == doctest::Approx(3.0 * std::cos(w * t)).epsilon(1e-9));
  CHECK(c.p_S.y == doctest::Approx(-3.0 * std::sin(w * t)).epsilon(1e-9));
  CHECK(c.tangential_speed_mps == doctest::Approx(w * 3.0).epsilon(1e-9));
  CHECK(c.v_out_W.x == doctest::Approx(0.0).scale(1.0).epsilon(1e-9));
  CHECK(c.v_out_W.y == doctest::Approx(w * 3.0).epsilon(1e-9));
  CHECK(c.v_out_W.z == doctest::Approx(e * v_fall).epsilon(1e-9));
}

TEST_CASE("moving surfaces: Galilean invariance, everything at a constant velocity bounces as at rest") {
  // a ball dropped on a plate under gravity, once at rest and once with the
  // plate and the ball moving at u: the contacts agree in the moving frame to
  // the event location's tolerance, the bounces to round-off
  const Vec3d u{40, -25, 6};
  const Facility still({test::Square(0, 0, 0, 200, "plate")}, {Bounce(0.7)});
  const Facility moving({test::Square(0, 0, 0, 200, "plate")}, {Bounce(0.7)}, {Translating({0, 0, 0}, u)});
  const Vec3d g{0, 0, -kStandardGravity};
  const TrajectoryResult a = SimulateTrajectory(Free(still, 1e-2, 12.0, g), Ball({1, 2, 10}, {2, 1, 0}, {1, 2, 3}));
  const TrajectoryResult b =
      SimulateTrajectory(Free(moving, 1e-2, 12.0, g), Ball({1, 2, 10}, Vec3d{2, 1, 0} + u, {1, 2, 3}));
  REQUIRE(a.contacts.size() >= 4);
  REQUIRE(b.contacts.size() == a.contacts.size());
  double worst_t = 0, worst_v = 0, worst_p = 0;
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    const ContactEvent &x = a.contacts[k], &y = b.contacts[k];
    CHECK(x.kind == y.kind);
    worst_t = std::max(worst_t, std::abs(x.t_s - y.t_s) * x.normal_speed_mps);
    worst_p = std::max(worst_p, Norm(x.p_W - y.p_S));
    worst_v = std::max({worst_v, std::abs(x.normal_speed_mps - y.normal_speed_mps),
                        std::abs(x.tangential_speed_mps - y.tangential_speed_mps), Norm(x.v_out_W - (y.v_out_W - u))});
    CHECK(y.kinetic_energy_J == doctest::Approx(x.kinetic_energy_J).epsilon(1e-9));
  }
  std::printf("Galilean: %zu bounces; times agree to %.1e m / v_n, points to %.1e m, velocities to %.1e m/s\n",
              a.contacts.size(), worst_t, worst_p, worst_v);
  CHECK(worst_t <= 4e-9);  // both located to the event tolerance, 1e-9 m
  CHECK(worst_p <= 1e-8);
  CHECK(worst_v <= 1e-8);
}

TEST_CASE("moving surfaces: a crossing is found at the plate's place at the partial step's time, not the step's end") {
  // a fast body crossing the path of a plate moving sideways: at the step's
  // start the plate is ahead of the body's path, at its end it is past it;
  // the body passes the plate's plane where the plate was, and is caught
  // only if the plate was there at that time
  const Facility f({test::Square(0, 0, 0, 1, "blade")}, {Role(SurfaceRole::kAbsorb)},
                   {Translating({-3, 0, 0}, {10, 0, 0})});
  // the body crosses z = 0 at t = 0.3 s, where the blade spans x in [-1, 1] (centre at 0): caught
  const TrajectoryResult hit = SimulateTrajectory(Free(f, 1.0, 1.0), Ball({0, 0, 3}, {0, 0, -10}));
  REQUIRE(hit.contacts.size() == 1);
  const double t_hit = (3.0 - f.Clearance()) / 10.0;  // the event plane a clearance above the blade
  CHECK(std::abs(hit.contacts[0].t_s - t_hit) <= 1e-10);
  CHECK(std::abs(hit.contacts[0].p_S.x - (3.0 - 10.0 * t_hit)) <= 1e-9);  // the blade's centre passed x = 0 at 0.3 s
  // the same body 0.2 s later crosses where the blade was 2 m before: it passes
  const TrajectoryResult miss = SimulateTrajectory(Free(f, 1.0, 1.0), Ball({0, 0, 5}, {0, 0, -10}));
  CHECK(miss.contacts.empty());
  CHECK(miss.status == LaneStatus::kTimeLimit);
}

TEST_CASE("moving surfaces: a surface carried past the float range, or to NaN, is not met and nothing aborts") {
  // the plate leaves at 1e300 m/s (its positions overflow to inf after 1.8 s):
  // the body's positions in its frame are beyond the range Embree can take,
  // so the plate is never found again, and the flight ends on time
  const Facility runaway({test::Square(0, 0, 0, 5, "plate")}, {Role(SurfaceRole::kAbsorb)},
                         {Translating({0, 0, -10}, {0, 0, 1e300})});
  SimulationModel m = Free(runaway, 0.5, 3.0, {0, 0, -kStandardGravity});
  m.integrator.wall_steps = 2;  // the wall-distance query too
  const TrajectoryResult r = SimulateTrajectory(m, Ball({0, 0, 0}, {0, 0, 0}));
  CHECK(r.status == LaneStatus::kTimeLimit);
  CHECK(r.contacts.empty());
  SurfaceHit hit;
  CHECK_FALSE(runaway.FirstHit({0, 0, 1}, 2.5, {0, 0, -1}, 2.6, &hit));  // inf and NaN poses: no hit
  CHECK_FALSE(runaway.Nearest({0, 0, 0}, 2.5, 1e300, &hit));
}

TEST_CASE("moving surfaces: the batch engine gives the scalar path's outcomes and events, bit for bit") {
  // a rising, rolling vehicle (a box) over a fixed deck; tumbling bodies with
  // aero and adaptive steps shed around it
  LiftoffLaw law;
  law.release_time_s = 0.5;
  law.acceleration_mps2 = 12.0;
  law.roll_rate_radps = 0.3;
  law.drift_mps2_W = {0.5, 0, 0};
  const auto rise = std::make_shared<const Motion>(Motion::Liftoff("vehicle", {0, 0, 0}, test::kIdentity, law));
  const Facility f({test::Square(0, 0, 0, 200, "deck"), test::Box({-3, -3, 2}, {3, 3, 40}, "vehicle")},
                   {Bounce(0.5), Bounce(0.3)}, {nullptr, rise});
  SimulationModel m = test::BaseModel({0, 0, -kStandardGravity}, 1e-3, 4.0);
  m.tables.Add(test::TumblingBodyAero());
  m.env.surfaces = &f;
  m.integrator.method = Method::kDormandPrince54;
  test::SetTolerances(&m, 1e-8);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<BodyInit> bodies;
  const BodyParams<double> prm = MakeBodyParams(1.0, test::Diag(0.002, 0.006, 0.007), 0.02, 0.2, {0.01, 0, 0}, 0, NAN);
  for (int i = 0; i < 37; ++i) {
    BodyInit b = test::MakeBody(prm, {-10 + 3 * u(rng), 2 * u(rng), 20 + 10 * u(rng)},
                                {15 + 5 * u(rng), 3 * u(rng), 5 * u(rng)}, Normalized(Quatd{1, u(rng), u(rng), u(rng)}),
                                {3 * u(rng), 3 * u(rng), 3 * u(rng)});
    b.t0_s = 0.5 * (u(rng) + 1);  // released at different times
    bodies.push_back(b);
  }
  const ListSampleSource src(bodies);
  const EnsembleResult ref = RunEnsembleScalar(m, src);
  EnsembleOptions opt;
  opt.threads = 2;
  opt.tile_lanes = 16;
  const EnsembleResult r = RunEnsemble(m, src, opt);
  REQUIRE(r.contacts.size() == ref.contacts.size());
  int on_vehicle = 0;
  for (std::size_t k = 0; k < ref.contacts.size(); ++k) {
    const ContactEvent &a = r.contacts[k].event, &b = ref.contacts[k].event;
    CHECK(r.contacts[k].sample == ref.contacts[k].sample);
    CHECK(a.kind == b.kind);
    CHECK(a.surface == b.surface);
    CHECK(Same(a.t_s, b.t_s));
    CHECK(Same(a.p_W.x, b.p_W.x));
    CHECK(Same(a.p_S.z, b.p_S.z));
    CHECK(Same(a.v_out_W.z, b.v_out_W.z));
    CHECK(Same(a.kinetic_energy_J, b.kinetic_energy_J));
    on_vehicle += b.surface == 1;
  }
  CHECK(on_vehicle >= 5);  // the test exercises the moving surface
  for (std::size_t k = 0; k < ref.outcomes.size(); ++k) {
    CHECK(r.outcomes[k].status == ref.outcomes[k].status);
    for (int i = 0; i < BodyState<double>::kSize; ++i) CHECK(Same(r.outcomes[k].x.s[i], ref.outcomes[k].x.s[i]));
  }
}

}  // namespace
}  // namespace dtraj
