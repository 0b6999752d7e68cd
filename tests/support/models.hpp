// Small models for the verification suites: analytic aero tables and bodies
// built in memory, so each test states its physics in a few lines.
#pragma once

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "kernel/aero_sphere.hpp"
#include "kernel/euler.hpp"
#include "kernel/trajectory.hpp"

namespace dtraj::test {

// All coefficients zero: a body that feels only gravity and the test-only
// extra loads.
inline AeroDatabase ZeroAero() {
  AeroDatabase db;
  db.shape = "zero";
  db.ref_area_m2 = 1.0;
  db.ref_length_m = 1.0;
  db.alpha_rad = {0.0};
  db.beta_rad = {0.0};
  db.mach = {0.0};
  for (auto& c : db.statics) c = {true, true, 0.0, {}};
  return db;
}

// A table whose every static coefficient is f(c, alpha, beta, mach) sampled
// on the given ordinates (radians).
inline AeroDatabase SampledAero(const std::vector<double>& alpha_rad, const std::vector<double>& beta_rad,
                                const std::vector<double>& mach,
                                const std::function<double(int, double, double, double)>& f) {
  AeroDatabase db;
  db.shape = "sampled";
  db.ref_area_m2 = 1.0;
  db.ref_length_m = 1.0;
  db.alpha_rad = alpha_rad;
  db.beta_rad = beta_rad;
  db.mach = mach;
  for (int c = 0; c < kNumStaticCoefs; ++c) {
    CoefficientData& d = db.statics[c];
    d.present = true;
    d.constant = false;
    d.table.resize(db.NumNodes());
    for (std::size_t im = 0; im < mach.size(); ++im)
      for (std::size_t ib = 0; ib < beta_rad.size(); ++ib)
        for (std::size_t ia = 0; ia < alpha_rad.size(); ++ia)
          d.table[db.NodeIndex(ia, ib, im)] = f(c, alpha_rad[ia], beta_rad[ib], mach[im]);
  }
  return db;
}

inline std::vector<double> Range(double lo, double hi, double step) {
  std::vector<double> v;
  const int n = static_cast<int>(std::lround((hi - lo) / step));
  for (int i = 0; i <= n; ++i) v.push_back(lo + step * i);
  return v;
}

// A brick-like body with static coefficients that depend on alpha, beta and
// Mach (15-degree steps), and constant damping derivatives: every load path
// of the equations is exercised.
inline AeroDatabase TumblingBodyAero() {
  const double d = kDegToRad;
  AeroDatabase db = SampledAero(Range(-180 * d, 180 * d, 15 * d), Range(-90 * d, 90 * d, 15 * d), {0.0, 0.3, 0.8, 1.5},
                                [](int c, double a, double b, double M) {
                                  const double m = 1.0 + 0.2 * M;
                                  switch (c) {
                                    case kCX: return m * (-0.5 - 0.3 * std::sin(a) * std::sin(a) * std::cos(b));
                                    case kCY: return m * -0.4 * std::sin(b);
                                    case kCZ: return m * -0.6 * std::sin(a) * std::cos(b);
                                    case kCl: return 0.01 * std::sin(b);
                                    case kCm: return -0.05 * std::sin(a) * std::cos(b);
                                    default: return 0.05 * std::sin(b);
                                  }
                                });
  db.damping[kClp] = {true, true, -0.3, {}};
  db.damping[kCmq] = {true, true, -0.5, {}};
  db.damping[kCnr] = {true, true, -0.5, {}};
  return db;
}

// Uniform air, constant gravity, fixed-step RK4, no ground, t_max as given.
inline SimulationModel BaseModel(const Vec3d& g_W, double dt_s, double t_max_s) {
  SimulationModel m;
  m.env.atmosphere = AtmosphereKind::kUniform;
  m.env.gravity.g_W = g_W;
  m.integrator.method = Method::kRk4;
  m.integrator.dt_s = dt_s;
  m.end.t_max_s = t_max_s;
  m.end.ground = false;
  return m;
}

// The same absolute and relative tolerance on every state component (the
// adaptive methods need them; zero tolerances make every error infinite).
inline void SetTolerances(SimulationModel* m, double tol) {
  for (int i = 0; i < BodyState<double>::kSize; ++i) m->integrator.tol.abs[i] = m->integrator.tol.rel[i] = tol;
}

inline Mat3d Diag(double a, double b, double c) { return {{a, 0, 0, 0, b, 0, 0, 0, c}}; }

inline BodyInit MakeBody(const BodyParams<double>& params, const Vec3d& p_W, const Vec3d& v_W, const Quatd& q_WB,
                         const Vec3d& w_B) {
  BodyInit b;
  b.params = params;
  b.x0.set_p_W(p_W);
  b.x0.set_v_W(v_W);
  b.x0.set_q_WB(q_WB);
  b.x0.set_w_B(w_B);
  return b;
}

// n tumbling bodies of the two tables of the batch tests (TumblingBodyAero,
// then a sphere), with random mass, inertia, CM offset, position 30-110 m up,
// velocity, attitude and rates: the lanes of the batch-vs-scalar tests.
inline std::vector<BodyInit> RandomBodies(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<BodyInit> out;
  for (int i = 0; i < n; ++i) {
    const int id = i % 2;
    const double s = 1.0 + 0.3 * u(rng);
    const BodyParams<double> p = MakeBodyParams(2.0 * s, Diag(0.01 * s, 0.03 * s, 0.035 * s), 0.05, 0.2,
                                                {0.01 * u(rng), 0.0, 0.002}, id, NAN);
    const Quatd q = Normalized(Quatd{u(rng), u(rng), u(rng), u(rng) + 0.1});
    out.push_back(MakeBody(p, {5 * u(rng), 5 * u(rng), 30 + 40 * (u(rng) + 1)}, {20 * u(rng), 5 * u(rng), 10 * u(rng)}, q,
                           {3 * u(rng), 3 * u(rng), 3 * u(rng)}));
  }
  return out;
}

inline const Quatd kIdentity{1.0, 0.0, 0.0, 0.0};

inline double RelErr(double got, double want) { return std::fabs(got - want) / std::fabs(want); }

}  // namespace dtraj::test
