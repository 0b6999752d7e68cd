// Lane groups in tests: bodies loaded one per lane of a lane type V and
// flown to their ends with the lane stepper, for the batch-vs-scalar tests.
#pragma once

#include <doctest/doctest.h>

#include <vector>

#include "kernel/trajectory.hpp"

namespace dtraj::test {

// Loads one body per lane into a group of lanes of type V (through the field visitors).
template <class V>
inline void FillGroup(const SimulationModel& m, const std::vector<BodyInit>& bodies, LaneIntegrator<V>* L, BodyParams<V>* P) {
  constexpr int W = LaneTraits<V>::kWidth;
  REQUIRE(bodies.size() == static_cast<std::size_t>(W));
  double lanes_L[64][W], lanes_P[64][W];
  for (int j = 0; j < W; ++j) {
    LaneIntegrator<double> l = InitLane(m, bodies[static_cast<std::size_t>(j)]);
    BodyParams<double> p = bodies[static_cast<std::size_t>(j)].params;
    int k = 0;
    ForEachLaneValue(l, [&](double& x) { lanes_L[k++][j] = x; });
    k = 0;
    ForEachLaneValue(p, [&](double& x) { lanes_P[k++][j] = x; });
  }
  int k = 0;
  ForEachLaneValue(*L, [&](V& v) { v = LoadLanes<V>(lanes_L[k++]); });
  k = 0;
  ForEachLaneValue(*P, [&](V& v) { v = LoadLanes<V>(lanes_P[k++]); });
}

// Flies a group of lanes of type V, one body per lane, to the end of every
// lane, and returns each lane's final integration state.
template <class V>
inline std::vector<LaneIntegrator<double>> FlyGroup(const SimulationModel& m, const std::vector<BodyInit>& bodies) {
  constexpr int W = LaneTraits<V>::kWidth;
  LaneIntegrator<V> L{};
  BodyParams<V> P{};
  FillGroup(m, bodies, &L, &P);
  FieldHint hints[W];
  BodySystem<V> sys(m, P, hints);
  for (int s = 0; s < 100000 && AnyOf(L.status == V(0.0)); ++s)
    AdvanceLanes(sys, m.integrator, m.end, m.dynamics.aero.out_of_table, &L, L.status == V(0.0));
  double lanes_L[64][W];
  int k = 0;
  ForEachLaneValue(L, [&](V& v) { StoreLanes(v, lanes_L[k++]); });
  std::vector<LaneIntegrator<double>> out(static_cast<std::size_t>(W));
  for (int j = 0; j < W; ++j) {
    k = 0;
    ForEachLaneValue(out[static_cast<std::size_t>(j)], [&](double& x) { x = lanes_L[k++][j]; });
  }
  return out;
}

}  // namespace dtraj::test
