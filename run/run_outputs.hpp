// The tables and files of a run's result set that are built from a whole
// range of results: the events table, and the ParaView files of the scene,
// the impacts and the replayed trajectories. (The summary and statistics
// have their own builders: io/ensemble_writers.hpp, run/statistics.hpp.)
#pragma once

#include <string>
#include <vector>

#include "io/case_reader.hpp"
#include "io/dispersions.hpp"
#include "io/event_writers.hpp"
#include "io/vtk_writers.hpp"
#include "kernel/ensemble.hpp"

namespace dtraj {

// The contacts of a run with facility surfaces, as the events table.
EventTable MakeEventTable(const Case& c, const CaseSampleSource& source, std::vector<SampleContact> contacts);

// scene.vtp, impacts.vtp (contacts and ground ends), trajectories.vtp and
// the bodies.pvd time series of the replayed histories, into `dir` (made if
// missing). `r` holds samples begin, begin + 1, ...
void WriteParaView(const Case& c, const EnsembleResult& r, std::size_t begin, const std::vector<TrackHistory>& tracks,
                   const std::string& dir);

}  // namespace dtraj
