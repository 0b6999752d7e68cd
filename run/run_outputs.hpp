// The tables and files of a run's result set that are built from a whole
// range of results: the events table, and the ParaView files of the scene,
// the impacts and the replayed trajectories. (The summary and statistics
// have their own builders: io/ensemble_writers.hpp, run/statistics.hpp.)
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/case_reader.hpp"
#include "io/dispersions.hpp"
#include "io/ensemble_writers.hpp"
#include "io/event_writers.hpp"
#include "io/vtk_writers.hpp"
#include "kernel/ensemble.hpp"
#include "run/run_scenario.hpp"
#include "run/statistics.hpp"

namespace dtraj {

// The contacts of a run with facility surfaces, as the events table.
EventTable MakeEventTable(const Case& c, const CaseSampleSource& source, std::vector<SampleContact> contacts);

// The points of impacts.vtp of a batch: its contacts and its ground ends,
// appended to `points`.
void AddImpactPoints(const Case& c, const SampleBatch& batch, std::vector<ImpactPoint>* points);

// scene.vtp, impacts.vtp (`points`), trajectories.vtp and the bodies.pvd time
// series of the replayed histories, into `dir` (made if missing).
void WriteParaView(const Case& c, const std::vector<ImpactPoint>& points, const std::vector<TrackHistory>& tracks,
                   const std::string& dir);

// A run's result set streamed into a folder as the batches come: the
// summary (summary.csv, summary.h5) and, with surfaces, the events
// (events.csv, events.h5) are appended batch by batch and renamed into place
// by Finish() (a run that fails before leaves neither); the statistics'
// records and the ParaView impact points are gathered for the end. Memory
// per sample: that of StatisticsCollector and a point per contact and ground
// end, nothing more (README, "Memory").
class RunFolderWriter final : public SampleSink {
 public:
  RunFolderWriter(const Case& c, const CaseSampleSource& source, std::uint64_t samples, const std::string& dir);
  ~RunFolderWriter() override;
  void Consume(const SampleBatch& batch) override;
  // a precision-driven run that stopped at a look: its ensemble is the samples flown (before Finish)
  void SetEnsembleSize(std::uint64_t samples);
  void Finish();

  std::uint64_t finished() const { return finished_; }
  std::uint64_t contacts() const { return contacts_; }
  const std::vector<std::uint64_t>& by_status() const { return by_status_; }  // index: LaneStatus
  std::uint64_t out_of_table() const { return out_of_table_; }  // samples that left the table's range
  StatisticsCollector* statistics() { return statistics_.get(); }
  const std::vector<ImpactPoint>& impact_points() const { return points_; }
  // the finished samples among 0 .. n - 1 (those a run replays for histories), in order
  void ListFinishedBelow(std::size_t n) { list_below_ = n; }
  const std::vector<std::size_t>& finished_below() const { return finished_below_; }
  std::string summary_csv, summary_h5, events_csv, events_h5;

 private:
  const Case& c_;
  const CaseSampleSource& source_;
  std::unique_ptr<EnsembleSummaryStream> summary_;
  std::unique_ptr<EventsStream> events_;
  std::unique_ptr<StatisticsCollector> statistics_;
  std::vector<ImpactPoint> points_;
  std::vector<std::uint64_t> by_status_;
  std::uint64_t finished_ = 0, contacts_ = 0, out_of_table_ = 0;
  std::size_t list_below_ = 0;
  std::vector<std::size_t> finished_below_;
};

}  // namespace dtraj
