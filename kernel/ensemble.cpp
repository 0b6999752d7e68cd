#include "kernel/ensemble.hpp"

#include <cmath>
#include <limits>

namespace dtraj {

SampleOutcome OutcomeOf(const LaneIntegrator<double>& L, double max_cross_range_m) {
  SampleOutcome o;
  o.status = static_cast<LaneStatus>(static_cast<int>(L.status));
  o.t_s = L.t_s;
  o.x = L.x;
  o.steps = L.steps;
  o.rejected = L.rejected;
  o.evals = L.evals;
  o.out_of_table_steps = L.out_of_table_steps;
  o.rate_clamp_steps = L.rate_clamp_steps;
  o.atmosphere_clamp_steps = L.atmosphere_clamp_steps;
  o.min_step_steps = L.min_step_steps;
  o.max_cross_range_m = max_cross_range_m;
  return o;
}

void StartStations(const SimulationModel& model, EnsembleResult* r) {
  r->station_count = model.stations.enabled() ? model.stations.count : 0;
  r->stations.assign(r->outcomes.size() * static_cast<std::size_t>(r->station_count),
                     std::numeric_limits<float>::quiet_NaN());
}

EnsembleResult RunEnsembleScalar(const SimulationModel& model, const SampleSource& source,
                                 const EnsembleOptions& opt) {
  EnsembleResult r;
  const std::size_t n = source.size();
  r.outcomes.resize(n);
  StartStations(model, &r);
  for (std::size_t k = 0; k < n; ++k) {
    if (opt.cancel && opt.cancel->load()) {
      r.cancelled = true;
      break;
    }
    const TrajectoryResult t = SimulateTrajectory(model, source.Make(k));
    r.outcomes[k] = OutcomeOf(t.lane, t.max_cross_range_m);
    for (std::size_t j = 0; j < t.stations.size(); ++j)
      r.stations[k * t.stations.size() + j] = static_cast<float>(t.stations[j]);
    for (const ContactEvent& e : t.contacts) r.contacts.push_back({static_cast<std::int64_t>(k), e});
    ++r.finished;
    if (opt.progress) opt.progress(r.finished, n);
  }
  return r;
}

}  // namespace dtraj

