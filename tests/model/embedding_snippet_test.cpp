// The snippet of docs/embedding.md, "Building a scenario in code", compiled
// and run as it stands there: keep the two in step.
#include <doctest/doctest.h>

// --- docs/embedding.md snippet begins
#include "kernel/aero_sphere.hpp"
#include "kernel/trajectory.hpp"
#include "model/sample_source.hpp"
#include "model/scenario.hpp"

dtraj::Case MakeDropCase() {
  using namespace dtraj;
  Scenario s;
  s.name = "drop";
  // the aero table, in memory: a sphere of 0.1 m with CD 0.47 at every Mach number
  s.databases.push_back(MakeSphereDatabase({0.0}, {0.47}, kPi * 0.05 * 0.05, 0.1, 30, 45, "built in code"));
  DebrisClass ball;
  ball.name = "ball";
  ball.aero = 0;  // s.databases[0]; S and L default to the table's
  ball.mass_kg = 0.5;
  ball.I_B = {{5e-4, 0, 0, 0, 5e-4, 0, 0, 0, 5e-4}};  // kg m^2, about the CM
  s.debris.push_back(ball);
  Release r;
  r.id = "drop";
  r.position_W = {0, 0, 20};  // m
  r.velocity = {5, 0, 0};     // m/s
  r.euler_deg = {0, 30, 0};   // psi, theta, phi
  s.releases.push_back(r);
  s.integrator.method = Method::kDormandPrince54;  // tolerances default to 1e-6
  s.end.t_max_s = 10;
  s.monte_carlo = {true, 1000, 42};  // enabled, samples, seed
  s.dispersions.position_m[2] = Distribution::Normal(0.0, 1.0);  // a height offset [m]
  return BuildModel(s);  // throws InputError naming the field, e.g. "debris[1].inertia: ..."
}

void FlySample(const dtraj::Case& c, std::size_t k, dtraj::TrajectoryResult* out) {
  const dtraj::CaseSampleSource samples(c);  // sample k: a pure function of (model, seed, k)
  *out = dtraj::SimulateTrajectory(c.model, samples.Make(k));
}
// --- docs/embedding.md snippet ends

namespace dtraj::test {
namespace {

TEST_CASE("embedding: the docs/embedding.md scenario builds and flies to the ground") {
  const Case c = MakeDropCase();
  CHECK(c.releases.size() == 1);
  CHECK(CaseSampleSource(c).size() == 1000);
  TrajectoryResult t;
  FlySample(c, 3, &t);
  CHECK(t.status == LaneStatus::kGround);
  CHECK(t.lane.x.p_W().x > 5.0);
}

}  // namespace
}  // namespace dtraj::test
