// The subcommands of `dtraj`, one function each. They throw InputError (or
// another std::exception) for bad input; main turns that into one line on
// stderr and exit status 1. They return the exit status otherwise.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace dtraj::cli {

struct RunOptions {
  std::string case_path;
  std::string out_dir;      // empty: the case's [output] dir
  bool no_history = false;  // skip trajectories/<id>.csv whatever the case says
  long long sample = -1;    // >= 0: replay this sample alone (summary_<id>.csv and its history)
  int threads = 0;          // ensemble worker threads; 0: all cores
  long long samples = -1;   // >= 1: replaces [monte_carlo] samples (a quick look at a big case)
  std::string resume_dir;   // finish the interrupted run in this folder
  std::string range;        // "A:B": a shard of samples A .. B-1 into out_dir
  std::string shard;        // "i/N": part i of N, as a range
  long long batch = 0;      // > 0: samples per batch (per checkpoint or shard part)
  bool no_checkpoint = false;  // keep no OUT/checkpoint/ while the run flies (it cannot be resumed)
};
int RunCase(const RunOptions& opt);

// `dtraj merge OUT SHARD...`: the result set of an ensemble flown as shards.
struct MergeOptions {
  std::string out_dir;
  std::vector<std::string> shards;
  std::string case_path;  // empty: the manifests'
  int threads = 0;
  bool no_history = false;
};
int Merge(const MergeOptions& opt);

// `dtraj report OUTDIR`: PNG plots and an HTML page of a finished run's
// outputs, drawn by report/dtraj_report.py (matplotlib).
struct ReportOptions {
  std::string out_dir;
  std::string python;  // empty: Debian's /usr/bin/python3 (where python3-matplotlib installs), else python3 on PATH
};
int Report(const ReportOptions& opt);

struct SphereOptions {
  double cd = -1.0;          // constant CD (when cd_table is empty)
  std::string cd_table;      // CSV with columns mach, cd
  double area_m2 = 0.0, length_m = 0.0, diameter_m = 0.0;  // 0: not given
  double alpha_step_deg = 10.0, beta_step_deg = 10.0;
  std::string provenance;    // empty: generated from the options
  std::string out;
};
int AeroSphere(const SphereOptions& opt);

int AeroInfo(const std::string& path);

// `dtraj aero expand CSV`: CFD forces/moments or coefficients of one octant
// or an alpha sweep to the full database (aero/symmetry.hpp). Numbers left
// at NaN and empty strings were not given (then --config, then defaults).
struct ExpandCliOptions {
  std::string csv, config, out;
  std::string symmetry, axes, moment_ref, out_ref, shape, provenance;
  double ref_area = std::numeric_limits<double>::quiet_NaN(), ref_length = std::numeric_limits<double>::quiet_NaN();
  double qbar = std::numeric_limits<double>::quiet_NaN(), tolerance = std::numeric_limits<double>::quiet_NaN();
  double alpha_step = std::numeric_limits<double>::quiet_NaN(), beta_step = std::numeric_limits<double>::quiet_NaN();
};
int AeroExpand(const ExpandCliOptions& opt);

// `dtraj aero newtonian MESH`: modified Newtonian tables (aero/newtonian.hpp).
struct NewtonianCliOptions {
  std::string mesh, out, ref_point, shape, provenance;
  double alpha_step = 10.0, beta_step = 10.0;
  std::vector<double> mach;
  double cp_max = 0.0;                       // 0: Cp_max(M)
  double ref_area = 0.0, ref_length = 0.0;   // 0: from the mesh
  bool no_damping = false;
};
int AeroNewtonian(const NewtonianCliOptions& opt);

// `dtraj aero check FILE`: prints the findings; returns 1 when a check fails.
struct CheckCliOptions {
  std::string file, symmetry;
  double tolerance = 1e-6;
};
int AeroCheck(const CheckCliOptions& opt);

// `dtraj aero estimate HISTORY.csv --db FILE`: coefficients of a body of
// revolution estimated from its 6-DOF history, against the table
// (aero/estimate.hpp). Empty strings and NaN numbers were not given.
struct EstimateCliOptions {
  std::string history, db, out;
  std::string inertia, products, cm_offset, gravity, wind;  // "a,b,c"
  double mass = std::numeric_limits<double>::quiet_NaN();
  double ref_area = 0.0, ref_length = 0.0;                   // 0: the database's
  double min_qbar = 0.0, axisymmetry_tolerance = 1e-3, v_min = 0.0;
  std::size_t every = 0;                                     // rows printed: every n-th (0: about 40)
};
int AeroEstimate(const EstimateCliOptions& opt);

// `dtraj field info GRID [Q|FUNCTION...]`, `field info META.p3d`, or
// `field info GRID.vog [OUTPUT_DIR...]`.
struct FieldInfoOptions {
  std::vector<std::string> files;
  std::string case_name;              // Loci: the case name of the output files (default: the .vog's stem)
  std::optional<double> pambient_Pa;  // Loci: replaces a missing Pambient_par
};
int FieldInfo(const FieldInfoOptions& opt);

}  // namespace dtraj::cli
