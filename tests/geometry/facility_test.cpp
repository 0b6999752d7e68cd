// Flights against facility surfaces: rebounds located and applied inside the
// step, no tunnelling, the events of the batch path equal the scalar path's.
#include "geometry/facility.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "kernel/ensemble.hpp"
#include "support/meshes.hpp"
#include "support/models.hpp"
#include "support/simd_targets.hpp"

namespace dtraj {
namespace {

using test::Box;

bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

SurfaceBehaviour Bounce(double e) {
  SurfaceBehaviour b;
  b.rebound = MakeGenericRebound(e);
  return b;
}

// A drag-free ball (zero aero) in constant gravity, fixed-step RK4 (exact for
// constant acceleration), no ground plane: only the facility stops it.
SimulationModel FreeFall(const Facility& f, double dt_s, double t_max_s, Vec3d g = {0, 0, -kStandardGravity}) {
  SimulationModel m = test::BaseModel(g, dt_s, t_max_s);
  m.tables.Add(test::ZeroAero());
  m.env.surfaces = &f;
  return m;
}

BodyInit Ball(Vec3d p, Vec3d v) {
  const BodyParams<double> prm = MakeBodyParams(0.5, test::Diag(5e-4, 5e-4, 5e-4), 0.00785, 0.1, {0, 0, 0}, 0, NAN);
  return test::MakeBody(prm, p, v, test::kIdentity, {0, 0, 0});
}

TEST_CASE("facility: a ball dropped on a plane rebounds to e^2 of its height each bounce, then rests") {
  const double e = 0.8, h0 = 10.0, g = kStandardGravity;
  const Facility f({test::Square(0, 0, 0, 50)}, {Bounce(e)});
  const TrajectoryResult r = SimulateTrajectory(FreeFall(f, 1e-3, 30), Ball({0, 0, h0}, {0, 0, 0}));
  CHECK(r.status == LaneStatus::kAtRest);
  REQUIRE(r.contacts.size() > 20);
  // the contact is located to 1e-9 m, so a speed v is known to ~g 1e-9 / v
  double worst_ratio = 0, worst_time = 0;
  double t_expect = std::sqrt(2 * (h0 - f.Clearance()) / g);
  for (std::size_t k = 0; k < r.contacts.size(); ++k) {
    const ContactEvent& c = r.contacts[k];
    CHECK(c.kind == (k + 1 < r.contacts.size() ? ContactKind::kRebound : ContactKind::kAtRest));
    CHECK(c.surface == 0);
    worst_time = std::max(worst_time, std::abs(c.t_s - t_expect));
    t_expect += 2 * c.v_out_W.z / g;
    if (k == 0) continue;
    const double h_prev = r.contacts[k - 1].v_in_W.z * r.contacts[k - 1].v_in_W.z / (2 * g);
    const double h_now = c.v_in_W.z * c.v_in_W.z / (2 * g);
    // heights from speeds located to 1e-9 m: relative error <= 2 g 1e-9 / v^2 for each of the two
    const double bound = 4 * g * 1e-9 / (c.v_in_W.z * c.v_in_W.z) + 1e-12;
    if (k + 1 < r.contacts.size()) {
      const double err = std::abs(h_now / h_prev / (e * e) - 1);
      CHECK(err <= bound);
      worst_ratio = std::max(worst_ratio, err / bound);
    }
  }
  std::printf("bouncing ball: %zu contacts, height ratio error at most %.2f of its bound, contact time error %.2e s\n",
              r.contacts.size(), worst_ratio, worst_time);
  CHECK(worst_time < 1e-7);
  CHECK(r.lane.x.p_W().z >= 0.0);
  CHECK(r.lane.x.p_W().z <= 2 * f.Clearance());
}

TEST_CASE("facility: an oblique bounce keeps the tangential velocity under the generic model") {
  const Facility f({test::Square(0, 0, 0, 50)}, {Bounce(0.6)});
  const TrajectoryResult r = SimulateTrajectory(FreeFall(f, 1e-2, 1.0), Ball({-10, 0, 2}, {5, -1, 0}));
  REQUIRE(r.contacts.size() >= 1);
  const ContactEvent& c = r.contacts[0];
  CHECK(c.kind == ContactKind::kRebound);
  CHECK(Same(c.v_out_W.x, c.v_in_W.x));
  CHECK(Same(c.v_out_W.y, c.v_in_W.y));
  CHECK(c.v_out_W.z == doctest::Approx(-0.6 * c.v_in_W.z).epsilon(1e-14));
  CHECK(c.normal_speed_mps == doctest::Approx(-c.v_in_W.z));
  CHECK(c.incidence_deg == doctest::Approx(std::atan2(std::hypot(5.0, 1.0), -c.v_in_W.z) * kRadToDeg));
  CHECK(c.kinetic_energy_J == doctest::Approx(0.5 * 0.5 * (26 + c.v_in_W.z * c.v_in_W.z)));
}

TEST_CASE("facility: a fast body never passes through a 1 mm plate, at any step size") {
  SurfaceBehaviour absorb;
  absorb.role = SurfaceRole::kAbsorb;
  const Facility f({Box({10, -50, -50}, {10.001, 50, 50}, "plate")}, {absorb});
  for (double speed : {1.0, 100.0, 1e4}) {
    for (double dt : {1e-4, 1e-2, 1.0}) {
      CAPTURE(speed);
      CAPTURE(dt);
      const TrajectoryResult r = SimulateTrajectory(FreeFall(f, dt, 100.0, {0, 0, 0}), Ball({0, 0.3, -0.2}, {speed, 0.01 * speed, 0}));
      CHECK(r.status == LaneStatus::kImpact);
      REQUIRE(r.contacts.size() == 1);
      CHECK(r.contacts[0].kind == ContactKind::kImpact);
      CHECK(r.lane.x.p_W().x <= 10.0);
      CHECK(r.lane.x.p_W().x >= 10.0 - 2 * f.Clearance());
    }
  }
}

TEST_CASE("facility: targets record and end a flight or let it through; absorbing surfaces end it") {
  SurfaceBehaviour pass, end, absorb;
  pass.role = SurfaceRole::kTarget;
  pass.target_ends = false;
  end.role = SurfaceRole::kTarget;
  absorb.role = SurfaceRole::kAbsorb;
  {
    const Facility f({test::Square(0, 0, 5, 50, "screen"), test::Square(0, 0, 0, 50, "deck")}, {pass, absorb});
    const TrajectoryResult r = SimulateTrajectory(FreeFall(f, 1e-2, 10), Ball({0, 0, 10}, {0, 0, 0}));
    REQUIRE(r.contacts.size() == 2);
    CHECK(r.contacts[0].kind == ContactKind::kPass);
    CHECK(r.contacts[0].surface == 0);
    CHECK(r.contacts[1].kind == ContactKind::kImpact);
    CHECK(r.contacts[1].surface == 1);
    CHECK(r.status == LaneStatus::kImpact);
  }
  {
    const Facility f({test::Square(0, 0, 5, 50, "screen"), test::Square(0, 0, 0, 50, "deck")}, {end, absorb});
    const TrajectoryResult r = SimulateTrajectory(FreeFall(f, 1e-2, 10), Ball({0, 0, 10}, {0, 0, 0}));
    REQUIRE(r.contacts.size() == 1);
    CHECK(r.status == LaneStatus::kTarget);
  }
}

TEST_CASE("facility: the batch engine gives the scalar path's outcomes and events, bit for bit") {
  // a deck with a tower on it; tumbling bodies with aero, adaptive steps
  const Facility f({test::Square(0, 0, 0, 200, "deck"), Box({-3, -3, 0}, {3, 3, 40}, "tower")}, {Bounce(0.5), Bounce(0.3)});
  SimulationModel m = test::BaseModel({0, 0, -kStandardGravity}, 1e-3, 4.0);
  m.tables.Add(test::TumblingBodyAero());
  m.env.surfaces = &f;
  m.integrator.method = Method::kDormandPrince54;
  test::SetTolerances(&m, 1e-8);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<BodyInit> bodies;
  const BodyParams<double> prm = MakeBodyParams(1.0, test::Diag(0.002, 0.006, 0.007), 0.02, 0.2, {0.01, 0, 0}, 0, NAN);
  for (int i = 0; i < 37; ++i)
    bodies.push_back(test::MakeBody(prm, {-10 + 3 * u(rng), 2 * u(rng), 20 + 10 * u(rng)},
                                    {15 + 5 * u(rng), 3 * u(rng), 5 * u(rng)}, Normalized(Quatd{1, u(rng), u(rng), u(rng)}),
                                    {3 * u(rng), 3 * u(rng), 3 * u(rng)}));
  const ListSampleSource src(bodies);
  const EnsembleResult ref = RunEnsembleScalar(m, src);
  test::ForEachSimdTarget([&](int) {
    EnsembleOptions opt;
    opt.threads = 2;
    opt.tile_lanes = 16;
    const EnsembleResult r = RunEnsemble(m, src, opt);
    REQUIRE(r.contacts.size() == ref.contacts.size());
    CHECK(ref.contacts.size() > 37);  // every body hits the tower or the deck, most bounce more than once
    for (std::size_t k = 0; k < ref.contacts.size(); ++k) {
      const ContactEvent &a = r.contacts[k].event, &b = ref.contacts[k].event;
      CHECK(r.contacts[k].sample == ref.contacts[k].sample);
      CHECK(a.kind == b.kind);
      CHECK(a.surface == b.surface);
      CHECK(Same(a.t_s, b.t_s));
      CHECK(Same(a.p_W.x, b.p_W.x));
      CHECK(Same(a.v_out_W.z, b.v_out_W.z));
    }
    for (std::size_t k = 0; k < ref.outcomes.size(); ++k) {
      CHECK(r.outcomes[k].status == ref.outcomes[k].status);
      for (int i = 0; i < BodyState<double>::kSize; ++i) CHECK(Same(r.outcomes[k].x.s[i], ref.outcomes[k].x.s[i]));
    }
  });
}

}  // namespace
}  // namespace dtraj

namespace dtraj {
namespace {

TEST_CASE("facility: the wall-distance step limit shortens steps near a surface, without Zeno steps at it") {
  const Facility f({test::Square(0, 0, 0, 50)}, {Bounce(0.6)});
  SimulationModel m = FreeFall(f, 0.05, 3.0);
  const TrajectoryResult free = SimulateTrajectory(m, Ball({0, 0, 5}, {1, 0, 0}));
  m.integrator.wall_steps = 4;
  const TrajectoryResult limited = SimulateTrajectory(m, Ball({0, 0, 5}, {1, 0, 0}));
  CAPTURE(free.lane.steps);
  CAPTURE(limited.lane.steps);
  // the same bounces, located to the event tolerance whatever the steps
  REQUIRE(limited.contacts.size() == free.contacts.size());
  REQUIRE(free.contacts.size() >= 2);
  for (std::size_t k = 0; k < free.contacts.size(); ++k)
    CHECK(limited.contacts[k].t_s == doctest::Approx(free.contacts[k].t_s).epsilon(1e-9));
  // more, shorter steps near the deck, but a bounded number (the limit stops at the clearance)
  CHECK(limited.lane.steps > free.lane.steps);
  CHECK(limited.lane.steps < 20 * free.lane.steps);
}

}  // namespace
}  // namespace dtraj

namespace dtraj {
namespace {

SurfaceBehaviour Bounce(double e, double v_rest_m_s) {
  SurfaceBehaviour b;
  ReboundOptions o;
  o.v_rest_m_s = v_rest_m_s;
  b.rebound = MakeGenericRebound(e, o);
  return b;
}

// Contacts of the first bounce of a body dropped from h0 onto a plane: the
// speed at each contact is e^k v0, the flight ends at the first bounce whose
// outgoing speed is below v_rest.
std::size_t ExpectedContacts(double h0, double e, double v_rest) {
  const double v0 = std::sqrt(2 * kStandardGravity * h0);
  std::size_t k = 0;
  while (std::pow(e, double(k + 1)) * v0 >= v_rest) ++k;
  return k + 1;
}

TEST_CASE("facility: a 60 m drop at coarse fixed steps has only approach contacts, the fine step's bounces, and ends") {
  const double e = 0.5, h0 = 60.0;
  const Facility f({test::Square(0, 0, 0, 50)}, {Bounce(e)});
  const TrajectoryResult fine = SimulateTrajectory(FreeFall(f, 0.01, 60), Ball({0, 0, h0}, {0, 0, 0}));
  REQUIRE(fine.status == LaneStatus::kAtRest);
  REQUIRE(fine.contacts.size() == ExpectedContacts(h0, e, 0.05));  // 10
  for (double dt : {0.1, 0.2, 0.5, 1.0}) {
    CAPTURE(dt);
    SimulationModel m = FreeFall(f, dt, 60);
    m.end.max_steps = 1e5;  // a step that makes no progress ends here, not in a hang
    const TrajectoryResult r = SimulateTrajectory(m, Ball({0, 0, h0}, {0, 0, 0}));
    CHECK(r.status == LaneStatus::kAtRest);
    CHECK(r.lane.steps < 2 * 60 / dt);
    REQUIRE(r.contacts.size() == fine.contacts.size());
    double worst = 0;
    for (std::size_t k = 0; k < r.contacts.size(); ++k) {
      const ContactEvent& c = r.contacts[k];
      CAPTURE(k);
      worst = std::max(worst, std::abs(c.t_s - fine.contacts[k].t_s));
      CHECK(c.normal_speed_mps > 0);  // inbound
      CHECK(Dot(c.v_in_W, c.n_W) < 0);
      CHECK(c.v_out_W.z > 0);
      // RK4 is exact in constant gravity: the same contacts, located to the event tolerance
      CHECK(std::abs(c.t_s - fine.contacts[k].t_s) < 1e-7);
      CHECK(c.v_in_W.z == doctest::Approx(fine.contacts[k].v_in_W.z).epsilon(1e-7));
    }
    MESSAGE("60 m drop, dt " << dt << " s: " << r.contacts.size() << " contacts (dt 0.01: " << fine.contacts.size()
                             << "), " << r.lane.steps << " steps, contact times within " << worst << " s");
  }
}

TEST_CASE("facility: bounces below the event tolerance end at rest, also without a rest threshold") {
  // v_rest = 0: the bounces shrink geometrically until the body is nowhere
  // clear of the surface within a step (1e-9 m)
  const Facility f({test::Square(0, 0, 0, 50)}, {Bounce(0.5, 0.0)});
  for (double dt : {1e-3, 0.05, 0.5}) {
    CAPTURE(dt);
    SimulationModel m = FreeFall(f, dt, 60);
    m.end.max_steps = 1e5;
    const TrajectoryResult r = SimulateTrajectory(m, Ball({0, 0, 2}, {1, 0, 0}));
    CHECK(r.status == LaneStatus::kAtRest);
    CHECK(r.contacts.size() < 40);
    for (const ContactEvent& c : r.contacts) CHECK(c.normal_speed_mps > 0);
    CHECK(r.lane.x.p_W().z >= 0.0);
  }
  // released on the surface with no normal speed: at rest at once, not a step that never ends
  for (const Vec3d p : {Vec3d{0, 0, 0}, Vec3d{0, 0, f.Clearance()}}) {
    for (const Vec3d v : {Vec3d{0, 0, 0}, Vec3d{2, 0, 0}}) {
      CAPTURE(p.z);
      CAPTURE(v.x);
      SimulationModel m = FreeFall(f, 0.01, 60);
      m.end.max_steps = 1e4;
      const TrajectoryResult r = SimulateTrajectory(m, Ball(p, v));
      CHECK(r.status == LaneStatus::kAtRest);
      CHECK(r.lane.t_s < 0.01);
      CHECK(r.contacts.size() <= 1);
    }
  }
}

TEST_CASE("facility: a sample's contacts are bounded: the flight ends at max_contacts") {
  CHECK(EndConditions{}.max_contacts == 1000);
  const Facility f({test::Square(0, 0, 0, 50)}, {Bounce(1.0, 0.0)});  // bounces for ever
  SimulationModel m = FreeFall(f, 0.01, 60);
  m.end.max_contacts = 5;
  const TrajectoryResult r = SimulateTrajectory(m, Ball({0, 0, 1}, {0, 0, 0}));
  CHECK(r.status == LaneStatus::kMaxContacts);
  CHECK(r.contacts.size() == 5);
  CHECK(r.lane.contacts == 5);
  CHECK(r.contacts.back().kind == ContactKind::kRebound);
  CHECK(r.lane.t_s == doctest::Approx(r.contacts.back().t_s));
}

TEST_CASE("facility: a step beyond the scene's float range ends the lane out_of_range, with its last state") {
  const Facility f({test::Square(0, 0, 0, 50)}, {Bounce(0.5)});
  {
    const TrajectoryResult r = SimulateTrajectory(FreeFall(f, 0.01, 60), Ball({0, 0, 5}, {0, 0, -1e15}));
    CHECK(r.status == LaneStatus::kOutOfRange);
    CHECK(r.lane.t_s == 0.0);
    CHECK(r.lane.x.p_W().z == 5.0);
    CHECK(r.contacts.empty());
  }
  {
    const TrajectoryResult r = SimulateTrajectory(FreeFall(f, 0.01, 60), Ball({0, 0, 2e12}, {0, 0, 0}));
    CHECK(r.status == LaneStatus::kOutOfRange);
    CHECK(r.lane.steps == 0);
  }
  {
    // fast, but inside the range: flies to the time limit
    const TrajectoryResult r = SimulateTrajectory(FreeFall(f, 0.01, 1, {0, 0, 0}), Ball({0, 0, 5}, {1e5, 0, 0}));
    CHECK(r.status == LaneStatus::kTimeLimit);
  }
}

TEST_CASE("facility: coarse steps, rests and out-of-range lanes: the batch engine equals the scalar path bit for bit") {
  const Facility f({test::Square(0, 0, 0, 200, "deck"), Box({-3, -3, 0}, {3, 3, 40}, "tower")},
                   {Bounce(0.5), Bounce(0.3, 0.0)});
  SimulationModel m = test::BaseModel({0, 0, -kStandardGravity}, 0.2, 30.0);
  m.tables.Add(test::TumblingBodyAero());
  m.env.surfaces = &f;
  m.end.max_contacts = 12;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<BodyInit> bodies;
  const BodyParams<double> prm = MakeBodyParams(1.0, test::Diag(0.002, 0.006, 0.007), 0.02, 0.2, {0.01, 0, 0}, 0, NAN);
  for (int i = 0; i < 29; ++i) {
    Vec3d p{-10 + 3 * u(rng), 2 * u(rng), 20 + 40 * (u(rng) + 1)}, v{8 * u(rng), 3 * u(rng), 5 * u(rng)};
    if (i % 7 == 3) v.z = -1e15;  // the aero loads blow up in the first step
    if (i % 7 == 5) p.z = 3e12;   // out of range at the start
    bodies.push_back(test::MakeBody(prm, p, v, Normalized(Quatd{1, u(rng), u(rng), u(rng)}), {3 * u(rng), 0, 0}));
  }
  const ListSampleSource src(bodies);
  const EnsembleResult ref = RunEnsembleScalar(m, src);
  test::ForEachSimdTarget([&](int) {
    EnsembleOptions opt;
    opt.threads = 2;
    opt.tile_lanes = 8;
    const EnsembleResult r = RunEnsemble(m, src, opt);
    int far = 0, blown = 0, rest = 0;
    for (const SampleOutcome& o : ref.outcomes) {
      far += o.status == LaneStatus::kOutOfRange;
      blown += o.status == LaneStatus::kNonFinite;
      rest += o.status == LaneStatus::kAtRest || o.status == LaneStatus::kMaxContacts;
    }
    CHECK(far == 4);
    CHECK(blown == 4);
    CHECK(rest > 10);
    REQUIRE(r.contacts.size() == ref.contacts.size());
    for (std::size_t k = 0; k < ref.contacts.size(); ++k) {
      const ContactEvent &a = r.contacts[k].event, &b = ref.contacts[k].event;
      CHECK(r.contacts[k].sample == ref.contacts[k].sample);
      CHECK(b.normal_speed_mps > 0);
      CHECK(a.kind == b.kind);
      CHECK(Same(a.t_s, b.t_s));
      CHECK(Same(a.p_W.x, b.p_W.x));
      CHECK(Same(a.v_out_W.z, b.v_out_W.z));
    }
    for (std::size_t k = 0; k < ref.outcomes.size(); ++k) {
      CHECK(r.outcomes[k].status == ref.outcomes[k].status);
      CHECK(Same(r.outcomes[k].t_s, ref.outcomes[k].t_s));
      for (int i = 0; i < BodyState<double>::kSize; ++i) CHECK(Same(r.outcomes[k].x.s[i], ref.outcomes[k].x.s[i]));
    }
  });
}

}  // namespace
}  // namespace dtraj
