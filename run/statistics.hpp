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

// The statistics' input gathered batch by batch while a run streams (a
// SampleSink): per finished sample its record (release, debris class, end
// state) and envelope stations, and its contacts; Compute() gives the
// statistics of the samples seen (numbered from the run's first sample, so a
// range [begin, end) is an ensemble of end - begin). Holds ~100 bytes per sample, 4 per station,
// 8 per drawn parameter (the drivers of each event) and ~64 per contact, nothing else of the run.
class StatisticsCollector final : public SampleSink {
 public:
  // `source` must outlive the collector; `samples`: the samples the
  // run was to fly (finished ones may be fewer: an interrupted run)
  StatisticsCollector(const Case& c, const CaseSampleSource& source, std::uint64_t samples);
  void Consume(const SampleBatch& batch) override;
  EnsembleStatistics Compute(const std::vector<std::vector<double>>& references);

 private:
  DriverInput Drivers();  // a copy of the parameters (8 bytes per parameter per record)

  const CaseSampleSource& source_;
  StatisticsInput in_;
  std::vector<float> stations_;  // station_count per record, in record order
  bool drivers_ = false;  // a Monte Carlo run: the drivers of its events
  std::vector<std::string> parameter_names_;
  std::vector<double> parameters_;  // parameter_names_.size() per record, in record order
  std::vector<double> draw_;        // one sample's, reused
  int station_count_ = 0;
  std::size_t begin_ = 0;  // the run's first sample: records are numbered from it
  bool started_ = false;
};

// The statistics of a finished (or interrupted) run whose results `r` hold
// samples begin, begin + 1, ... (r.outcomes[k - begin]; unflown samples,
// status kRunning, are left out).
EnsembleStatistics RunStatistics(const Case& c, const CaseSampleSource& source, const EnsembleResult& r,
                                 const std::vector<std::vector<double>>& references, std::size_t begin = 0);

}  // namespace dtraj
