// The statistics of a run as a library function (analysis/statistics.hpp
// holds the maths): the nominal 3-DOF reference trajectories that envelopes
// are measured about, and the statistics' input from a run's results.
#pragma once

#include <vector>

#include "analysis/statistics.hpp"
#include "io/case_reader.hpp"
#include "io/dispersions.hpp"
#include "kernel/ensemble.hpp"
#include "run/run_scenario.hpp"

namespace dtraj {

// With [statistics] envelopes on: flies each release's nominal body as a
// 3-DOF point mass (no dispersions), sets c->model.stations (the spacing
// given, or twice the longest reference's downrange over the stations,
// rounded up to a 1-2-5 number) and returns the references' signed
// cross-range at those stations, one row per release. Otherwise leaves the
// model as it is and returns nothing.
std::vector<std::vector<double>> PrepareEnvelopes(Case* c);

// The inputs whose part in each event the statistics give (drivers.csv) and
// the collector holds a double of per sample: a Monte Carlo run's drawn
// parameters (CaseSampleSource::ParameterNames), then "release" and "debris"
// as categories where the case has several releases or debris classes.
// None without [monte_carlo].
struct DriverColumns {
  std::vector<std::string> names;
  bool release = false, debris = false;
};
DriverColumns DriverColumnsOf(const Case& c, const CaseSampleSource& source);

// The statistics' input gathered batch by batch while a run streams (a
// SampleSink): per finished sample its record (release, debris class, end
// state) and envelope stations, and its contacts; Compute() gives the
// statistics of the samples seen (numbered from the run's first sample, so a
// range [begin, end) is an ensemble of end - begin). Holds ~100 bytes per sample, 4 per station,
// 8 per drawn parameter (and per release and debris class where they vary: the drivers of
// each event) and ~64 per contact, nothing else of the run.
class StatisticsCollector final : public SampleSink {
 public:
  // `source` must outlive the collector; `samples`: the samples the
  // run was to fly (finished ones may be fewer: an interrupted run)
  StatisticsCollector(const Case& c, const CaseSampleSource& source, std::uint64_t samples);
  void Consume(const SampleBatch& batch) override;
  EnsembleStatistics Compute(const std::vector<std::vector<double>>& references);
  // which events each sample seen had (analysis' SampleEvents of the records)
  EventMatrix Events() const { return SampleEvents(in_); }
  // a precision-driven run stopped at a look: its ensemble is the `samples` flown
  void SetSamples(std::uint64_t samples) { in_.samples = samples; }

 private:
  void ConsumeShadow(const SampleBatch& batch);

  const CaseSampleSource& source_;
  StatisticsInput in_;
  // the 3-DOF shadow (batches with one): a record for each of in_'s, in the
  // same order (status kRunning where the shadow did not finish), no stations
  bool shadow_ = false;
  StatisticsInput shadow_in_;
  std::vector<float> stations_;  // station_count per record, in record order
  // the drivers of each event (a Monte Carlo run): per record its drawn
  // parameters, then its release and debris class where the case has several
  bool drivers_ = false, release_column_ = false, debris_column_ = false;
  std::vector<std::string> driver_names_;
  std::vector<std::vector<std::string>> driver_categories_;
  std::vector<double> parameters_;  // driver_names_.size() per record, in record order
  std::vector<double> draw_;        // one sample's, reused
  int station_count_ = 0;
  std::size_t begin_ = 0;  // the run's first sample: records are numbered from it
  bool started_ = false;
};

// The statistics of a finished (or interrupted) run whose results `r` hold
// samples begin, begin + 1, ... (r.outcomes[k - begin]; unflown samples,
// status kRunning, are left out); `shadow`, when not null, the 3-DOF
// shadow's results of the same samples (ResultCollector::shadow).
EnsembleStatistics RunStatistics(const Case& c, const CaseSampleSource& source, const EnsembleResult& r,
                                 const std::vector<std::vector<double>>& references, std::size_t begin = 0,
                                 const EnsembleResult* shadow = nullptr);

}  // namespace dtraj
