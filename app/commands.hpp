// The subcommands of `dtraj`, one function each. They throw InputError (or
// another std::exception) for bad input; main turns that into one line on
// stderr and exit status 1. They return the exit status otherwise.
#pragma once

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
};
int RunCase(const RunOptions& opt);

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

// `dtraj field info GRID [Q|FUNCTION...]`, `field info META.p3d`, or
// `field info GRID.vog [OUTPUT_DIR...]`.
struct FieldInfoOptions {
  std::vector<std::string> files;
  std::string case_name;              // Loci: the case name of the output files (default: the .vog's stem)
  std::optional<double> pambient_Pa;  // Loci: replaces a missing Pambient_par
};
int FieldInfo(const FieldInfoOptions& opt);

}  // namespace dtraj::cli
