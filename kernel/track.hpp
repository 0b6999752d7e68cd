// The ground track of a body relative to its release point p0: the largest
// cross-range over the flight and, for cross-range envelopes, the signed
// cross-range where the downrange distance first reaches each of a row of
// stations d_j = (j + 1) step. Both are measured along the horizontal axes of
// SimulationModel::downrange_W (downrange d, cross-range c = up x d).
//
// Station values are interpolated linearly between the ends of the step that
// crosses the station: the error is second order in the step's length, far
// below the spread an envelope shows.
#pragma once

#include "kernel/lanes.hpp"
#include "kernel/quat.hpp"

namespace dtraj {

// Downrange stations of the envelope: none by default.
struct TrackStations {
  double step_m = 0.0;  // station spacing [m]
  int count = 0;        // stations d_j = (j + 1) step_m, j < count

  bool enabled() const { return count > 0 && step_m > 0.0; }
};

// Horizontal unit axes of downrange and cross-range in W.
struct TrackAxes {
  Vec3d d_W;  // downrange
  Vec3d c_W;  // cross-range, up x downrange
};

template <class V>
struct Track {
  Vec3<V> p0_W;           // release point
  V max_cross_range_m;    // largest |cross-range| at the ends of the accepted steps [m]
  V last_downrange_m;     // downrange and signed cross-range at the last step's end [m]
  V last_cross_m;
  V next_station;         // index of the next station to reach (an exact small integer)
};

template <class V>
DTRAJ_HD Track<V> StartTrack(const Vec3<V>& p0_W) {
  return {p0_W, V(0.0), V(0.0), V(0.0), V(0.0)};
}

// Visits every lane value of Track in a fixed order (see the LaneIntegrator
// visitor in kernel/stepper.hpp).
template <class V, class F>
DTRAJ_HD void ForEachLaneValue(Track<V>& t, F&& f) {
  f(t.p0_W.x);
  f(t.p0_W.y);
  f(t.p0_W.z);
  f(t.max_cross_range_m);
  f(t.last_downrange_m);
  f(t.last_cross_m);
  f(t.next_station);
}

// Receives the station values of the lanes (one call per lane and station,
// in station order).
class StationSink {
 public:
  virtual ~StationSink() = default;
  virtual void Record(int lane, int station, double cross_range_m) = 0;
};

// Takes the track of the lanes in `active` to their new positions p_W.
// Stations are checked for all lanes at once; only a lane that passed one
// goes through the (scalar) interpolation, a few times per flight.
template <class V>
DTRAJ_HD void UpdateTrack(const TrackAxes& ax, const TrackStations& st, const Vec3<V>& p_W, MaskOf<V> active,
                          Track<V>* t, StationSink* sink) {
  const Vec3<V> r_W = p_W - t->p0_W;
  const V c = Dot(r_W, Splat<V>(ax.c_W));
  t->max_cross_range_m = Max(t->max_cross_range_m, Abs(c));
  if (!st.enabled() || sink == nullptr) return;
  const V d = Dot(r_W, Splat<V>(ax.d_W));
  const V next_d = (t->next_station + V(1.0)) * V(st.step_m);
  const MaskOf<V> passed = active && (d >= next_d) && (t->next_station < V(double(st.count)));
  if (AnyOf(passed)) {
    constexpr int kW = LaneTraits<V>::kWidth;
    alignas(64) double d1[kW], c1[kW], d0[kW], c0[kW], j[kW], on[kW];
    StoreLanes(d, d1), StoreLanes(c, c1), StoreLanes(t->last_downrange_m, d0), StoreLanes(t->last_cross_m, c0);
    StoreLanes(t->next_station, j), StoreLanes(Select(passed, V(1.0), V(0.0)), on);
    for (int lane = 0; lane < kW; ++lane) {
      if (on[lane] == 0.0) continue;
      int k = static_cast<int>(j[lane]);
      for (; k < st.count && d1[lane] >= (k + 1) * st.step_m; ++k) {
        // d0 < station <= d1 here, so the division is safe
        const double f = ((k + 1) * st.step_m - d0[lane]) / (d1[lane] - d0[lane]);
        sink->Record(lane, k, c0[lane] + f * (c1[lane] - c0[lane]));
      }
      j[lane] = k;
    }
    t->next_station = LoadLanes<V>(j);
  }
  t->last_downrange_m = Select(active, d, t->last_downrange_m);
  t->last_cross_m = Select(active, c, t->last_cross_m);
}

}  // namespace dtraj
