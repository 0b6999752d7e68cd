// `dtraj`: the command-line program. Parses the command line (CLI11) and
// hands over to one function per subcommand (app/commands.hpp).
//
// Exit status: 0 success, 1 bad input or a failure while running (one line
// "dtraj: error: FILE:LINE: what" on stderr), 2 a usage error, 130 a run
// stopped by Ctrl-C (SIGINT) after writing the samples that finished.
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "app/commands.hpp"

namespace {

constexpr int kExitInput = 1;
constexpr int kExitUsage = 2;

// Messages are one line, so that scripts and editors can take them apart.
std::string OneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

int Fail(const std::string& what) {
  std::cerr << "dtraj: error: " << OneLine(what) << "\n";
  return kExitInput;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dtraj: database-driven 6-DOF debris trajectories", "dtraj"};
  app.set_version_flag("--version", "dtraj " DTRAJ_VERSION);
  app.require_subcommand(1);

  dtraj::cli::RunOptions run;
  CLI::App* run_cmd =
      app.add_subcommand("run", "Fly every release (or the Monte Carlo ensemble) of a case file and write the results");
  run_cmd->add_option("case", run.case_path, "Case file (TOML, docs/case_format.md)")->required();
  run_cmd->add_option("--out", run.out_dir, "Output folder (default: the case's [output] dir)");
  run_cmd->add_option("--sample", run.sample,
                      "Replay sample K (0-based) alone: its summary row and its full history")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--threads", run.threads, "Worker threads of the ensemble (default: all cores)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_flag("--no-history", run.no_history, "Write the summary only, no per-trajectory histories");
  run_cmd->add_option("--samples", run.samples, "Ensemble size, replacing the case's [monte_carlo] samples")
      ->check(CLI::PositiveNumber);

  dtraj::cli::ReportOptions report;
  CLI::App* report_cmd =
      app.add_subcommand("report", "Draw the plots and the HTML page of a run's outputs (OUTDIR/report/)");
  report_cmd->add_option("outdir", report.out_dir, "The run's output folder (with summary.csv)")->required();
  report_cmd->add_option("--python", report.python, "Python 3 interpreter with matplotlib (default: /usr/bin/python3, else python3)");

  CLI::App* aero_cmd = app.add_subcommand("aero", "Aero coefficient databases (docs/aero_format.md)");
  aero_cmd->require_subcommand(1);
  dtraj::cli::SphereOptions sphere;
  CLI::App* sphere_cmd = aero_cmd->add_subcommand("sphere", "Build a sphere database from CD or a CD(Mach) table");
  CLI::Option* o_cd = sphere_cmd->add_option("--cd", sphere.cd, "Constant drag coefficient");
  CLI::Option* o_table = sphere_cmd->add_option("--cd-table", sphere.cd_table, "CSV file with columns mach, cd");
  o_cd->excludes(o_table);
  CLI::Option* o_area = sphere_cmd->add_option("--area", sphere.area_m2, "Reference area S [m^2]");
  CLI::Option* o_length = sphere_cmd->add_option("--length", sphere.length_m, "Reference length L [m]");
  CLI::Option* o_diam =
      sphere_cmd->add_option("--diameter", sphere.diameter_m, "Diameter D [m]: S = pi D^2 / 4, L = D");
  o_diam->excludes(o_area)->excludes(o_length);
  o_area->needs(o_length);
  o_length->needs(o_area);
  sphere_cmd->add_option("--alpha-step", sphere.alpha_step_deg, "Alpha step [deg], divides 90")->capture_default_str();
  sphere_cmd->add_option("--beta-step", sphere.beta_step_deg, "Beta step [deg], divides 90")->capture_default_str();
  sphere_cmd->add_option("--provenance", sphere.provenance, "Provenance text (one line, no '#')");
  sphere_cmd->add_option("--out", sphere.out, "Database file to write")->required();

  std::string info_path;
  CLI::App* info_cmd = aero_cmd->add_subcommand("info", "Describe and check a database file");
  info_cmd->add_option("file", info_path, "Database file")->required();

  CLI::App* field_cmd = app.add_subcommand("field", "CFD flow fields (Plot3D, Loci)");
  field_cmd->require_subcommand(1);
  dtraj::cli::FieldInfoOptions field_info;
  double pambient = 0;
  CLI::App* field_info_cmd = field_cmd->add_subcommand(
      "info", "Detected format, blocks or cells, bounds and variable ranges of CFD files");
  field_info_cmd->add_option("files", field_info.files,
                             "GRID [Q|FUNCTION...] (Plot3D), META.p3d, or GRID.vog [OUTPUT_DIR...] (Loci)")
      ->required();
  field_info_cmd->add_option("--case", field_info.case_name, "Loci case name of the output files (default: the .vog's stem)");
  CLI::Option* o_pamb = field_info_cmd->add_option("--pambient", pambient, "Loci: ambient pressure [Pa] where Pambient_par is missing");

  try {
    app.parse(argc, argv);
    if (*o_pamb) field_info.pambient_Pa = pambient;
    if (sphere_cmd->parsed()) {
      if (!*o_cd && !*o_table) throw CLI::ValidationError("aero sphere", "give --cd or --cd-table");
      if (!*o_diam && !*o_area) throw CLI::ValidationError("aero sphere", "give --diameter, or --area and --length");
    }
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }

  try {
    if (run_cmd->parsed()) return dtraj::cli::RunCase(run);
    if (report_cmd->parsed()) return dtraj::cli::Report(report);
    if (sphere_cmd->parsed()) return dtraj::cli::AeroSphere(sphere);
    if (info_cmd->parsed()) return dtraj::cli::AeroInfo(info_path);
    if (field_info_cmd->parsed()) return dtraj::cli::FieldInfo(field_info);
  } catch (const std::exception& e) {
    return Fail(e.what());
  }
  return kExitUsage;
}
