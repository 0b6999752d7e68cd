// The glue between a case, its ensemble run and the statistics
// (analysis/statistics.hpp): the nominal 3-DOF reference trajectories that
// envelopes are measured about, and the statistics' input from the run.
#pragma once

#include <vector>

#include "analysis/statistics.hpp"
#include "io/case_reader.hpp"
#include "io/dispersions.hpp"
#include "kernel/ensemble.hpp"

namespace dtraj::cli {

// With [statistics] envelopes on: flies each release's nominal body as a
// 3-DOF point mass (no dispersions), sets c->model.stations (the spacing
// given, or twice the longest reference's downrange over the stations,
// rounded up to a 1-2-5 number) and returns the references' signed
// cross-range at those stations, one row per release. Otherwise leaves the
// model as it is and returns nothing.
std::vector<std::vector<double>> PrepareEnvelopes(Case* c);

// The statistics of a finished (or interrupted) run.
EnsembleStatistics RunStatistics(const Case& c, const CaseSampleSource& source, const EnsembleResult& r,
                                 const std::vector<std::vector<double>>& references);

}  // namespace dtraj::cli
