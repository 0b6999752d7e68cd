// The scalar reference driver: one body integrated alone from release to its
// end condition, with an optional time history. It instantiates the
// lane-generic physics with V = double; the batch engine is checked against it.
#pragma once

#include <vector>

#include "kernel/body_system.hpp"

namespace dtraj {

// Per-body constants from the physical description; validates nothing (the
// readers do), computes the inverse inertia. The per-axis reference lengths
// are all ref_length_m (set ref_lengths_B afterwards for per-axis ones).
BodyParams<double> MakeBodyParams(double mass_kg, const Mat3d& I_B, double ref_area_m2, double ref_length_m,
                                  const Vec3d& p_BcmRef_B, int aero_id, double cd_3dof);

// Inverse of a 3x3 matrix; returns false if it is singular.
bool InvertMatrix(const Mat3d& A, Mat3d* inv);

struct BodyInit {
  BodyState<double> x0;
  double t0_s = 0.0;
  BodyParams<double> params;
};

struct HistoryRow {
  double t_s;
  BodyState<double> x;
  AeroEval<double> aero;
  AeroCoefficients coefficients;  // of `aero`, as applied (NaN without loads)
  double altitude_m;
  double wall_distance_m;  // to the nearest facility surface, NaN beyond kWallQueryRadius_m or without surfaces
};

// Wall distances are looked up within this radius only: far-point queries
// are the slow ones, and beyond it a wall does not matter to a body [m].
inline constexpr double kWallQueryRadius_m = 50.0;

// Which states a history records (always the first and the last). With the
// model's integrator.output_dt_s set, the rows are the states at the output
// times t0 + k output_dt (every step ends on them) and every_n_steps is not
// used; otherwise every n-th accepted step.
struct HistoryOptions {
  bool enabled = false;
  int every_n_steps = 1;
};

struct TrajectoryResult {
  LaneStatus status = LaneStatus::kRunning;
  LaneIntegrator<double> lane;  // final state, time and counters
  double max_cross_range_m = 0.0;  // largest cross-range over the accepted steps [m]
  std::vector<double> stations;    // signed cross-range at the model's downrange stations, NaN where not reached [m]
  std::vector<HistoryRow> history;
  std::vector<ContactEvent> contacts;  // facility-surface contacts, in time order
};

// Collects the contacts of one scalar lane.
class ContactList final : public ContactSink {
 public:
  explicit ContactList(std::vector<ContactEvent>* out) : out_(out) {}
  void Record(int, const ContactEvent& e) override { out_->push_back(e); }

 private:
  std::vector<ContactEvent>* out_;
};

// One step of the lanes in `active` and their ground track (facility-surface
// contacts go to `contacts`, station values to `stations`, lane by lane):
// the step every driver takes (scalar driver, batch sweep, scalar tail), so
// that their outcomes agree bit for bit. System is BodySystem<V> or a
// subclass of it (the batch engine's, kernel/batch_engine.cpp).
template <class V, class System>
DTRAJ_HD void AdvanceTracked(System& sys, const SimulationModel& m, const TrackAxes& axes, Track<V>* track,
                             LaneIntegrator<V>* L, MaskOf<V> active, ContactSink* contacts = nullptr,
                             StationSink* stations = nullptr) {
  AdvanceLanes(sys, m.integrator, m.end, m.dynamics.aero.out_of_table, L, active, contacts);
  UpdateTrack(axes, m.stations, L->x.p_W(), active, track, stations);
}

// Writes the station values of one scalar lane into a row of doubles.
class StationList final : public StationSink {
 public:
  explicit StationList(double* row) : row_(row) {}
  void Record(int, int station, double cross_range_m) override { row_[station] = cross_range_m; }

 private:
  double* row_;
};

using ScalarBodySystem = BodySystem<double>;

// The integration state of a body at release: attitude normalised, the first
// step from the settings, and an immediate end for a body released below the
// ground, outside the box or at the time limit. The scalar driver and the
// batch engine start every body from this.
LaneIntegrator<double> InitLane(const SimulationModel& model, const BodyInit& init);

TrajectoryResult SimulateTrajectory(const SimulationModel& model, const BodyInit& init,
                                    const HistoryOptions& history = {});

}  // namespace dtraj
