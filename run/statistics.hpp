// The statistics of a run as a library function (analysis/statistics.hpp
// holds the maths): the nominal 3-DOF reference trajectories that envelopes
// are measured about, and the statistics' input from a run's results.
#pragma once

#include <vector>

#include "analysis/statistics.hpp"
#include "io/case_reader.hpp"
#include "io/dispersions.hpp"
#include "kernel/ensemble.hpp"

namespace dtraj {

// With [statistics] envelopes on: flies each release's nominal body as a
// 3-DOF point mass (no dispersions), sets c->model.stations (the spacing
// given, or twice the longest reference's downrange over the stations,
// rounded up to a 1-2-5 number) and returns the references' signed
// cross-range at those stations, one row per release. Otherwise leaves the
// model as it is and returns nothing.
std::vector<std::vector<double>> PrepareEnvelopes(Case* c);

// The statistics of a finished (or interrupted) run whose results `r` hold
// samples begin, begin + 1, ... (r.outcomes[k - begin]; unflown samples,
// status kRunning, are left out).
EnsembleStatistics RunStatistics(const Case& c, const CaseSampleSource& source, const EnsembleResult& r,
                                 const std::vector<std::vector<double>>& references, std::size_t begin = 0);

}  // namespace dtraj
