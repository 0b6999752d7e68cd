// The summary of a run: one row per finished sample (its drawn parameters,
// release, debris class, end reason, end state, cross-range and counters),
// written as CSV and as HDF5 (columns and layout in docs/case_format.md,
// "Outputs"). Both files are written atomically (io/atomic_file.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "io/column_table.hpp"
#include "io/units.hpp"
#include "kernel/earth.hpp"
#include "kernel/ensemble.hpp"
#include "model/sample_source.hpp"

namespace dtraj {

struct Case;

// One finished sample.
struct EnsembleRow {
  std::uint64_t sample = 0;    // sample number k (0-based)
  std::string id;              // CaseSampleSource::SampleId(k)
  std::string release;         // id of the release it started from
  std::string debris;          // debris class name
  std::vector<double> params;  // values of EnsembleSummary::parameter_names
  SampleOutcome outcome;       // status != kRunning
  SampleOutcome shadow;        // with EnsembleSummary::shadow: its 3-DOF shadow's (kRunning: not finished)
  double weight = 1.0;         // its likelihood ratio (CaseSampleSource::Draw): the weight column when weighted
};

struct EnsembleSummary {
  std::string case_name;
  bool monte_carlo = false;
  std::uint64_t seed = 0;        // with monte_carlo
  std::uint64_t samples = 0;     // samples in the ensemble (rows.size() of them finished)
  Quatd q_WL{1.0, 0.0, 0.0, 0.0};  // level frame of the flat Earth: end Euler angles are of B relative to L
  EarthModel earth;                // with the Earth model on, L is local NED at the end point instead
  UnitSystem units = UnitSystem::kSI;  // of the position, velocity and cross-range columns
  std::vector<std::string> parameter_names;
  bool shadow = false;            // [statistics] shadow_3dof: the shadow_* columns
  bool weighted = false;          // importance-sampled draws (CaseSampleSource::weighted): the weight column
  std::vector<EnsembleRow> rows;  // the finished samples, in sample order

  bool interrupted() const { return rows.size() < samples; }
};

// Row of sample k with the outcome the engine gave it (and its shadow's, if any).
EnsembleRow MakeEnsembleRow(const Case& c, const CaseSampleSource& source, std::size_t k, const SampleOutcome& o,
                            const SampleOutcome* shadow = nullptr);

// Summary of an ensemble run: a row per finished sample (samples still
// kRunning, left unflown by a cancel, are omitted).
// `r` holds samples begin, begin + 1, ... (r.outcomes[k - begin]);
// `shadow`, with [statistics] shadow_3dof, the 3-DOF shadow's of the same samples.
EnsembleSummary MakeEnsembleSummary(const Case& c, const CaseSampleSource& source, const EnsembleResult& r,
                                    std::size_t begin = 0, const EnsembleResult* shadow = nullptr);

// Summary columns, in order: id, debris, end_reason (LaneStatusName), t_end_s
// (the end time = the time of flight, releases start at t = 0), end position
// x_m y_m z_m and velocity vx_mps vy_mps vz_mps in W, steps, rejected, evals,
// out_of_table_steps, rate_clamp_steps, atmosphere_clamp_steps,
// min_step_steps, sample, release, end attitude psi_deg theta_deg phi_deg
// (3-2-1, B relative to L), end body rates p_degps q_degps r_degps,
// max_cross_range_m, then the drawn parameters (CaseSampleSource::ParameterNames),
// then with importance-sampled draws `weight` (the sample's likelihood ratio),
// then with the shadow shadow_end_reason, shadow_t_end_s, shadow_x_m
// shadow_y_m shadow_z_m (the 3-DOF shadow's end; NaN where it did not finish).
// id, debris, end_reason, release and shadow_end_reason are text, the others numbers.
std::vector<std::string> EnsembleSummaryColumns(const std::vector<std::string>& parameter_names, bool shadow = false);

// The summary as the table both writers write (those columns, a row per
// finished sample): what an embedding reads without files.
ColumnTable EnsembleSummaryTable(const EnsembleSummary& s);

void WriteEnsembleSummaryCsv(std::ostream& os, const EnsembleSummary& s);
void WriteEnsembleSummaryCsvFile(const std::string& path, const EnsembleSummary& s);

// HDF5 file: group /summary holding one 1-D dataset per column (64-bit
// floats; text as variable-length UTF-8 strings), each of rows.size()
// elements, created in column order (tracked, so that readers that honour
// creation order list them so), and the group's attributes:
//   case (string), dtraj_version (string), columns (strings: the column order),
//   monte_carlo (uint8 0/1), seed (uint64, with monte_carlo), samples (uint64),
//   samples_finished (uint64), interrupted (uint8 0/1).
// Throws std::runtime_error naming the path on failure (no file is left).
void WriteEnsembleSummaryHdf5(const std::string& path, const EnsembleSummary& s);

// The summary written while a run streams: each batch's rows appended to
// summary.csv and summary.h5 (either path may be empty) in the layout above;
// Finish() writes the attributes (samples_finished: the rows appended) and
// renames both into place (destroyed unfinished, neither is left).
class EnsembleSummaryStream {
 public:
  // `header`: everything but the rows (which are ignored)
  EnsembleSummaryStream(const std::string& csv_path, const std::string& h5_path, const EnsembleSummary& header);
  ~EnsembleSummaryStream();
  void Append(std::vector<EnsembleRow> rows);
  void SetSamples(std::uint64_t samples) { s_.samples = samples; }  // the ensemble's size, if it changed (a stopped run)
  void Finish();
  std::uint64_t rows() const;

 private:
  EnsembleSummary s_;  // the header; rows: the batch being appended
  std::unique_ptr<TableStream> table_;
  std::string h5_;
};

}  // namespace dtraj
