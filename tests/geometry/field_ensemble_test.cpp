// Ensembles through CFD fields: the batch engine (SIMD lookups, lane refill)
// reproduces the scalar path bit for bit, as it does in analytic air.
#include <doctest/doctest.h>

#include <cstring>
#include <random>

#include "geometry/layered_field.hpp"
#include "geometry/moving_field.hpp"
#include "geometry/structured_field.hpp"
#include "geometry/unstructured_field.hpp"
#include "kernel/ensemble.hpp"
#include "support/grids.hpp"
#include "support/models.hpp"
#include "support/simd_targets.hpp"

namespace dtraj {
namespace {

bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A sheared, non-uniform flow over a 40 m box; T and a from the gas law.
NodalGas ShearFlow(const std::vector<Vec3d>& nodes) {
  NodalGas g;
  g.Resize(nodes.size());
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const Vec3d& x = nodes[n];
    g.T_K[n] = 288 + 0.5 * x.z + 3 * std::sin(x.x / 7);
    g.p_Pa[n] = 101325 - 11 * x.z;
    g.rho_kgpm3[n] = g.p_Pa[n] / (287.05 * g.T_K[n]);
    g.a_mps[n] = std::sqrt(1.4 * 287.05 * g.T_K[n]);
    g.vx_mps[n] = 8 + 0.4 * x.z, g.vy_mps[n] = 3 * std::sin(x.z / 9), g.vz_mps[n] = 2 * std::cos(x.x / 6);
  }
  return g;
}

std::vector<BodyInit> Bodies(int n) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  const BodyParams<double> p = MakeBodyParams(1.0, test::Diag(0.002, 0.006, 0.007), 0.02, 0.2, {0.01, 0, 0}, 0, NAN);
  std::vector<BodyInit> out;
  for (int i = 0; i < n; ++i)
    out.push_back(test::MakeBody(p, {20 + 8 * u(rng), 20 + 8 * u(rng), 25 + 8 * u(rng)},
                                 {15 * u(rng), 15 * u(rng), 10 * u(rng)},
                                 Normalized(Quatd{u(rng), u(rng), u(rng), 1.0}), {4 * u(rng), 4 * u(rng), 4 * u(rng)}));
  return out;
}

void CheckBatchEqualsScalar(const FlowField& field, Method method) {
  CAPTURE(static_cast<int>(method));
  SimulationModel m = test::BaseModel({0, 0, -kStandardGravity}, 2e-3, 0.6);
  m.tables.Add(test::TumblingBodyAero());
  m.env.field = &field;
  m.integrator.method = method;
  m.integrator.steps_per_cell = method == Method::kRk4 ? 0.0 : 3.0;
  test::SetTolerances(&m, 1e-8);
  const ListSampleSource src(Bodies(45));
  const EnsembleResult ref = RunEnsembleScalar(m, src);
  test::ForEachSimdTarget([&](int) {
    EnsembleOptions opt;
    opt.threads = 2;
    opt.tile_lanes = 16;
    const EnsembleResult r = RunEnsemble(m, src, opt);
    REQUIRE(r.finished == ref.finished);
    for (std::size_t k = 0; k < ref.outcomes.size(); ++k) {
      const SampleOutcome &a = r.outcomes[k], &b = ref.outcomes[k];
      CAPTURE(k);
      CHECK(b.status == LaneStatus::kTimeLimit);  // flown to the end, through the field
      CHECK(b.steps > 10);
      CHECK(a.status == b.status);
      CHECK(Same(a.t_s, b.t_s));
      CHECK(Same(a.steps, b.steps));
      for (int i = 0; i < BodyState<double>::kSize; ++i) CHECK(Same(a.x.s[i], b.x.s[i]));
    }
  });
}

TEST_CASE("field ensemble: through a moving, rolling grid the batch engine equals the scalar path bit for bit") {
  StructuredBlock b = test::DistortedBlock(21, 21, 21, 2.0, {0, 0, 0}, 20.0);
  const NodalGas g = ShearFlow(b.p_W);
  GasSnapshots s;
  s.Add(0.0, g, 0, g.size());
  LiftoffLaw law;
  law.release_time_s = 0.1;
  law.acceleration_mps2 = 9.0;
  law.roll_rate_radps = 0.4;
  const auto grid = std::make_shared<const StructuredField>(std::vector<StructuredBlock>{std::move(b)}, std::move(s));
  const auto rise = std::make_shared<const Motion>(Motion::Liftoff("vehicle", {1, -1, 0}, test::kIdentity, law));
  for (const GasVelocityFrame v : {GasVelocityFrame::kWorld, GasVelocityFrame::kGrid}) {
    const MovingField f(grid, rise, v);
    CheckBatchEqualsScalar(f, Method::kRk4);
    CheckBatchEqualsScalar(f, Method::kDormandPrince54);
  }
  // a small rising block layered over the fixed grid: lanes change layers as they fly
  StructuredBlock small = test::DistortedBlock(9, 9, 9, 1.5, {14, 14, 18}, 12.0);
  const NodalGas hot = ShearFlow(small.p_W);
  GasSnapshots hs;
  hs.Add(0.0, hot, 0, hot.size());
  const auto block = std::make_shared<const StructuredField>(std::vector<StructuredBlock>{std::move(small)}, std::move(hs));
  const LayeredField layered({std::make_shared<MovingField>(block, rise, GasVelocityFrame::kGrid), grid});
  CheckBatchEqualsScalar(layered, Method::kRk4);
  CheckBatchEqualsScalar(layered, Method::kDormandPrince54);
}

TEST_CASE("field ensemble: through a structured field the batch engine equals the scalar path bit for bit") {
  StructuredBlock b = test::DistortedBlock(21, 21, 21, 2.0, {0, 0, 0}, 20.0);
  const NodalGas g = ShearFlow(b.p_W);
  GasSnapshots s;
  s.Add(0.0, g, 0, g.size());
  const StructuredField f({std::move(b)}, std::move(s));
  CheckBatchEqualsScalar(f, Method::kRk4);
  CheckBatchEqualsScalar(f, Method::kDormandPrince54);
}

TEST_CASE("field ensemble: through an unstructured field the batch engine equals the scalar path bit for bit") {
  PolyMesh mesh = test::MixedMesh(8, 5.0, false, 20.0);
  const NodalGas g = ShearFlow(mesh.p_W);
  GasSnapshots s;
  s.Add(0.0, g, 0, g.size());
  const UnstructuredField f(std::move(mesh), std::move(s));
  CheckBatchEqualsScalar(f, Method::kRk4Doubling);
}

}  // namespace
}  // namespace dtraj
