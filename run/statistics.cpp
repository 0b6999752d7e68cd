#include "run/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dtraj {
namespace {

std::vector<double> FlyReference(const SimulationModel& m3, const BodyInit& init, double* downrange_m) {
  const TrajectoryResult t = SimulateTrajectory(m3, init);
  *downrange_m = Dot(t.lane.x.p_W() - init.x0.p_W(), m3.Axes().d_W);
  return t.stations;
}

// A contact as the statistics take it, its sample numbered within the run's range.
ImpactRecord Impact(const SampleContact& x, std::size_t begin) {
  return {x.sample - static_cast<std::int64_t>(begin), x.event.surface, x.event.kind, x.event.p_W,
          x.event.n_W, x.event.kinetic_energy_J, x.event.p_S};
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

DriverColumns DriverColumnsOf(const Case& c, const CaseSampleSource& source) {
  DriverColumns d;
  if (!source.monte_carlo()) return d;
  d.names = source.ParameterNames();
  d.release = c.releases.size() > 1;
  d.debris = c.dispersions.debris_classes.size() > 1;
  for (const ReleaseSpec& r : c.releases) d.debris = d.debris || r.debris_index != c.releases.front().debris_index;
  if (d.release) d.names.push_back("release");
  if (d.debris) d.names.push_back("debris");
  return d;
}

StatisticsCollector::StatisticsCollector(const Case& c, const CaseSampleSource& source, std::uint64_t samples)
    : source_(source) {
  for (const ReleaseSpec& x : c.releases) in_.release_names.push_back(x.id);
  for (const DebrisSpec& x : c.debris) in_.debris_names.push_back(x.name);
  for (const SurfaceSpec& x : c.surface_specs) in_.surface_names.push_back(x.name);
  if (c.facility)
    for (std::size_t i = 0; i < c.surface_specs.size(); ++i)
      in_.surface_moves.push_back(c.facility->SurfaceMoves(static_cast<int>(i)));
  in_.samples = samples;
  for (const ZoneSpec& z : c.statistics.zones) in_.zones.push_back({z.name, z.surface, z.min_W, z.max_W});
  in_.up_W = c.model.env.up_W();
  const TrackAxes axes = c.model.Axes();
  in_.downrange_W = axes.d_W;
  in_.cross_W = axes.c_W;
  in_.station_step_m = c.model.stations.step_m;
  in_.bin_m = c.statistics.bin_m;
  in_.release_time_bin_s = c.statistics.release_time_bin_s;
  in_.energy_threshold_J = c.statistics.energy_threshold_J;
  in_.weighted = source.weighted();
  drivers_ = source.monte_carlo();
  if (drivers_) {
    const DriverColumns d = DriverColumnsOf(c, source);
    driver_names_ = d.names;
    driver_categories_.assign(driver_names_.size() - d.release - d.debris, {});
    release_column_ = d.release;
    debris_column_ = d.debris;
    if (release_column_) driver_categories_.push_back(in_.release_names);
    if (debris_column_) driver_categories_.push_back(in_.debris_names);
  }
}

void StatisticsCollector::Consume(const SampleBatch& batch) {
  if (!started_) {
    begin_ = batch.begin;
    started_ = true;
  }
  station_count_ = batch.station_count;
  for (std::size_t k = batch.begin; k < batch.end; ++k) {
    const SampleOutcome& o = batch.outcome(k);
    if (o.status == LaneStatus::kRunning) continue;  // not flown
    SampleRecord s;
    s.sample = static_cast<std::int64_t>(k - begin_);  // numbered within the run's range (0 .. samples - 1)
    BodyInit init;  // Draw always makes the body; only its indices are kept
    source_.Draw(k, &init, drivers_ ? &draw_ : nullptr, &s.release, &s.debris, &s.weight);
    if (drivers_) {
      parameters_.insert(parameters_.end(), draw_.begin(), draw_.end());
      if (release_column_) parameters_.push_back(s.release);
      if (debris_column_) parameters_.push_back(s.debris);
    }
    s.t_release_s = init.t0_s;
    s.status = o.status;
    s.p_end_W = o.x.p_W();
    s.out_of_table = o.out_of_table_steps > 0;
    in_.records.push_back(s);
    if (station_count_ > 0) {
      const float* row = batch.StationsOf(k);
      stations_.insert(stations_.end(), row, row + station_count_);
    }
  }
  for (const SampleContact& x : batch.contacts) in_.contacts.push_back(Impact(x, begin_));
  if (batch.shadow) ConsumeShadow(batch);
}

void StatisticsCollector::ConsumeShadow(const SampleBatch& batch) {
  if (!shadow_) {
    shadow_ = true;
    shadow_in_ = in_;  // names, zones, axes and thresholds; the records follow
    shadow_in_.records.clear();
    shadow_in_.contacts.clear();
  }
  // a record for each 6-DOF record of the batch, in the same order
  for (std::size_t k = batch.begin; k < batch.end; ++k) {
    if (batch.outcome(k).status == LaneStatus::kRunning) continue;
    const SampleOutcome& o = *batch.shadow_outcome(k);
    SampleRecord s = in_.records[shadow_in_.records.size()];
    s.status = o.status;
    s.p_end_W = o.x.p_W();
    s.out_of_table = o.out_of_table_steps > 0;
    s.stations = nullptr;
    shadow_in_.records.push_back(s);
  }
  for (const SampleContact& x : batch.shadow_contacts) shadow_in_.contacts.push_back(Impact(x, begin_));
  if (shadow_in_.records.size() != in_.records.size())
    throw std::logic_error("StatisticsCollector: batches with and without a 3-DOF shadow");
}

EnsembleStatistics StatisticsCollector::Compute(const std::vector<std::vector<double>>& references) {
  in_.station_count = station_count_;
  in_.reference_stations = references;
  for (std::size_t i = 0; i < in_.records.size(); ++i) {
    in_.records[i].stations =
        station_count_ > 0 ? stations_.data() + i * static_cast<std::size_t>(station_count_) : nullptr;
  }
  EnsembleStatistics st = ComputeStatistics(in_);
  const bool shadow = shadow_, drivers = drivers_;
  const EventMatrix events = shadow || drivers ? SampleEvents(in_) : EventMatrix{};
  if (shadow) {
    if (shadow_in_.records.size() != in_.records.size())
      throw std::logic_error("StatisticsCollector: batches with and without a 3-DOF shadow");
    std::vector<std::int64_t> sample;
    std::vector<char> paired;
    for (std::size_t i = 0; i < in_.records.size(); ++i) {
      sample.push_back(in_.records[i].sample + static_cast<std::int64_t>(begin_));  // the summary's sample number
      paired.push_back(shadow_in_.records[i].status != LaneStatus::kRunning);
    }
    st.shadow = CompareShadow(events, SampleEvents(shadow_in_), sample, paired);
  }
  if (drivers) {
    DriverInput d{driver_names_, driver_categories_, std::move(parameters_)};  // lent, not copied
    st.drivers = ComputeDrivers(d, events);
    parameters_ = std::move(d.values);
  }
  return st;
}

EnsembleStatistics RunStatistics(const Case& c, const CaseSampleSource& source, const EnsembleResult& r,
                                 const std::vector<std::vector<double>>& references, std::size_t begin,
                                 const EnsembleResult* shadow) {
  SampleBatch batch;
  batch.begin = begin;
  batch.end = begin + r.outcomes.size();
  batch.outcomes = r.outcomes;
  batch.contacts = r.contacts;
  batch.station_count = r.station_count;
  batch.stations = r.stations;
  if (shadow && shadow->outcomes.size() == r.outcomes.size()) {
    batch.shadow = true;
    batch.shadow_outcomes = shadow->outcomes;
    batch.shadow_contacts = shadow->contacts;
  }
  StatisticsCollector collector(c, source, r.outcomes.size());
  collector.Consume(batch);
  return collector.Compute(references);
}

}  // namespace dtraj
