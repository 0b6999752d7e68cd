// The run layer: the one place an ensemble run is orchestrated. The CLI,
// and any program that embeds dtraj, call RunScenario: it flies a range of a
// case's samples (global sample ids, so that parts of one ensemble run
// anywhere merge into the same result) in batches, and hands each finished
// batch to a SampleSink in sample order, so that memory is bounded by a
// batch, not by the ensemble. Progress is reported on the calling thread,
// throttled; a cancel flag stops the run between (and inside) batches, and
// the samples that finished are still handed over.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "analysis/sequential.hpp"
#include "io/case_reader.hpp"
#include "io/dispersions.hpp"
#include "kernel/ensemble.hpp"

namespace dtraj {

// Finished samples [begin, end) of a run, in sample order. A sample the run
// was cancelled before finishing has status kRunning (and no contacts).
struct SampleBatch {
  std::size_t begin = 0, end = 0;       // global sample ids
  std::vector<SampleOutcome> outcomes;  // outcomes[k - begin]
  std::vector<SampleContact> contacts;  // global sample ids; by sample, then time
  int station_count = 0;                // envelope stations per sample (SimulationModel::stations)
  std::vector<float> stations;          // stations[(k - begin) * station_count + j] [m]; NaN where not reached
  // [statistics] shadow_3dof: each sample flown again as a 3-DOF point mass
  // from the same release (ShadowModel); empty otherwise
  bool shadow = false;
  std::vector<SampleOutcome> shadow_outcomes;  // shadow_outcomes[k - begin]
  std::vector<SampleContact> shadow_contacts;  // global sample ids; by sample, then time

  std::size_t size() const { return end - begin; }
  const SampleOutcome& outcome(std::size_t k) const { return outcomes[k - begin]; }
  const SampleOutcome* shadow_outcome(std::size_t k) const { return shadow ? &shadow_outcomes[k - begin] : nullptr; }
  const float* StationsOf(std::size_t k) const {
    return stations.data() + (k - begin) * static_cast<std::size_t>(station_count);
  }
};

// Receives the batches of a run, on the calling thread, in sample order.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void Consume(const SampleBatch& batch) = 0;
};

struct RunProgress {
  std::size_t done = 0;   // samples of the range finished
  std::size_t total = 0;  // samples in the range (a precision-driven run: to its next look)
  double elapsed_s = 0;
  // a precision-driven run (run/precision.hpp): its targets at the last look; else null
  const std::vector<TargetStatus>* targets = nullptr;
};

struct RunScenarioOptions {
  int threads = 0;  // engine threads (oneTBB); 0: all cores
  // the samples to fly: global ids [begin, end), clipped to the ensemble
  std::size_t begin = 0, end = std::numeric_limits<std::size_t>::max();
  // samples per batch handed to the sink: what a run holds in flight (a few
  // KB each with their summary rows and events) besides what the sink keeps
  std::size_t batch_samples = 8192;
  // Called on the calling thread at most every progress_interval_s (and once
  // at the end); may be empty.
  std::function<void(const RunProgress&)> progress;
  double progress_interval_s = 0.1;
  std::atomic<bool>* cancel = nullptr;  // set to stop: no new sample starts, those in flight are dropped
  SampleSink* sink = nullptr;           // may be null (a dry count)
};

struct RunReport {
  std::size_t begin = 0, end = 0;  // the range flown (after clipping)
  std::size_t finished = 0;        // samples flown to their end
  bool cancelled = false;
  double seconds = 0;              // wall time of the flight
};

// Flies the samples [opt.begin, opt.end) of `c` (CaseSampleSource order).
// Outcomes are those of the full ensemble run, bit for bit, whatever the
// range, batch size or thread count. Throws std::invalid_argument for an
// empty batch size or a begin past the ensemble.
// With [statistics] shadow_3dof, every batch also carries the samples'
// shadow: each flown again from the same BodyInit with the model at
// Dof::k3 (ShadowModel), so a point mass with the translational state,
// mass and 3-DOF drag of the 6-DOF sample (attitude and rates are frozen
// there and do not act).
RunReport RunScenario(const Case& c, const CaseSampleSource& source, const RunScenarioOptions& opt);

// The model a sample's shadow is flown with: the case's at Dof::k3, no
// envelope stations.
SimulationModel ShadowModel(const SimulationModel& model);

// A sink that keeps every batch as one EnsembleResult over the run's range
// (outcomes index k - begin): what the CLI's writers and the statistics read.
class ResultCollector final : public SampleSink {
 public:
  void Consume(const SampleBatch& batch) override;
  const EnsembleResult& result() const { return result_; }
  // the shadow run's outcomes and contacts (none without the shadow)
  const EnsembleResult& shadow() const { return shadow_; }
  std::size_t begin() const { return begin_; }

 private:
  EnsembleResult result_, shadow_;
  std::size_t begin_ = 0;
  bool started_ = false;
};

}  // namespace dtraj
