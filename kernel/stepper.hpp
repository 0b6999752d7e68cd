// One integration step of a group of lanes, each with its own time, step size
// and status: step-size control, end conditions and the location of ground
// and box crossings inside the step. Lane-generic; kernels never throw, they
// set status codes (kernel/lane_status.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernel/environment.hpp"
#include "kernel/integrators.hpp"
#include "kernel/lane_status.hpp"
#include "kernel/surface_scene.hpp"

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
  double wall_steps = 0;     // >= 1: at least this many steps over the distance to a facility surface (0: off)
  // > 0: every lane's steps also end on the output times t0 + k output_dt_s
  // after its release (history rows at fixed times, for every method) [s]
  double output_dt_s = 0;
};

struct EndConditions {
  double t_max_s = 60.0;           // time limit [s]
  bool ground = true;              // stop where the altitude falls to ground_altitude_m
  double ground_altitude_m = 0.0;  // [m]
  bool box = false;                // stop on leaving the box [box_min_W, box_max_W]
  Vec3d box_min_W{0, 0, 0}, box_max_W{0, 0, 0};  // [m]
  double max_steps = 1e8;          // accepted-step limit
  double max_contacts = 1000;      // facility contacts per sample: the flight ends (max_contacts) at this many
  double event_tolerance_m = 1e-9; // crossing located to this distance from the surface [m]
};

// Integration state of a group of lanes.
template <class V>
struct LaneIntegrator {
  BodyState<V> x;   // state at t_s
  V t_s;            // [s]
  V t0_s;           // release time: the fixed step's and the output times' grids start here [s]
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
  V contacts;            // facility contacts (events) so far
};

// Visits every lane value of a LaneIntegrator in a fixed order (the SoA
// field list: lane copies, refill and compaction are built on it). Keep it
// in step with the struct; a test checks the count against sizeof.
template <class V, class F>
DTRAJ_HD void ForEachLaneValue(LaneIntegrator<V>& L, F&& f) {
  ForEachLaneValue(L.x, f);
  f(L.t_s);
  f(L.t0_s);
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
  f(L.contacts);
}

// The first point t0 + k G (k integer) of a time grid strictly after t. A
// time within round-off of a grid point counts as on it (times that ended on
// the grid are snapped to its points, so they never drift), so the next point
// is a whole interval on, never a sliver.
template <class V>
DTRAJ_HD V NextGridTime(const V& t, const V& t0, double G) {
  const V k = (t - t0) * V(1.0 / G);
  return t0 + (Floor(k * V(1.0 + 1e-12) + V(1e-9)) + V(1.0)) * V(G);
}

// Signed distance to the nearest end surface: altitude above the ground and
// distance inside the box; <= 0 once a body has crossed one. up_W: env.up_W().
template <class V>
DTRAJ_HD V EndSurfaceDistance(const Environment& env, const Vec3d& up_W, const EndConditions& end,
                              const BodyState<V>& x, MaskOf<V>* ground_is_nearest) {
  const V inf(std::numeric_limits<double>::infinity());
  const V d_ground = end.ground ? Altitude(env, x.p_W(), up_W) - V(end.ground_altitude_m) : inf;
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

// Lanes whose point p lies inside the scene's range (false for NaN).
template <class V>
MaskOf<V> InSceneRange(const SceneRange& r, const Vec3<V>& p) {
  const V w(r.half_width_m);
  return (Abs(p.x - V(r.origin_W.x)) <= w) && (Abs(p.y - V(r.origin_W.y)) <= w) && (Abs(p.z - V(r.origin_W.z)) <= w);
}

// The facility surfaces crossed by the lanes in `active` moving from a at
// t_a to b at t_b (one batch query), as planes in the crossed surface's own
// frame S (W for a fixed surface): unit normal on the body's side and a point
// of the surface.
template <class V>
void FindSurfaceCrossings(const SurfaceScene& scene, const Vec3<V>& a, const V& t_a, const Vec3<V>& b, const V& t_b,
                          MaskOf<V> active, MaskOf<V>* hit, Vec3<V>* n_S, Vec3<V>* p_S, V* surface) {
  constexpr int W = LaneTraits<V>::kWidth;
  double ax[W], ay[W], az[W], bx[W], by[W], bz[W], ta[W], tb[W], on[W];
  StoreLanes(a.x, ax), StoreLanes(a.y, ay), StoreLanes(a.z, az);
  StoreLanes(b.x, bx), StoreLanes(b.y, by), StoreLanes(b.z, bz);
  StoreLanes(t_a, ta), StoreLanes(t_b, tb);
  StoreLanes(Select(active, V(1.0), V(0.0)), on);
  Vec3d A[W], B[W];
  double TA[W], TB[W];
  int lane[W], n = 0;
  for (int i = 0; i < W; ++i) {
    if (on[i] == 0.0) continue;
    A[n] = {ax[i], ay[i], az[i]}, B[n] = {bx[i], by[i], bz[i]}, TA[n] = ta[i], TB[n] = tb[i], lane[n] = i;
    ++n;
  }
  SurfaceHit hits[W];
  bool crossed[W];
  if (n > 0) scene.FirstHits(n, A, TA, B, TB, crossed, hits);
  double h[W] = {}, nx[W] = {}, ny[W] = {}, nz[W] = {}, px[W] = {}, py[W] = {}, pz[W] = {}, sf[W] = {};
  for (int i = 0; i < W; ++i) nz[i] = 1.0, sf[i] = -1.0;
  for (int k = 0; k < n; ++k) {
    if (!crossed[k]) continue;
    const int i = lane[k];
    h[i] = 1.0;
    nx[i] = hits[k].n_S.x, ny[i] = hits[k].n_S.y, nz[i] = hits[k].n_S.z;
    px[i] = hits[k].p_S.x, py[i] = hits[k].p_S.y, pz[i] = hits[k].p_S.z;
    sf[i] = hits[k].surface;
  }
  *hit = LoadLanes<V>(h) > V(0.0);
  *n_S = {LoadLanes<V>(nx), LoadLanes<V>(ny), LoadLanes<V>(nz)};
  *p_S = {LoadLanes<V>(px), LoadLanes<V>(py), LoadLanes<V>(pz)};
  *surface = LoadLanes<V>(sf);
}

// The crossed surfaces' planes (from FindSurfaceCrossings) in W at the lanes'
// times t, and the velocity in W of the surface point at the lanes' positions
// x (its frame's velocity and rotation). A fixed surface's plane is returned
// as it is, with no velocity; a moving one is placed lane by lane (contacts
// are rare: only lanes in `lanes` on a moving surface pay for it).
template <class V>
struct SurfacePlanes {
  const SurfaceScene* scene = nullptr;
  MaskOf<V> hit;
  Vec3<V> n_S, p_S;
  V surface;

  void At(const V& t, const Vec3<V>& x, MaskOf<V> lanes, Vec3<V>* n_W, Vec3<V>* p_W, Vec3<V>* v_W) const {
    *n_W = n_S, *p_W = p_S;
    *v_W = {V(0.0), V(0.0), V(0.0)};
    if (!scene || !scene->Moving() || NoneOf(lanes && hit)) return;
    constexpr int W = LaneTraits<V>::kWidth;
    double tt[W], sf[W], on[W], q[9][W];
    StoreLanes(t, tt), StoreLanes(surface, sf), StoreLanes(Select(lanes && hit, V(1.0), V(0.0)), on);
    const V* in[9] = {&n_S.x, &n_S.y, &n_S.z, &p_S.x, &p_S.y, &p_S.z, &x.x, &x.y, &x.z};
    for (int c = 0; c < 9; ++c) StoreLanes(*in[c], q[c]);
    double out[9][W];
    for (int i = 0; i < W; ++i) {
      const Vec3d n{q[0][i], q[1][i], q[2][i]}, p{q[3][i], q[4][i], q[5][i]};
      Vec3d n_w = n, p_w = p, v_w{0, 0, 0};
      const int s = static_cast<int>(sf[i]);
      if (on[i] != 0.0 && scene->SurfaceMoves(s)) {
        const FramePose P = scene->SurfaceFrame(s, tt[i]);
        n_w = P.VectorW(n), p_w = P.PointW(p), v_w = P.PointVelocityW({q[6][i], q[7][i], q[8][i]});
      }
      out[0][i] = n_w.x, out[1][i] = n_w.y, out[2][i] = n_w.z, out[3][i] = p_w.x, out[4][i] = p_w.y;
      out[5][i] = p_w.z, out[6][i] = v_w.x, out[7][i] = v_w.y, out[8][i] = v_w.z;
    }
    *n_W = {LoadLanes<V>(out[0]), LoadLanes<V>(out[1]), LoadLanes<V>(out[2])};
    *p_W = {LoadLanes<V>(out[3]), LoadLanes<V>(out[4]), LoadLanes<V>(out[5])};
    *v_W = {LoadLanes<V>(out[6]), LoadLanes<V>(out[7]), LoadLanes<V>(out[8])};
  }
};

// The surfaces' responses at located contacts, lane by lane (contacts are
// rare, and the scalar response is the one physics source of both paths):
// new velocity and rates, the end of a flight, and one event per contact.
// n_W is the crossed plane's normal at the contact's time. On a moving
// surface the response acts on the velocity and rates relative to the
// surface at the contact point and returns them to W; the event records the
// relative speeds and energy and the point in the surface's frame.
template <class V>
void RespondToContacts(const SurfaceScene& scene, const V& mass_kg, const V& t_s, const Vec3<V>& n_W, const V& surface,
                       MaskOf<V> contact, BodyState<V>* x, V* status, ContactSink* sink) {
  constexpr int W = LaneTraits<V>::kWidth;
  double st[BodyState<V>::kSize][W], m[W], t[W], nx[W], ny[W], nz[W], sf[W], on[W], stat[W];
  for (int c = 0; c < BodyState<V>::kSize; ++c) StoreLanes(x->s[c], st[c]);
  StoreLanes(mass_kg, m), StoreLanes(t_s, t), StoreLanes(n_W.x, nx), StoreLanes(n_W.y, ny), StoreLanes(n_W.z, nz);
  StoreLanes(surface, sf), StoreLanes(Select(contact, V(1.0), V(0.0)), on), StoreLanes(*status, stat);
  const double clearance = scene.Clearance();
  for (int i = 0; i < W; ++i) {
    if (on[i] == 0.0) continue;
    SurfaceHit hit;
    hit.n_W = {nx[i], ny[i], nz[i]};
    hit.p_W = Vec3d{st[0][i], st[1][i], st[2][i]} - hit.n_W * clearance;  // the surface point below the body
    hit.surface = static_cast<std::int32_t>(sf[i]);
    const bool moves = scene.SurfaceMoves(hit.surface);
    ContactEvent e;
    e.t_s = t[i];
    e.surface = hit.surface;
    e.p_W = hit.p_W;
    e.n_W = hit.n_W;
    e.v_in_W = {st[3][i], st[4][i], st[5][i]};
    Vec3d v = e.v_in_W, w{st[10][i], st[11][i], st[12][i]};
    // the surface's motion at the contact: velocity of its point, rotation in body axes
    Vec3d v_surf_W{0, 0, 0}, w_surf_B{0, 0, 0};
    e.p_S = hit.p_W;
    if (moves) {
      const FramePose P = scene.SurfaceFrame(hit.surface, t[i]);
      e.p_S = P.PointF(hit.p_W);
      v_surf_W = P.PointVelocityW(hit.p_W);
      const Quatd q_WB{st[6][i], st[7][i], st[8][i], st[9][i]};
      w_surf_B = RotateInv(ToMatrix(Normalized(q_WB)), P.w_W);
      v = v - v_surf_W, w = w - w_surf_B;
    }
    const double speed = Norm(v), vn = -Dot(v, hit.n_W);
    e.normal_speed_mps = vn;
    e.tangential_speed_mps = Norm(v + vn * hit.n_W);
    e.incidence_deg = speed > 0 ? std::acos(std::clamp(vn / speed, -1.0, 1.0)) * kRadToDeg : 0.0;
    e.kinetic_energy_J = 0.5 * m[i] * speed * speed;
    e.kind = scene.Respond(hit, m[i], &v, &w);
    if (moves) v = v + v_surf_W, w = w + w_surf_B;
    e.v_out_W = v;
    st[3][i] = v.x, st[4][i] = v.y, st[5][i] = v.z;
    st[10][i] = w.x, st[11][i] = w.y, st[12][i] = w.z;
    if (e.kind == ContactKind::kPass) {
      // through the target: a clearance behind it, so that it is not met again
      st[0][i] -= 2 * clearance * hit.n_W.x, st[1][i] -= 2 * clearance * hit.n_W.y, st[2][i] -= 2 * clearance * hit.n_W.z;
    }
    const LaneStatus end = e.kind == ContactKind::kImpact ? LaneStatus::kImpact
                           : e.kind == ContactKind::kTarget ? LaneStatus::kTarget
                           : e.kind == ContactKind::kAtRest ? LaneStatus::kAtRest
                                                            : LaneStatus::kRunning;
    if (end != LaneStatus::kRunning) stat[i] = double(end);
    if (sink) sink->Record(i, e);
  }
  for (int c = 0; c < BodyState<V>::kSize; ++c) x->s[c] = LoadLanes<V>(st[c]);
  *status = LoadLanes<V>(stat);
}

// The largest step that keeps `wall_steps` steps over the distance d to the
// nearest facility surface, h <= d / (wall_steps |v|), so that the straight
// segments resolve a curved path near a wall. The query only reaches as far
// as the body can fly in the proposed step h (capped: far-point queries are
// the slow ones), and the limit never goes below the scene's clearance over
// |v| (no Zeno steps at the wall: the crossing test takes over there).
template <class V>
V WallStepLimit(const SurfaceScene& scene, const V& t, const BodyState<V>& x, const V& h, double wall_steps,
                MaskOf<V> active) {
  constexpr int W = LaneTraits<V>::kWidth;
  const V speed = Norm(x.v_W());
  double px[W], py[W], pz[W], tt[W], v[W], hh[W], on[W], out[W];
  StoreLanes(x.s[0], px), StoreLanes(x.s[1], py), StoreLanes(x.s[2], pz), StoreLanes(t, tt);
  StoreLanes(speed, v), StoreLanes(h, hh), StoreLanes(Select(active, V(1.0), V(0.0)), on);
  for (int i = 0; i < W; ++i) {
    out[i] = std::numeric_limits<double>::infinity();
    if (on[i] == 0.0 || !(v[i] > 0.0) || !std::isfinite(hh[i])) continue;
    SurfaceHit wall;
    if (!scene.Nearest({px[i], py[i], pz[i]}, tt[i], v[i] * hh[i] * wall_steps, &wall)) continue;
    out[i] = std::max(wall.distance_m, scene.Clearance()) / (wall_steps * v[i]);
  }
  return LoadLanes<V>(out);
}

// Advances every running lane in `active` by one accepted step (or one
// rejected attempt). Ends lanes at the time limit, at a located ground or box
// crossing, on a non-finite state, on leaving the table under the stop policy
// and at the step limit.
template <class V, class System>
DTRAJ_HD void AdvanceLanes(System& sys, const IntegratorSettings& s, const EndConditions& end,
                           OutOfTablePolicy table_policy, LaneIntegrator<V>* L, MaskOf<V> active,
                           ContactSink* contacts = nullptr) {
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

  // The next time a step must end on: the time limit, the fixed step's grid
  // t0 + k dt (so that times are n dt exactly, also after a contact ended a
  // step between grid points) and the output times t0 + k output_dt.
  V t_stop(end.t_max_s);
  if (!adaptive) t_stop = Min(t_stop, NextGridTime(L->t_s, L->t0_s, s.dt_s));
  if (s.output_dt_s > 0.0) t_stop = Min(t_stop, NextGridTime(L->t_s, L->t0_s, s.output_dt_s));
  const V t_left = t_stop - L->t_s;

  // step size: the controller's proposal, capped by the cell size and the
  // wall distance, then by the stop time
  V h = L->h_s;
  if (s.steps_per_cell >= 1.0) h = Min(h, sys.StepLimit(L->x, L->cell_m, s.steps_per_cell));
  if (s.wall_steps >= 1.0 && sys.environment().surfaces)
    h = Min(h, WallStepLimit(*sys.environment().surfaces, L->t_s, L->x, h, s.wall_steps, active));
  if (adaptive) h = Max(h, V(s.dt_min_s));
  // A step that reaches the stop time (to round-off: no sliver step after it)
  // ends on it: its length is t_left, or h itself where the two agree to
  // round-off (a fixed step stays exactly dt), and its time is t_stop exactly.
  const MaskOf<V> ends_on_stop = h >= t_left * V(1.0 - 1e-12);
  h = Select(ends_on_stop && (Abs(h - t_left) > V(1e-12) * t_left), t_left, h);
  const MaskOf<V> hits_time_limit = ends_on_stop && (t_stop >= V(end.t_max_s));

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
    // a step shortened to meet a stop time does not shrink the controller's proposal
    L->h_s = Select(active, Select(accept && ends_on_stop, Max(L->h_s, h_next), h_next), L->h_s);
    L->rejected = Select(active && finite && !accept, L->rejected + V(1.0), L->rejected);
  }
  // a non-finite step that cannot shrink further ends the lane with the last finite state
  MaskOf<V> blown = active && !finite;
  if (adaptive) blown = blown && (h <= V(s.dt_min_s) * V(1.0 + 1e-12));
  L->status = Select(blown, V(double(LaneStatus::kNonFinite)), L->status);

  // a step the facility scene cannot represent (finite, but beyond its local
  // frame's float range) ends the lane with the last state inside it, before
  // any query sees the segment
  const SurfaceScene* scene = sys.environment().surfaces;
  if (scene) {
    const SceneRange range = scene->Range();
    const MaskOf<V> far = accept && !(InSceneRange(range, L->x.p_W()) && InSceneRange(range, att.x_new.p_W()));
    L->status = Select(far, V(double(LaneStatus::kOutOfRange)), L->status);
    accept = accept && !far;
  }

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

  // Facility surfaces: the straight segment of every accepted step is tested
  // against the scene; a crossed surface becomes an event plane, held a
  // clearance in front of the surface so that the body stops just before it.
  // A moving surface is crossed on the relative motion (SurfaceScene::FirstHit),
  // and its plane moves with it: the distances below place it at each
  // (partial) step's time.
  const V inf(std::numeric_limits<double>::infinity());
  SurfacePlanes<V> planes;
  planes.scene = scene;
  planes.hit = NoLanes<V>();
  planes.n_S = {V(0.0), V(0.0), V(1.0)}, planes.p_S = {V(0.0), V(0.0), V(0.0)};
  planes.surface = V(-1.0);
  if (scene)
    FindSurfaceCrossings(*scene, L->x.p_W(), L->t_s, att.x_new.p_W(), L->t_s + h, accept, &planes.hit, &planes.n_S,
                         &planes.p_S, &planes.surface);
  const MaskOf<V> hit = planes.hit;
  const V clearance(scene ? scene->Clearance() : 0.0);
  // signed distance at time t to the nearest end surface (ground, box, a crossed facility surface)
  auto distance = [&](const BodyState<V>& x, const V& t, MaskOf<V>* ground_is_nearest, MaskOf<V>* surface_is_nearest) {
    const V d_end = EndSurfaceDistance(sys.environment(), sys.up_W(), end, x, ground_is_nearest);
    Vec3<V> n_W, p_W, v_W;
    planes.At(t, x.p_W(), hit, &n_W, &p_W, &v_W);
    const V d_surf = Select(hit, Dot(n_W, x.p_W() - p_W) - clearance, inf);
    if (surface_is_nearest) *surface_is_nearest = hit && (d_surf <= d_end);
    return Min(d_end, d_surf);
  };
  // the body's normal velocity relative to the crossed surface at time t (> 0: moving away)
  auto normal_velocity = [&](const BodyState<V>& x, const V& t) {
    Vec3<V> n_W, p_W, v_W;
    planes.At(t, x.p_W(), hit, &n_W, &p_W, &v_W);
    return Dot(x.v_W() - v_W, n_W);
  };

  // end-surface crossings inside the step: regula falsi (Illinois) on the
  // distance along re-integrated partial steps of the same method.
  MaskOf<V> ground_nearest, surface_nearest;
  const V g0 = distance(L->x, L->t_s, nullptr, nullptr);
  const V g1 = distance(att.x_new, L->t_s + h, &ground_nearest, &surface_nearest);
  const MaskOf<V> crossed = accept && (g1 <= V(0.0));
  BodyState<V> x_end = att.x_new;
  V h_end = h;
  if (AnyOf(crossed)) {
    V s_lo(0.0), s_hi = h, G_lo = g0, G_hi = g1;
    const V tol(end.event_tolerance_m);
    // A lane on the crossed surface (within the tolerance, as after a
    // rebound) and moving away from it meets it again later in the step, if
    // at all: its bracket starts where it is clear of the surface, found by
    // halving the step. (From the start, the search would find the point it
    // is leaving: a contact of a body moving away, nanoseconds later.) A lane
    // that is nowhere clear in the step stays where it is (below).
    MaskOf<V> on_surface;
    distance(L->x, L->t_s, nullptr, &on_surface);
    const MaskOf<V> leaving = crossed && on_surface && (g0 <= tol) && (normal_velocity(L->x, L->t_s) > V(0.0));
    MaskOf<V> cleared = NoLanes<V>();
    V s_probe = h;
    for (int it = 0; it < 40 && AnyOf(leaving && !cleared); ++it) {
      const MaskOf<V> probing = leaving && !cleared;
      s_probe = s_probe * V(0.5);
      const StepAttempt<V> part = AttemptStep(sys, s, L->t_s, L->x, s_probe, k1);
      L->evals = Select(probing, L->evals + V(part.evals), L->evals);
      const V G = distance(part.x_new, L->t_s + s_probe, nullptr, nullptr);
      const MaskOf<V> clear = probing && (G > tol);
      s_lo = Select(clear, s_probe, s_lo);
      G_lo = Select(clear, G, G_lo);
      cleared = cleared || clear;
    }
    // a lane starting on an end surface, or approaching a facility surface it is on, ends or meets it at once
    MaskOf<V> open = crossed && ((g0 > V(0.0) && !leaving) || cleared);
    x_end = Select(crossed && !open, L->x, x_end);
    h_end = Select(crossed && !open, V(0.0), h_end);
    V side(0.0);  // which end moved last: -1 upper, +1 lower
    for (int it = 0; it < 60 && AnyOf(open); ++it) {
      const V s_try = Select(open, s_hi - G_hi * (s_hi - s_lo) / (G_hi - G_lo), h);
      const StepAttempt<V> part = AttemptStep(sys, s, L->t_s, L->x, s_try, k1);
      L->evals = Select(open, L->evals + V(part.evals), L->evals);
      const V G = distance(part.x_new, L->t_s + s_try, nullptr, nullptr);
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
    // which surface the located point reached
    distance(x_end, L->t_s + h_end, &ground_nearest, &surface_nearest);
    L->status = Select(crossed && !surface_nearest,
                       Select(ground_nearest, V(double(LaneStatus::kGround)), V(double(LaneStatus::kExitedDomain))),
                       L->status);
  }
  // a contact only on approach: a located point where the body already moves
  // away (grazing) is passed, and the flight goes on from there
  const MaskOf<V> contact = crossed && surface_nearest && (normal_velocity(x_end, L->t_s + h_end) < V(0.0));
  // a body on a surface that neither approaches it nor gets clear of it in
  // the step (bounces below the tolerance, no normal speed) stays there
  const MaskOf<V> stays = crossed && surface_nearest && !contact && (h_end == V(0.0));
  L->status = Select(stays, V(double(LaneStatus::kAtRest)), L->status);
  if (AnyOf(contact)) {
    Vec3<V> n_W, p_W, v_W;
    planes.At(L->t_s + h_end, x_end.p_W(), contact, &n_W, &p_W, &v_W);
    RespondToContacts(*scene, sys.body().mass_kg, L->t_s + h_end, n_W, planes.surface, contact, &x_end, &L->status,
                      contacts);
    // the events of a sample are bounded
    L->contacts = Select(contact, L->contacts + V(1.0), L->contacts);
    L->status = Select(contact && L->contacts >= V(end.max_contacts) && L->status == V(double(LaneStatus::kRunning)),
                       V(double(LaneStatus::kMaxContacts)), L->status);
  }

  // commit
  L->x = Select(accept, x_end, L->x);
  const V t_new = Select(ends_on_stop && !crossed, t_stop, L->t_s + h_end);
  L->t_s = Select(accept, t_new, L->t_s);
  L->steps = Select(accept, L->steps + V(1.0), L->steps);
  if (fsal) L->k1 = Select(accept, att.k_new, L->k1);
  if (fsal) L->cell_m = Select(accept, cell_new, L->cell_m);
  // a contact changed the state, a located point is not the step's end: the derivative is stale
  L->k1_valid = Select(crossed, V(0.0), L->k1_valid);
  L->status = Select(accept && hits_time_limit && !crossed && L->status == V(double(LaneStatus::kRunning)),
                     V(double(LaneStatus::kTimeLimit)), L->status);
  L->status = Select(accept && L->steps >= V(end.max_steps) && L->status == V(double(LaneStatus::kRunning)),
                     V(double(LaneStatus::kMaxSteps)), L->status);
}

}  // namespace dtraj
