// Models and ensembles the benchmarks fly. Each is a realistic workload for
// one code path, built in memory so the harness needs no files.
#pragma once

#include <random>
#include <vector>

#include "kernel/ensemble.hpp"
#include "support/models.hpp"

namespace dtraj::bench {

// The sum of a lane type's lanes (a benchmark's sink as one double; inlined
// into the flattened per-target loops that call it).
template <class V>
double SumOfLanes(const V& x) {
  alignas(64) double lanes[LaneTraits<V>::kWidth];
  StoreLanes(x, lanes);
  double sum = 0;
  for (double v : lanes) sum += v;
  return sum;
}

// A 20 x 10 x 5 cm brick-like body: smooth static coefficient and damping
// tables over alpha, beta and Mach on 15-degree steps (the shape of a box's
// Newtonian coefficients, not a real database), US76 air with a power-law
// wind.
inline AeroDatabase BrickAero() {
  const double d = kDegToRad;
  AeroDatabase db = test::SampledAero(
      test::Range(-180 * d, 180 * d, 15 * d), test::Range(-90 * d, 90 * d, 15 * d), {0.0, 0.3, 0.6, 0.9, 1.2, 2.0},
      [](int c, double a, double b, double M) {
        const double m = 1.0 + 0.3 * M;
        switch (c) {
          case kCX: return m * (-0.6 - 0.4 * std::sin(a) * std::sin(a)) * std::cos(b);
          case kCY: return m * -0.9 * std::sin(b);
          case kCZ: return m * -1.1 * std::sin(a) * std::cos(b);
          case kCl: return 0.02 * std::sin(b) * std::cos(a);
          case kCm: return -0.08 * std::sin(2 * a) * std::cos(b);
          default: return 0.06 * std::sin(2 * b);
        }
      });
  db.shape = "brick (benchmark stand-in)";
  // damping derivatives as tables too, varying with alpha and Mach
  const double base[3] = {-0.4, -0.8, -0.8};
  for (int k = 0; k < 3; ++k) {
    CoefficientData& c = db.damping[k];
    c = {true, false, 0.0, std::vector<double>(db.NumNodes())};
    for (std::size_t im = 0; im < db.mach.size(); ++im)
      for (std::size_t ib = 0; ib < db.beta_rad.size(); ++ib)
        for (std::size_t ia = 0; ia < db.alpha_rad.size(); ++ia)
          c.table[db.NodeIndex(ia, ib, im)] =
              base[k] * (1.0 + 0.3 * std::cos(db.alpha_rad[ia])) / (1.0 + 0.2 * db.mach[im]);
  }
  return db;
}

inline SimulationModel BrickModel(Method method, double dt_s, double t_max_s) {
  SimulationModel m = test::BaseModel({0, 0, -kStandardGravity}, dt_s, t_max_s);
  m.env.atmosphere = AtmosphereKind::kUs76;
  m.env.wind.kind = WindKind::kPowerLaw;
  m.env.wind.v_ref_W = {10.0, 2.0, 0.0};
  PrepareWind(m.env.wind);  // as BuildModel does
  m.integrator.method = method;
  for (int i = 0; i < 13; ++i) {
    m.integrator.tol.abs[i] = 1e-8;
    m.integrator.tol.rel[i] = 1e-8;
  }
  m.dynamics.inertia_diagonal = true;
  m.tables.Add(BrickAero());
  return m;
}

// Bricks released high enough not to land, tumbling, with dispersed state.
inline std::vector<BodyInit> BrickBodies(std::size_t n, unsigned seed = 1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<BodyInit> out;
  out.reserve(n);
  const BodyParams<double> p =
      MakeBodyParams(2.0, test::Diag(0.0021, 0.0071, 0.0083), 0.02, 0.2, {0.01, 0, 0}, 0, NAN);
  for (std::size_t i = 0; i < n; ++i) {
    const Quatd q = Normalized(Quatd{u(rng), u(rng), u(rng), u(rng) + 1e-3});
    out.push_back(test::MakeBody(p, {50 * u(rng), 50 * u(rng), 3000 + 100 * u(rng)},
                                 {30 * u(rng), 30 * u(rng), 20 * u(rng)}, q, {5 * u(rng), 5 * u(rng), 5 * u(rng)}));
  }
  return out;
}

// A sphere in the 3-DOF point-mass mode.
inline SimulationModel SphereModel3Dof(double dt_s, double t_max_s) {
  SimulationModel m = BrickModel(Method::kRk4, dt_s, t_max_s);
  m.tables = AeroTableSet();
  std::vector<double> mach, cd;
  for (double M = 0.0; M <= 3.0; M += 0.1) {
    mach.push_back(M);
    cd.push_back(SphereCdCorrelation(M));
  }
  m.tables.Add(MakeSphereDatabase(mach, cd, 0.00785398, 0.1, 15.0, 15.0, "benchmark"));
  m.dynamics.dof = Dof::k3;
  return m;
}

}  // namespace dtraj::bench
