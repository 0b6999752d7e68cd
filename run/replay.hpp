// Replays: a sample of a run flown again, alone, on the scalar reference
// path with its time history (the ensemble keeps end states only). The draws
// are the same, so a replay ends exactly where the sample's outcome says.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

#include "io/case_reader.hpp"
#include "io/dispersions.hpp"
#include "kernel/trajectory.hpp"

namespace dtraj {

// The history a case's [output] asks for (every history_every-th step, or
// the output times of history_dt).
HistoryOptions CaseHistoryOptions(const Case& c);

// Sample k of the case with its history.
TrajectoryResult Replay(const Case& c, const CaseSampleSource& source, std::size_t k);

// Replays the samples `ks` on `threads` oneTBB threads (0: all cores) and
// hands each to `done(k, result)`, from the worker threads, in any order.
// Stops starting new replays once `cancel` is set; an exception from `done`
// ends the replays and propagates. Returns how many were handed over.
std::size_t ReplayMany(const Case& c, const CaseSampleSource& source, const std::vector<std::size_t>& ks, int threads,
                       const std::atomic<bool>* cancel,
                       const std::function<void(std::size_t k, TrajectoryResult&& result)>& done);

}  // namespace dtraj
