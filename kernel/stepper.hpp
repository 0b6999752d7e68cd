// One integration step of a group of lanes, each with its own time, step size
// and status: step-size control, end conditions and the location of ground
// and box crossings inside the step. Lane-generic; kernels never throw, they
// set status codes (kernel/lane_status.hpp).
#pragma once

#include <limits>

#include "kernel/environment.hpp"
#include "kernel/integrators.hpp"
#include "kernel/lane_status.hpp"

namespace dtraj {

struct IntegratorSettings {
  Method method = Method::kRk4;
  double dt_s = 0.01;        // the fixed step, or the first step of an adaptive run [s]
  double dt_min_s = 1e-6;    // adaptive: smallest step; a step this small is accepted anyway (and counted) [s]
  double dt_max_s = 1.0;     // adaptive: largest step [s]
  double safety = 0.9;       // adaptive: h_new = h * safety * ratio^(-1/5)
  double min_factor = 0.2;   // adaptive: bounds of the step-size change per step
  double max_factor = 5.0;
  Tolerances tol{};          // adaptive: per-component tolerances
  double steps_per_cell = 0; // >= 1: at least this many steps per CFD cell crossed (0: off)
};

struct EndConditions {
  double t_max_s = 60.0;           // time limit [s]
  bool ground = true;              // stop where the altitude falls to ground_altitude_m
  double ground_altitude_m = 0.0;  // [m]
  bool box = false;                // stop on leaving the box [box_min_W, box_max_W]
  Vec3d box_min_W{0, 0, 0}, box_max_W{0, 0, 0};  // [m]
  double max_steps = 1e8;          // accepted-step limit
  double event_tolerance_m = 1e-9; // crossing located to this distance from the surface [m]
};

// Integration state of a group of lanes.
template <class V>
struct LaneIntegrator {
  BodyState<V> x;   // state at t_s
  V t_s;            // [s]
  V h_s;            // next step size to try [s]
  V status;         // LaneStatus as an exact integer
  BodyState<V> k1;  // f(t_s, x) when k1_valid (Dormand-Prince first-same-as-last)
  V k1_valid;       // 1: k1 is valid, 0: not
  V cell_m;         // CFD cell size at x, from the evaluation that gave k1 (steps_per_cell); inf outside a field [m]
  // counters
  V steps;             // accepted steps
  V rejected;          // rejected adaptive attempts
  V evals;             // derivative evaluations
  V out_of_table_steps;  // accepted steps during which the aero table was clamped
  V rate_clamp_steps;    // accepted steps with clamped damping rates
  V atmosphere_clamp_steps;  // accepted steps outside the atmosphere model's range
  V min_step_steps;      // steps accepted at dt_min despite the tolerance
};

// Visits every lane value of a LaneIntegrator in a fixed order (the SoA
// field list: lane copies, refill and compaction are built on it). Keep it
// in step with the struct; a test checks the count against sizeof.
template <class V, class F>
DTRAJ_HD void ForEachLaneValue(LaneIntegrator<V>& L, F&& f) {
  ForEachLaneValue(L.x, f);
  f(L.t_s);
  f(L.h_s);
  f(L.status);
  ForEachLaneValue(L.k1, f);
  f(L.k1_valid);
  f(L.cell_m);
  f(L.steps);
  f(L.rejected);
  f(L.evals);
  f(L.out_of_table_steps);
  f(L.rate_clamp_steps);
  f(L.atmosphere_clamp_steps);
  f(L.min_step_steps);
}

// Signed distance to the nearest end surface: altitude above the ground and
// distance inside the box; <= 0 once a body has crossed one.
template <class V>
DTRAJ_HD V EndSurfaceDistance(const Environment& env, const EndConditions& end, const BodyState<V>& x,
                              MaskOf<V>* ground_is_nearest) {
  const V inf(std::numeric_limits<double>::infinity());
  const V d_ground = end.ground ? Altitude(env, x.p_W()) - V(end.ground_altitude_m) : inf;
  V d_box = inf;
  if (end.box) {
    const Vec3<V> p = x.p_W();
    d_box = Min(Min(Min(p.x - V(end.box_min_W.x), V(end.box_max_W.x) - p.x),
                    Min(p.y - V(end.box_min_W.y), V(end.box_max_W.y) - p.y)),
                Min(p.z - V(end.box_min_W.z), V(end.box_max_W.z) - p.z));
  }
  if (ground_is_nearest) *ground_is_nearest = d_ground <= d_box;
  return Min(d_ground, d_box);
}

// The step of the configured method from (t, x) over h, k1 = f(t, x).
template <class V, class System>
DTRAJ_HD StepAttempt<V> AttemptStep(System& sys, const IntegratorSettings& s, const V& t, const BodyState<V>& x,
                                    const V& h, const BodyState<V>& k1) {
  switch (s.method) {
    case Method::kRk4Doubling: return Rk4DoublingStep(sys, s.tol, t, x, h, k1);
    case Method::kDormandPrince54: return Dp54Step(sys, s.tol, t, x, h, k1);
    case Method::kRk4: break;
  }
  StepAttempt<V> r;
  r.x_new = Rk4Step(sys, t, x, h, k1);
  r.error_ratio = V(0.0);
  r.k_new = k1;  // not reusable
  r.evals = 3.0;
  return r;
}

// Advances every running lane in `active` by one accepted step (or one
// rejected attempt). Ends lanes at the time limit, at a located ground or box
// crossing, on a non-finite state, on leaving the table under the stop policy
// and at the step limit.
template <class V, class System>
DTRAJ_HD void AdvanceLanes(System& sys, const IntegratorSettings& s, const EndConditions& end,
                           OutOfTablePolicy table_policy, LaneIntegrator<V>* L, MaskOf<V> active) {
  active = active && (L->status == V(double(LaneStatus::kRunning)));
  if (NoneOf(active)) return;
  const bool adaptive = s.method != Method::kRk4;
  const bool fsal = s.method == Method::kDormandPrince54;

  // k1 = f(t, x), reused from the last accepted step where the method allows it
  // (Dormand-Prince: the last stage is the derivative at the new point). The
  // cell size at x comes with it.
  sys.ResetFlags();
  BodyState<V> k1 = L->k1;
  const MaskOf<V> need_k1 = fsal ? (active && (L->k1_valid == V(0.0))) : active;
  if (AnyOf(need_k1)) {
    k1 = Select(need_k1, sys.Derivative(L->t_s, L->x), k1);
    L->cell_m = Select(need_k1, sys.CellSize(), L->cell_m);
  }
  L->evals = Select(need_k1, L->evals + V(1.0), L->evals);

  // step size: the controller's proposal, capped by the time limit and the cell size
  const V t_left = V(end.t_max_s) - L->t_s;
  V h = Min(L->h_s, t_left);
  if (s.steps_per_cell >= 1.0) h = Min(h, sys.StepLimit(L->x, L->cell_m, s.steps_per_cell));
  if (adaptive) h = Max(h, Min(V(s.dt_min_s), t_left));
  const MaskOf<V> hits_time_limit = h >= t_left;

  const StepAttempt<V> att = AttemptStep(sys, s, L->t_s, L->x, h, k1);
  const V cell_new = sys.CellSize();  // at x_new for Dormand-Prince, whose last stage is there
  L->evals = Select(active, L->evals + V(att.evals), L->evals);
  const MaskOf<V> finite = AllFinite(att.x_new) && (att.error_ratio == att.error_ratio);
  if (fsal) {
    // k1 belongs to the unchanged state of a rejected lane; accepted lanes
    // take the new last stage below. Whoever changes a state between steps
    // (a rebound) must clear k1_valid. (Before any early return: a lane's
    // bookkeeping must not depend on what the other lanes did.)
    L->k1 = Select(active, k1, L->k1);
    L->k1_valid = Select(active, V(1.0), L->k1_valid);
  }

  // acceptance and the next step size
  MaskOf<V> accept = active && finite;
  if (adaptive) {
    const MaskOf<V> at_min = h <= V(s.dt_min_s) * V(1.0 + 1e-12);
    const MaskOf<V> within = att.error_ratio <= V(1.0);
    accept = accept && (within || at_min);
    L->min_step_steps = Select(accept && !within, L->min_step_steps + V(1.0), L->min_step_steps);
    const V ratio = Max(att.error_ratio, V(1e-30));
    V factor = Clamp(V(s.safety) * Exp(V(-0.2) * Log(ratio)), V(s.min_factor), V(s.max_factor));  // ratio^(-1/5)
    factor = Select(finite, factor, V(s.min_factor));
    const V h_next = Clamp(h * factor, V(s.dt_min_s), V(s.dt_max_s));
    // a step shortened to meet the time limit does not shrink the controller's proposal
    L->h_s = Select(active, Select(accept && hits_time_limit, Max(L->h_s, h_next), h_next), L->h_s);
    L->rejected = Select(active && finite && !accept, L->rejected + V(1.0), L->rejected);
  }
  // a non-finite step that cannot shrink further ends the lane with the last finite state
  MaskOf<V> blown = active && !finite;
  if (adaptive) blown = blown && (h <= V(s.dt_min_s) * V(1.0 + 1e-12));
  L->status = Select(blown, V(double(LaneStatus::kNonFinite)), L->status);

  // the aero table under the stop policy: keep the last state inside the table
  const MaskOf<V> left_table = accept && sys.OutOfTable();
  if (table_policy == OutOfTablePolicy::kStop) {
    L->status = Select(left_table, V(double(LaneStatus::kOutOfTable)), L->status);
    accept = accept && !left_table;
  }
  L->out_of_table_steps = Select(left_table, L->out_of_table_steps + V(1.0), L->out_of_table_steps);
  L->rate_clamp_steps = Select(accept && sys.RateClamped(), L->rate_clamp_steps + V(1.0), L->rate_clamp_steps);
  L->atmosphere_clamp_steps =
      Select(accept && sys.AtmosphereClamped(), L->atmosphere_clamp_steps + V(1.0), L->atmosphere_clamp_steps);
  if (NoneOf(accept)) return;

  // ground and box crossings inside the step: regula falsi (Illinois) on the
  // distance along re-integrated partial steps of the same method.
  MaskOf<V> ground_nearest;
  const V g0 = EndSurfaceDistance(sys.environment(), end, L->x, nullptr);
  const V g1 = EndSurfaceDistance(sys.environment(), end, att.x_new, &ground_nearest);
  const MaskOf<V> crossed = accept && (g1 <= V(0.0));
  BodyState<V> x_end = att.x_new;
  V h_end = h;
  if (AnyOf(crossed)) {
    V s_lo(0.0), s_hi = h, G_lo = g0, G_hi = g1;
    MaskOf<V> open = crossed && (g0 > V(0.0));  // a lane starting on the surface ends at once
    x_end = Select(crossed && !open, L->x, x_end);
    h_end = Select(crossed && !open, V(0.0), h_end);
    V side(0.0);  // which end moved last: -1 upper, +1 lower
    for (int it = 0; it < 60 && AnyOf(open); ++it) {
      const V s_try = Select(open, s_hi - G_hi * (s_hi - s_lo) / (G_hi - G_lo), h);
      const StepAttempt<V> part = AttemptStep(sys, s, L->t_s, L->x, s_try, k1);
      L->evals = Select(open, L->evals + V(part.evals), L->evals);
      const V G = EndSurfaceDistance(sys.environment(), end, part.x_new, nullptr);
      const MaskOf<V> done = open && ((Abs(G) <= V(end.event_tolerance_m)) || (s_hi - s_lo <= V(1e-14) * h));
      x_end = Select(done, part.x_new, x_end);
      h_end = Select(done, s_try, h_end);
      // Illinois: halve the stale end's value when the same end is kept twice
      const MaskOf<V> below = G <= V(0.0);
      const MaskOf<V> upd_hi = open && !done && below;
      const MaskOf<V> upd_lo = open && !done && !below;
      G_lo = Select(upd_hi && side == V(-1.0), G_lo * V(0.5), G_lo);
      G_hi = Select(upd_lo && side == V(1.0), G_hi * V(0.5), G_hi);
      s_hi = Select(upd_hi, s_try, s_hi);
      G_hi = Select(upd_hi, G, G_hi);
      s_lo = Select(upd_lo, s_try, s_lo);
      G_lo = Select(upd_lo, G, G_lo);
      side = Select(upd_hi, V(-1.0), Select(upd_lo, V(1.0), side));
      open = open && !done;
    }
    L->status = Select(crossed, Select(ground_nearest, V(double(LaneStatus::kGround)),
                                       V(double(LaneStatus::kExitedDomain))),
                       L->status);
  }

  // commit
  L->x = Select(accept, x_end, L->x);
  const V t_new = Select(hits_time_limit && !crossed, V(end.t_max_s), L->t_s + h_end);
  L->t_s = Select(accept, t_new, L->t_s);
  L->steps = Select(accept, L->steps + V(1.0), L->steps);
  if (fsal) L->k1 = Select(accept, att.k_new, L->k1);
  if (fsal) L->cell_m = Select(accept, cell_new, L->cell_m);
  L->status = Select(accept && hits_time_limit && !crossed && L->status == V(double(LaneStatus::kRunning)),
                     V(double(LaneStatus::kTimeLimit)), L->status);
  L->status = Select(accept && L->steps >= V(end.max_steps) && L->status == V(double(LaneStatus::kRunning)),
                     V(double(LaneStatus::kMaxSteps)), L->status);
}

}  // namespace dtraj
