// The ensemble statistics (analysis/statistics.hpp) as files in the run's
// statistics/ folder, every one written atomically:
//   probabilities.csv   group, group_name, event, name, count, samples, p, lo95, hi95
//   envelope.csv        release, station, downrange_m, reference_m, reached,
//                       q0.5_m q5_m q25_m q50_m q75_m q95_m q99.5_m (deviation from the reference)
//   impact_planes.csv   surface, the plane's axes u, v and normal (W), u0_m, v0_m, bin_m, nu, nv,
//                       impacts, samples
//   impacts_<surface>.csv  iu, iv, u_m, v_m (bin centre), count, density_per_m2 (per released body)
//   zones.csv           name, surface, min_x_m min_y_m min_z_m max_x_m max_y_m max_z_m (as [statistics] gives them)
//   energies.csv        surface, debris ("all" or a class), impacts, threshold_J, above, q5_J q25_J q50_J
//                       q75_J q95_J max_J: the contacts' kinetic energies per facility surface
//   drivers.csv         event, name, parameter, samples_with_event, samples, bins, first_order_index, null_sd,
//                       rank, q5_event .. q95_event, q5_all .. q95_all, category, category_share_event,
//                       category_share_all: what drives each event (analysis/drivers.hpp)
//   statistics.h5       the same tables: /probabilities, /envelope, /zones, /energies, /drivers, /impacts/<surface> (the bins,
//                       with the plane as attributes), and the case name and sample counts on the root
// Columns and meanings are documented in docs/case_format.md, "Statistics".
#pragma once

#include <string>
#include <vector>

#include "analysis/statistics.hpp"
#include "io/column_table.hpp"

namespace dtraj {

// A surface name made safe for file and HDF5 names: every character other
// than [A-Za-z0-9_-] becomes '_'.
std::string SafeName(const std::string& surface);
// The file name of a surface's density table: impacts_<SafeName>.csv.
std::string ImpactTableName(const std::string& surface);

// The tables the files hold (the CSV columns above), for an embedding that
// reads them without files.
ColumnTable ProbabilityTable(const EnsembleStatistics& s);
ColumnTable EnvelopeTable(const EnsembleStatistics& s);
ColumnTable ImpactPlaneTable(const EnsembleStatistics& s);
ColumnTable ZoneTable(const EnsembleStatistics& s);
ColumnTable EnergyTable(const EnsembleStatistics& s);  // energies.csv
ColumnTable ImpactBinTable(const ImpactDensity& d);  // impacts_<surface>.csv
ColumnTable DriverTable(const EnsembleStatistics& s);  // drivers.csv

// Writes every table into `dir` (which must exist); returns the paths written.
// Throws std::runtime_error naming the file on failure.
std::vector<std::string> WriteStatistics(const std::string& dir, const std::string& case_name,
                                         const EnsembleStatistics& s);

}  // namespace dtraj
