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
//   shadow.csv          with [statistics] shadow_3dof: event, name, samples, k_6dof, p_6dof, k_3dof, p_3dof,
//                       only_6dof, only_3dof, difference (p_6dof - p_3dof), lo95, hi95 (Newcombe),
//                       mcnemar_p (exact): each event of the "all" group in 6-DOF and its 3-DOF shadow
//   shadow_samples.csv  sample, event, name, only_in (6dof or 3dof): every sample whose outcome differs
//   drivers.csv         event, name, parameter, samples_with_event, samples, bins, first_order_index, null_sd,
//                       rank, q5_event .. q95_event, q5_all .. q95_all, category, category_share_event,
//                       category_share_all: what drives each event (analysis/drivers.hpp)
//   statistics.h5       the same tables: /probabilities, /envelope, /zones, /energies, /drivers, /impacts/<surface>
//                       (the bins, with the plane as attributes), /shadow/events and /shadow/samples with the
//                       shadow, and the case name, sample counts, run_id and the manifest's path
//                       (../manifest.json) on the root
// With a run id (EnsembleStatistics::run_id), every CSV ends with a run_id column.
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

// The tables the files hold (the CSV columns above, then, when the
// statistics carry a run id, a run_id column of it), for an embedding that
// reads them without files.
ColumnTable ProbabilityTable(const EnsembleStatistics& s);
ColumnTable EnvelopeTable(const EnsembleStatistics& s);
ColumnTable ImpactPlaneTable(const EnsembleStatistics& s);
ColumnTable ZoneTable(const EnsembleStatistics& s);
ColumnTable EnergyTable(const EnsembleStatistics& s);  // energies.csv
ColumnTable ImpactBinTable(const ImpactDensity& d, const std::string& run_id = "");  // impacts_<surface>.csv
// `t` with a last column run_id (every row the id), or unchanged for "".
ColumnTable WithRunId(ColumnTable t, const std::string& run_id);
ColumnTable ShadowTable(const EnsembleStatistics& s);        // shadow.csv (no rows without the shadow)
ColumnTable ShadowSampleTable(const EnsembleStatistics& s);  // shadow_samples.csv
ColumnTable DriverTable(const EnsembleStatistics& s);  // drivers.csv

// Writes every table into `dir` (which must exist); returns the paths written.
// Throws std::runtime_error naming the file on failure.
std::vector<std::string> WriteStatistics(const std::string& dir, const std::string& case_name,
                                         const EnsembleStatistics& s);

}  // namespace dtraj
