// Ensembles: many independent samples flown through one immutable model.
// The engine asks a SampleSource for sample k's body and initial state
// (deterministic in k, so any sample can be replayed alone) and returns one
// outcome per sample, whatever the thread count, tile size or lane width.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

#include "kernel/trajectory.hpp"

namespace dtraj {

// Produces the samples of an ensemble. Make() is const and thread-safe: it is
// called from worker threads in any order.
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  virtual std::size_t size() const = 0;
  virtual BodyInit Make(std::size_t k) const = 0;
};

// A fixed list of bodies (e.g. the releases of a case).
class ListSampleSource : public SampleSource {
 public:
  explicit ListSampleSource(std::vector<BodyInit> bodies) : bodies_(std::move(bodies)) {}
  std::size_t size() const override { return bodies_.size(); }
  BodyInit Make(std::size_t k) const override { return bodies_[k]; }

 private:
  std::vector<BodyInit> bodies_;
};

// The end of one sample's flight.
struct SampleOutcome {
  LaneStatus status = LaneStatus::kRunning;  // kRunning: not flown (the run was cancelled first)
  double t_s = 0.0;                 // end time [s]
  BodyState<double> x{};            // end state
  double steps = 0, rejected = 0, evals = 0;
  double out_of_table_steps = 0, rate_clamp_steps = 0, atmosphere_clamp_steps = 0, min_step_steps = 0;
  double max_cross_range_m = 0.0;   // largest |(p - p0) . c| over the flight, c = SimulationModel::CrossRangeAxis() [m]
};

struct EnsembleOptions {
  int threads = 0;                 // 0: all cores
  int tile_lanes = 256;            // bodies in flight per worker (rounded up to the lane width)
  int steps_per_sweep = 8;         // steps a lane group takes between refills
  int scalar_tail = -1;            // finish on the scalar path once this few bodies are left (-1: lane width / 2)
  std::atomic<bool>* cancel = nullptr;  // set to stop: no new sample starts, those in flight are dropped
  // called now and then from worker threads with the number of finished samples
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// A facility-surface contact of one sample.
struct SampleContact {
  std::int64_t sample = 0;
  ContactEvent event;
};

struct EnsembleResult {
  std::vector<SampleOutcome> outcomes;  // index = sample
  std::vector<SampleContact> contacts;  // every contact of the finished samples, by sample, then time
  std::size_t finished = 0;             // samples flown to their end
  bool cancelled = false;
  // signed cross-range of sample k at downrange station j (SimulationModel::
  // stations) in stations[k * station_count + j]; NaN where not reached [m]
  int station_count = 0;
  std::vector<float> stations;

  // the station row of sample k (station_count values)
  const float* StationsOf(std::size_t k) const { return stations.data() + k * static_cast<std::size_t>(station_count); }
};

// Sizes r->stations for the model's stations and the outcomes' count, all NaN.
void StartStations(const SimulationModel& model, EnsembleResult* r);

// Outcome of a finished lane (scalar driver result or batch lane).
SampleOutcome OutcomeOf(const LaneIntegrator<double>& L, double max_cross_range_m);

// Flies every sample of `source` with the SIMD batch engine over all cores.
// Each worker keeps a tile of lanes busy: finished lanes are retired and
// refilled from the pending samples; once none are pending, live lanes are
// compacted and the last few finish on the scalar path. Every operation is
// lane-independent and rounds like the scalar path, so each outcome equals
// the scalar driver's bit for bit, whatever the threads, tile size or width.
EnsembleResult RunEnsemble(const SimulationModel& model, const SampleSource& source, const EnsembleOptions& opt = {});

// Flies every sample of `source` with the scalar reference path, in series.
EnsembleResult RunEnsembleScalar(const SimulationModel& model, const SampleSource& source,
                                 const EnsembleOptions& opt = {});

}  // namespace dtraj
