#include "kernel/trajectory.hpp"

#include <cmath>
#include <limits>

namespace dtraj {

bool InvertMatrix(const Mat3d& A, Mat3d* inv) {
  const double* m = A.m;
  const double c00 = m[4] * m[8] - m[5] * m[7], c01 = m[5] * m[6] - m[3] * m[8], c02 = m[3] * m[7] - m[4] * m[6];
  const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
  if (!(std::fabs(det) > 0.0) || !std::isfinite(det)) return false;
  const double d = 1.0 / det;
  *inv = {{c00 * d, (m[2] * m[7] - m[1] * m[8]) * d, (m[1] * m[5] - m[2] * m[4]) * d,
           c01 * d, (m[0] * m[8] - m[2] * m[6]) * d, (m[2] * m[3] - m[0] * m[5]) * d,
           c02 * d, (m[1] * m[6] - m[0] * m[7]) * d, (m[0] * m[4] - m[1] * m[3]) * d}};
  return true;
}

BodyParams<double> MakeBodyParams(double mass_kg, const Mat3d& I_B, double ref_area_m2, double ref_length_m,
                                  const Vec3d& p_BcmRef_B, int aero_id, double cd_3dof) {
  BodyParams<double> b;
  b.mass_kg = mass_kg;
  b.I_B = I_B;
  if (!InvertMatrix(I_B, &b.I_inv_B)) b.I_inv_B = {{0, 0, 0, 0, 0, 0, 0, 0, 0}};
  b.ref_area_m2 = ref_area_m2;
  b.ref_length_m = ref_length_m;
  b.ref_lengths_B = {ref_length_m, ref_length_m, ref_length_m};
  b.p_BcmRef_B = p_BcmRef_B;
  b.aero_id = aero_id;
  b.cd_3dof = cd_3dof;
  b.F_extra_B = {0, 0, 0};
  b.M_extra_B = {0, 0, 0};
  return b;
}

Vec3d SimulationModel::CrossRangeAxis() const {
  const Vec3d up = env.up_W();
  Vec3d c = Cross(up, downrange_W);
  if (Norm(c) < 1e-12) c = Cross(up, Vec3d{0, 1, 0});  // downrange given vertical: any horizontal axis
  return (1.0 / Norm(c)) * c;
}

TrackAxes SimulationModel::Axes() const {
  const Vec3d c_W = CrossRangeAxis();
  return {Cross(c_W, env.up_W()), c_W};
}

LaneIntegrator<double> InitLane(const SimulationModel& model, const BodyInit& init) {
  LaneIntegrator<double> L{};
  L.x = init.x0;
  NormalizeAttitude(&L.x);
  L.t_s = init.t0_s;
  L.t0_s = init.t0_s;
  L.h_s = model.integrator.dt_s;
  L.status = double(LaneStatus::kRunning);
  L.k1_valid = 0.0;
  L.cell_m = std::numeric_limits<double>::infinity();
  // a body released below the ground, or outside the box, ends at once; one
  // released on the surface may fly off it, and "on" is within the event
  // tolerance (a geodetic altitude of 0 comes back as -6e-13 m at some
  // latitudes, the round-off of the geodetic -> W -> geodetic round trip)
  MaskOf<double> ground = false;
  if (EndSurfaceDistance(model.env, model.env.up_W(), model.end, L.x, &ground) < -model.end.event_tolerance_m) {
    L.status = double(ground ? LaneStatus::kGround : LaneStatus::kExitedDomain);
  }
  if (!(L.t_s < model.end.t_max_s)) L.status = double(LaneStatus::kTimeLimit);
  return L;
}

TrajectoryResult SimulateTrajectory(const SimulationModel& model, const BodyInit& init,
                                    const HistoryOptions& history) {
  FieldHint hint;
  ScalarBodySystem sys(model, init.params, &hint);
  TrajectoryResult r;
  LaneIntegrator<double>& L = r.lane;
  L = InitLane(model, init);

  auto record = [&]() {
    HistoryRow row;
    row.t_s = L.t_s;
    row.x = L.x;
    sys.Evaluate(L.t_s, L.x, &row.aero);
    row.coefficients = model.dynamics.dof == Dof::k3
                           ? PointMassCoefficientsOf(row.aero, init.params)
                           : CoefficientsOf(row.aero, init.params, model.dynamics.aero.axis_lengths);
    row.altitude_m = Altitude(model.env, L.x.p_W());
    row.wall_distance_m = std::numeric_limits<double>::quiet_NaN();
    SurfaceHit wall;
    if (model.env.surfaces && model.env.surfaces->Nearest(L.x.p_W(), L.t_s, kWallQueryRadius_m, &wall))
      row.wall_distance_m = wall.distance_m;
    r.history.push_back(row);
  };
  const int every = history.every_n_steps > 0 ? history.every_n_steps : 1;
  if (history.enabled) record();
  double last_recorded_step = 0;
  const TrackAxes axes = model.Axes();
  Track<double> track = StartTrack(L.x.p_W());
  ContactList contacts(&r.contacts);
  r.stations.assign(static_cast<std::size_t>(model.stations.enabled() ? model.stations.count : 0),
                    std::numeric_limits<double>::quiet_NaN());
  StationList stations(r.stations.data());
  const double output_dt = model.integrator.output_dt_s;
  while (L.status == double(LaneStatus::kRunning)) {
    // the stepper ends a step on this output time exactly, computed the same way
    const double t_out = output_dt > 0.0 ? NextGridTime(L.t_s, L.t0_s, output_dt) : 0.0;
    AdvanceTracked(sys, model, axes, &track, &L, true, &contacts, &stations);
    const bool due = output_dt > 0.0 ? L.t_s == t_out : static_cast<long long>(L.steps) % every == 0;
    if (history.enabled && L.steps != last_recorded_step && (due || L.status != double(LaneStatus::kRunning))) {
      record();
      last_recorded_step = L.steps;
    }
  }
  r.status = static_cast<LaneStatus>(static_cast<int>(L.status));
  r.max_cross_range_m = track.max_cross_range_m;
  return r;
}

}  // namespace dtraj
