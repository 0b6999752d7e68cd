// Explicit Runge-Kutta steps driven by constexpr tableaus (the MuJoCo pattern):
// classic RK4 (fixed step, and adaptive by step doubling) and the embedded
// Dormand-Prince 5(4) pair. The attitude quaternion is carried through the
// stages as a 4-vector and renormalised once per step.
//
// A System provides `BodyState<V> Derivative(const V& t, const BodyState<V>& x)`.
#pragma once

#include "kernel/body_state.hpp"

namespace dtraj {

enum class Method { kRk4, kRk4Doubling, kDormandPrince54 };

struct Rk4Tableau {
  static constexpr int kStages = 4;
  static constexpr double c[4] = {0.0, 0.5, 0.5, 1.0};
  static constexpr double a[4][4] = {{0, 0, 0, 0}, {0.5, 0, 0, 0}, {0, 0.5, 0, 0}, {0, 0, 1.0, 0}};
  static constexpr double b[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
};

// Dormand & Prince (1980), RK5(4)7FM; the 7th stage is the derivative at the
// new point (first-same-as-last), so an accepted step costs 6 evaluations.
struct Dp54Tableau {
  static constexpr int kStages = 7;
  static constexpr double c[7] = {0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0};
  static constexpr double a[7][7] = {
      {0, 0, 0, 0, 0, 0, 0},
      {1.0 / 5.0, 0, 0, 0, 0, 0, 0},
      {3.0 / 40.0, 9.0 / 40.0, 0, 0, 0, 0, 0},
      {44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0, 0, 0, 0},
      {19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0, 0, 0},
      {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0, 0},
      {35.0 / 384.0, 0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0}};
  // 5th-order weights (equal to the last row of a) and 4th-order weights.
  static constexpr double b[7] = {35.0 / 384.0, 0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0};
  static constexpr double b_low[7] = {5179.0 / 57600.0, 0, 7571.0 / 16695.0, 393.0 / 640.0,
                                      -92097.0 / 339200.0, 187.0 / 2100.0, 1.0 / 40.0};
};

// x + h sum_j w_j k_j, skipping zero weights (uniform over lanes).
template <int N, class V>
DTRAJ_HD BodyState<V> Combine(const BodyState<V>& x, const V& h, const BodyState<V> (&k)[N], const double (&w)[N],
                              int count) {
  BodyState<V> y = x;
  for (int j = 0; j < count; ++j) {
    if (w[j] == 0.0) continue;
    const V hw = h * V(w[j]);
    for (int i = 0; i < BodyState<V>::kSize; ++i) y.s[i] = MulAdd(hw, k[j].s[i], y.s[i]);
  }
  return y;
}

// Stages 2..S of tableau T; k[0] = f(t, x) must be given.
template <class T, class V, class System>
DTRAJ_HD void RkStages(System& sys, const V& t, const BodyState<V>& x, const V& h,
                       BodyState<V> (&k)[T::kStages], int last_stage = T::kStages) {
  for (int s = 1; s < last_stage; ++s) {
    const BodyState<V> xs = Combine(x, h, k, T::a[s], s);
    k[s] = sys.Derivative(t + V(T::c[s]) * h, xs);
  }
}

// One classic RK4 step from (t, x) given k1 = f(t, x); attitude renormalised.
template <class V, class System>
DTRAJ_HD BodyState<V> Rk4Step(System& sys, const V& t, const BodyState<V>& x, const V& h, const BodyState<V>& k1) {
  BodyState<V> k[4];
  k[0] = k1;
  RkStages<Rk4Tableau>(sys, t, x, h, k);
  BodyState<V> y = Combine(x, h, k, Rk4Tableau::b, 4);
  NormalizeAttitude(&y);
  return y;
}

// Per-component error tolerances: component i passes when
// |err_i| <= abs[i] + rel[i] max(|x_i|, |x_new_i|).
struct Tolerances {
  double abs[BodyState<double>::kSize];
  double rel[BodyState<double>::kSize];
};

template <class V>
DTRAJ_HD V ErrorRatio(const Tolerances& tol, const BodyState<V>& x0, const BodyState<V>& x1, const BodyState<V>& err) {
  V worst(0.0);
  for (int i = 0; i < BodyState<V>::kSize; ++i) {
    const V scale = V(tol.abs[i]) + V(tol.rel[i]) * Max(Abs(x0.s[i]), Abs(x1.s[i]));
    worst = Max(worst, Abs(err.s[i]) / scale);
  }
  return worst;
}

template <class V>
struct StepAttempt {
  BodyState<V> x_new;
  V error_ratio;   // <= 1: within tolerance (0 for fixed steps)
  BodyState<V> k_new;  // f(t + h, x_new) where the method computed it (Dormand-Prince)
  double evals;    // derivative evaluations spent (uniform over lanes)
};

// Step doubling: one RK4 step of h against two of h/2 (they share k1). The
// two half steps are kept; (x_half - x_full)/15 estimates their error.
template <class V, class System>
DTRAJ_HD StepAttempt<V> Rk4DoublingStep(System& sys, const Tolerances& tol, const V& t, const BodyState<V>& x,
                                        const V& h, const BodyState<V>& k1) {
  const V half = V(0.5) * h;
  const BodyState<V> full = Rk4Step(sys, t, x, h, k1);
  const BodyState<V> mid = Rk4Step(sys, t, x, half, k1);
  const BodyState<V> k_mid = sys.Derivative(t + half, mid);
  StepAttempt<V> r;
  r.x_new = Rk4Step(sys, t + half, mid, half, k_mid);
  BodyState<V> err;
  for (int i = 0; i < BodyState<V>::kSize; ++i) err.s[i] = (r.x_new.s[i] - full.s[i]) * V(1.0 / 15.0);
  r.error_ratio = ErrorRatio(tol, x, r.x_new, err);
  r.k_new = k_mid;  // not f(t + h, x_new): callers must not reuse it
  r.evals = 10.0;   // 3 + 1 + 3 + 3 after the shared k1
  return r;
}

// Dormand-Prince 5(4), local extrapolation (the 5th-order solution is kept).
template <class V, class System>
DTRAJ_HD StepAttempt<V> Dp54Step(System& sys, const Tolerances& tol, const V& t, const BodyState<V>& x, const V& h,
                                 const BodyState<V>& k1) {
  BodyState<V> k[7];
  k[0] = k1;
  RkStages<Dp54Tableau>(sys, t, x, h, k, 6);
  StepAttempt<V> r;
  r.x_new = Combine(x, h, k, Dp54Tableau::b, 6);
  NormalizeAttitude(&r.x_new);
  // last stage at the renormalised new state, so that it is exactly the next step's k1
  k[6] = sys.Derivative(t + h, r.x_new);
  BodyState<V> err;
  for (int i = 0; i < BodyState<V>::kSize; ++i) {
    V e(0.0);
    for (int j = 0; j < 7; ++j) {
      const double d = Dp54Tableau::b[j] - Dp54Tableau::b_low[j];
      if (d != 0.0) e = MulAdd(V(d), k[j].s[i], e);
    }
    err.s[i] = h * e;
  }
  r.error_ratio = ErrorRatio(tol, x, r.x_new, err);
  r.k_new = k[6];
  r.evals = 6.0;
  return r;
}

}  // namespace dtraj
