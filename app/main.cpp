// `dtraj`: the command-line program. Parses the command line (CLI11) and
// hands over to one function per subcommand (app/commands.hpp).
//
// Exit status: 0 success, 1 bad input or a failure while running (one line
// "dtraj: error: FILE:LINE: what" on stderr), 2 a usage error, 130 a run
// stopped by Ctrl-C (SIGINT) after writing the samples that finished.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/commands.hpp"
#include "io/input_error.hpp"
#include "kernel/build_info.hpp"

namespace {

constexpr int kExitInput = 1;
constexpr int kExitUsage = 2;

// Messages are one line, so that scripts and editors can take them apart,
// and any other control byte (from a file or a path) is shown as \xNN.
std::string OneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return dtraj::Printable(s);
}

std::string Joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// The version and what the batch paths run on here (chosen at run time).
std::string VersionText() {
  return "dtraj " DTRAJ_VERSION "\nSIMD: " + dtraj::SimdTarget() + " (this CPU runs " + Joined(dtraj::SimdTargets()) +
         "; compiled: " + Joined(dtraj::CompiledSimdTargets()) + ")";
}

int Fail(const std::string& what) {
  std::cerr << "dtraj: error: " << OneLine(what) << "\n";
  return kExitInput;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dtraj: database-driven 6-DOF debris trajectories", "dtraj"};
  app.set_version_flag("--version", VersionText);
  app.require_subcommand(1);
  std::string simd;
  app.add_option("--simd", simd,
                 "Run the batch paths on this SIMD target (AVX3, AVX2 or SCALAR; default: the best this CPU runs). "
                 "Results are the same bit for bit; only the speed differs")
      ->envname("DTRAJ_SIMD");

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
  run_cmd->add_option("--resume", run.resume_dir,
                      "Finish the interrupted run in DIR (its checkpoint/): fly only the missing samples");
  run_cmd->add_option("--range", run.range,
                      "A shard: fly samples A to B-1 (A:B) as part files into --out, for `dtraj merge`");
  run_cmd->add_option("--shard", run.shard,
                      "A shard: part i of N (i/N, i from 0) of the ensemble, as --range");
  run_cmd->add_option("--batch", run.batch, "Samples per batch (what a checkpoint or shard part holds; default 8192)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_flag("--no-checkpoint", run.no_checkpoint,
                    "Keep no checkpoint while the run flies (saves its disk space; an interrupted run cannot be resumed)");

  dtraj::cli::MergeOptions merge;
  CLI::App* merge_cmd = app.add_subcommand(
      "merge", "Write the result set of an ensemble flown as shards (dtraj run --shard/--range) into OUT");
  merge_cmd->add_option("out", merge.out_dir, "Output folder of the merged run")->required();
  merge_cmd->add_option("shards", merge.shards, "The shard folders")->required();
  merge_cmd->add_option("--case", merge.case_path, "The case file (default: the one the shards' manifests name)");
  merge_cmd->add_option("--threads", merge.threads, "Threads of the history replays (default: all cores)")
      ->check(CLI::PositiveNumber);
  merge_cmd->add_flag("--no-history", merge.no_history, "Write no per-trajectory histories");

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

  dtraj::cli::ExpandCliOptions expand;
  CLI::App* expand_cmd = aero_cmd->add_subcommand(
      "expand", "Full database from CFD loads of one octant or an alpha sweep, by symmetry (docs/aero_tools.md)");
  expand_cmd->add_option("csv", expand.csv, "CSV: alpha, beta, mach, Fx Fy Fz Mx My Mz or CX..Cn [, qbar, Clp..Cnp]")->required();
  expand_cmd->add_option("--symmetry", expand.symmetry, "octant (three mirror planes) or revolution (axis x)");
  expand_cmd->add_option("--config", expand.config, "TOML file with the options below (the command line wins)");
  expand_cmd->add_option("--ref-area", expand.ref_area, "Reference area S [m^2]");
  expand_cmd->add_option("--ref-length", expand.ref_length, "Reference length L [m]");
  expand_cmd->add_option("--qbar", expand.qbar, "Dynamic pressure of the runs [Pa] (else a qbar column)");
  expand_cmd->add_option("--moment-ref", expand.moment_ref, "x,y,z: point the moments are about, file axes [m] (default 0,0,0)");
  expand_cmd->add_option("--axes", expand.axes, "Axes of the data: body, cfd (x aft, y right, z up) or e.g. -x,+y,-z");
  expand_cmd->add_option("--out-ref", expand.out_ref, "x,y,z: moment reference point of the output, body axes [m]");
  expand_cmd->add_option("--tolerance", expand.tolerance, "Largest accepted violation of the symmetry (default 1e-6)");
  expand_cmd->add_option("--alpha-step", expand.alpha_step, "revolution: output alpha step [deg], divides 90 (default 5)");
  expand_cmd->add_option("--beta-step", expand.beta_step, "revolution: output beta step [deg], divides 90 (default 5)");
  expand_cmd->add_option("--shape", expand.shape, "Shape name (default: the CSV's stem)");
  expand_cmd->add_option("--provenance", expand.provenance, "Provenance text (default: from the command)");
  expand_cmd->add_option("-o,--out", expand.out, "Database file to write")->required();

  dtraj::cli::NewtonianCliOptions newt;
  CLI::App* newt_cmd = aero_cmd->add_subcommand(
      "newtonian", "Approximate database of a closed mesh by modified Newtonian theory (docs/aero_tools.md)");
  newt_cmd->add_option("mesh", newt.mesh, "Closed triangle mesh, STL or OBJ, in body axes (x forward, y right, z down) [m]")->required();
  newt_cmd->add_option("--alpha-step", newt.alpha_step, "Alpha step [deg], divides 90")->capture_default_str();
  newt_cmd->add_option("--beta-step", newt.beta_step, "Beta step [deg], divides 90")->capture_default_str();
  newt_cmd->add_option("--mach", newt.mach, "Mach numbers, comma-separated, increasing")->delimiter(',')->required();
  newt_cmd->add_option("--cp-max", newt.cp_max, "Stagnation Cp for every Mach (classical Newtonian: 2; default Cp_max(M))");
  newt_cmd->add_option("--ref-area", newt.ref_area, "Reference area [m^2] (default: surface area / 4)");
  newt_cmd->add_option("--ref-length", newt.ref_length, "Reference length [m] (default: largest bounding-box extent)");
  newt_cmd->add_option("--ref-point", newt.ref_point, "x,y,z: moment reference point [m] (default 0,0,0)");
  newt_cmd->add_flag("--no-damping", newt.no_damping, "Leave out the damping derivatives");
  newt_cmd->add_option("--shape", newt.shape, "Shape name (default: the mesh's name)");
  newt_cmd->add_option("--provenance", newt.provenance, "Provenance text (default: the command)");
  newt_cmd->add_option("-o,--out", newt.out, "Database file to write")->required();

  dtraj::cli::CheckCliOptions check;
  CLI::App* check_cmd = aero_cmd->add_subcommand("check", "Consistency checks of a database; exit status 1 when one fails");
  check_cmd->add_option("file", check.file, "Database file")->required();
  check_cmd->add_option("--symmetry", check.symmetry, "octant or revolution: also check the symmetry and its seams");
  check_cmd->add_option("--tolerance", check.tolerance, "Largest accepted deviation of a coefficient")->capture_default_str();

  dtraj::cli::EstimateCliOptions est;
  CLI::App* est_cmd = aero_cmd->add_subcommand(
      "estimate", "Coefficients of a body of revolution estimated from a 6-DOF history, against the table (docs/aero_tools.md)");
  est_cmd->add_option("history", est.history, "History CSV of dtraj run (trajectories/<id>.csv)")->required();
  est_cmd->add_option("--db", est.db, "Database the trajectory was flown with (.aero)")->required();
  est_cmd->add_option("--mass", est.mass, "Mass [kg]")->required();
  est_cmd->add_option("--inertia", est.inertia, "Ixx,Iyy,Izz: principal moments about the CM, body axes [kg m^2]")->required();
  est_cmd->add_option("--products", est.products, "Ixy,Ixz,Iyz: products of inertia (integrals, as in the case file) [kg m^2]");
  est_cmd->add_option("--ref-area", est.ref_area, "Reference area S [m^2] (default: the database's)");
  est_cmd->add_option("--ref-length", est.ref_length, "Reference length L [m] (default: the database's)");
  est_cmd->add_option("--cm-offset", est.cm_offset, "x,0,0: CM relative to the aero reference point, body axes [m] (default 0,0,0)");
  est_cmd->add_option("--gravity", est.gravity, "gx,gy,gz: gravity in W [m/s^2] (default 0,0,-9.80665)");
  est_cmd->add_option("--wind", est.wind, "vx,vy,vz: uniform wind in W [m/s], for the airspeed of the damping terms (default 0,0,0)");
  est_cmd->add_option("--min-qbar", est.min_qbar, "Skip rows with qbar <= this [Pa]")->capture_default_str();
  est_cmd->add_option("--axisymmetry-tolerance", est.axisymmetry_tolerance,
                      "Largest accepted deviation of the table from rotational symmetry")->capture_default_str();
  est_cmd->add_option("--v-min", est.v_min, "V_min of the optional damping guard [m/s], as the case's v_min_damping (0: none)")->capture_default_str();
  est_cmd->add_option("--every", est.every, "Print every n-th estimated row (default: about 40 rows)");
  est_cmd->add_option("--out", est.out, "CSV file of every estimated row");

  CLI::App* field_cmd = app.add_subcommand("field", "CFD flow fields (Plot3D, Loci, CGNS)");
  field_cmd->require_subcommand(1);
  dtraj::cli::FieldInfoOptions field_info;
  double pambient = 0;
  CLI::App* field_info_cmd = field_cmd->add_subcommand(
      "info", "Detected format, blocks or cells, bounds and variable ranges of CFD files");
  field_info_cmd->add_option("files", field_info.files,
                             "GRID [Q|FUNCTION...] (Plot3D), META.p3d, GRID.vog [OUTPUT_DIR...] (Loci), or FILE.cgns")
      ->required();
  field_info_cmd->add_option("--case", field_info.case_name, "Loci case name of the output files (default: the .vog's stem)");
  CLI::Option* o_pamb = field_info_cmd->add_option("--pambient", pambient, "Loci: ambient pressure [Pa] where Pambient_par is missing");

  try {
    app.parse(argc, argv);
    if (*o_pamb) field_info.pambient_Pa = pambient;
    if (run_cmd->parsed()) {
      const int modes = int(run.sample >= 0) + int(!run.resume_dir.empty()) + int(!run.range.empty()) + int(!run.shard.empty());
      if (modes > 1) throw CLI::ValidationError("run", "give at most one of --sample, --resume, --range, --shard");
    }
    if (sphere_cmd->parsed()) {
      if (!*o_cd && !*o_table) throw CLI::ValidationError("aero sphere", "give --cd or --cd-table");
      if (!*o_diam && !*o_area) throw CLI::ValidationError("aero sphere", "give --diameter, or --area and --length");
    }
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }

  try {
    if (!simd.empty()) dtraj::ForceSimdTarget(simd);
    if (run_cmd->parsed()) return dtraj::cli::RunCase(run);
    if (merge_cmd->parsed()) return dtraj::cli::Merge(merge);
    if (report_cmd->parsed()) return dtraj::cli::Report(report);
    if (sphere_cmd->parsed()) return dtraj::cli::AeroSphere(sphere);
    if (info_cmd->parsed()) return dtraj::cli::AeroInfo(info_path);
    if (expand_cmd->parsed()) return dtraj::cli::AeroExpand(expand);
    if (newt_cmd->parsed()) return dtraj::cli::AeroNewtonian(newt);
    if (check_cmd->parsed()) return dtraj::cli::AeroCheck(check);
    if (est_cmd->parsed()) return dtraj::cli::AeroEstimate(est);
    if (field_info_cmd->parsed()) return dtraj::cli::FieldInfo(field_info);
  } catch (const std::exception& e) {
    return Fail(e.what());
  }
  return kExitUsage;
}
