#include "run/statistics.hpp"

#include <algorithm>
#include <cmath>

namespace dtraj {
namespace {

std::vector<double> FlyReference(const SimulationModel& m3, const BodyInit& init, double* downrange_m) {
  const TrajectoryResult t = SimulateTrajectory(m3, init);
  *downrange_m = Dot(t.lane.x.p_W() - init.x0.p_W(), m3.Axes().d_W);
  return t.stations;
}

}  // namespace

std::vector<std::vector<double>> PrepareEnvelopes(Case* c) {
  if (!c->statistics.enabled || !c->statistics.envelope || c->releases.empty()) return {};
  SimulationModel m3 = c->model;
  m3.dynamics.dof = Dof::k3;
  m3.stations = {};
  double step = c->statistics.envelope_step_m;
  const int count = c->statistics.envelope_stations;
  if (!(step > 0)) {
    double longest = 0, d = 0;
    for (const ReleaseSpec& r : c->releases) {
      FlyReference(m3, r.init, &d);
      longest = std::max(longest, d);
    }
    step = NiceCeil(std::max(2.0 * longest, 1.0) / count);
  }
  m3.stations = {step, count};
  c->model.stations = m3.stations;
  std::vector<std::vector<double>> refs;
  double d = 0;
  for (const ReleaseSpec& r : c->releases) refs.push_back(FlyReference(m3, r.init, &d));
  return refs;
}

EnsembleStatistics RunStatistics(const Case& c, const CaseSampleSource& source, const EnsembleResult& r,
                                 const std::vector<std::vector<double>>& references, std::size_t begin) {
  StatisticsInput in;
  for (const ReleaseSpec& x : c.releases) in.release_names.push_back(x.id);
  for (const DebrisSpec& x : c.debris) in.debris_names.push_back(x.name);
  for (const SurfaceSpec& x : c.surface_specs) in.surface_names.push_back(x.name);
  in.samples = r.outcomes.size();
  for (std::size_t i = 0; i < r.outcomes.size(); ++i) {
    const SampleOutcome& o = r.outcomes[i];
    if (o.status == LaneStatus::kRunning) continue;
    const std::size_t k = begin + i;
    SampleRecord s;
    s.sample = static_cast<std::int64_t>(k);
    BodyInit init;  // Draw always makes the body; only its indices are kept
    source.Draw(k, &init, nullptr, &s.release, &s.debris);
    s.status = o.status;
    s.p_end_W = o.x.p_W();
    s.out_of_table = o.out_of_table_steps > 0;
    s.stations = r.station_count > 0 ? r.StationsOf(i) : nullptr;
    in.records.push_back(s);
  }
  for (const SampleContact& x : r.contacts)
    in.contacts.push_back({x.sample, x.event.surface, x.event.kind, x.event.p_W, x.event.n_W});
  for (const ZoneSpec& z : c.statistics.zones) in.zones.push_back({z.name, z.surface, z.min_W, z.max_W});
  in.up_W = c.model.env.up_W();
  const TrackAxes axes = c.model.Axes();
  in.downrange_W = axes.d_W;
  in.cross_W = axes.c_W;
  in.station_step_m = c.model.stations.step_m;
  in.station_count = r.station_count;
  in.reference_stations = references;
  in.bin_m = c.statistics.bin_m;
  return ComputeStatistics(in);
}

}  // namespace dtraj
