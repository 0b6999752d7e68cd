// `dtraj-mpi run CASE`: the ensemble of a case flown by every rank of an MPI
// job (mpi/mpi_ensemble.hpp), its result set written by rank 0 as `dtraj
// run` writes it, byte for byte:
//
//   mpirun -n 4 build/dtraj-mpi run CASE [--out DIR] [--samples N] [--threads T]
//          [--chunk N] [--no-history] [--resume DIR]
//
// One rank per node with the engine's threads inside it. A job that dies
// (a failed rank ends it with MPI_Abort; mpirun's Ctrl-C kills it) leaves
// DIR/checkpoint/, which --resume DIR (here, or `dtraj run --resume`) finishes.
// Exit status: 0 success, 1 an error on some rank (its message first), 2 usage.
#include <mpi.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "app/run_console.hpp"
#include "io/case_reader.hpp"
#include "io/input_error.hpp"
#include "mpi/mpi_ensemble.hpp"

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);

  CLI::App app{"dtraj-mpi: a dtraj ensemble over the ranks of an MPI job", "dtraj-mpi"};
  app.require_subcommand(1);
  std::string case_path, out_dir, resume_dir;
  long long samples = -1, chunk = 0;
  int threads = 0;
  bool no_history = false;
  CLI::App* run_cmd = app.add_subcommand("run", "Fly a case's ensemble on every rank; rank 0 writes the results");
  run_cmd->add_option("case", case_path, "Case file (TOML, docs/case_format.md)")->required();
  run_cmd->add_option("--out", out_dir, "Output folder (default: the case's [output] dir)");
  run_cmd->add_option("--samples", samples, "Ensemble size, replacing the case's [monte_carlo] samples")
      ->check(CLI::PositiveNumber);
  run_cmd->add_option("--threads", threads, "Engine threads per rank (default: all cores)")->check(CLI::PositiveNumber);
  run_cmd->add_option("--chunk", chunk, "Samples handed to a rank at once (default: 8 chunks per rank, at most 8192)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_flag("--no-history", no_history, "Write the summary only, no per-trajectory histories");
  run_cmd->add_option("--resume", resume_dir, "Finish the interrupted run in DIR (its checkpoint/)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = rank == 0 ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 1);
    MPI_Finalize();
    return rc == 0 ? 0 : 2;
  }

  try {
    dtraj::Case c = dtraj::ReadCase(case_path);
    if (rank == 0)
      for (const std::string& w : c.warnings) std::cerr << "dtraj-mpi: warning: " << w << "\n";
    if (samples > 0) {
      if (!c.monte_carlo.enabled) throw std::runtime_error("--samples: the case has no [monte_carlo] ensemble");
      c.monte_carlo.samples = static_cast<std::uint64_t>(samples);
    }
    const std::string out = !resume_dir.empty() ? resume_dir : out_dir.empty() ? c.output.dir : out_dir;
    dtraj::cli::ProgressDisplay progress(rank == 0 && isatty(fileno(stderr)) != 0);
    dtraj::MpiRunOptions opt;
    opt.folder = dtraj::cli::ConsoleFolderOptions(threads, no_history, &progress);
    opt.folder.cancel = nullptr;  // mpirun's Ctrl-C ends the job; the checkpoint stays for --resume
    opt.chunk_samples = static_cast<std::size_t>(chunk);
    opt.resume = !resume_dir.empty();
    int ranks = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    // OpenMPI binds a rank to one core by default: oneTBB then runs one thread whatever --threads says
    cpu_set_t cpus;
    CPU_ZERO(&cpus);
    const unsigned cores = std::thread::hardware_concurrency();
    if (rank == 0 && sched_getaffinity(0, sizeof cpus, &cpus) == 0 && cores > 1 &&
        static_cast<unsigned>(CPU_COUNT(&cpus)) < std::min(cores, threads > 0 ? static_cast<unsigned>(threads) : cores))
      std::cerr << "dtraj-mpi: warning: rank 0 may run on " << CPU_COUNT(&cpus) << " of " << cores
                << " cores (the launcher bound it): its engine threads share them; run with "
                   "`mpirun --bind-to none` (or a binding of one rank per node)\n";
    const dtraj::FolderRunReport r = dtraj::MpiRunIntoFolder(MPI_COMM_WORLD, c, out, opt);
    if (rank == 0) {
      progress.Clear();
      for (const std::string& w : r.warnings) std::cerr << "dtraj-mpi: warning: " << w << "\n";
      std::cout << "ranks: " << ranks << "\n";
      dtraj::cli::PrintReport(c, r, out);
    }
  } catch (const std::exception& e) {
    std::string what = e.what();
    for (char& ch : what)
      if (ch == '\n' || ch == '\r') ch = ' ';
    std::cerr << "dtraj-mpi: error: rank " << rank << ": " << dtraj::Printable(what)
              << " (the job ends; finished chunks stay in the output's checkpoint/ for --resume)" << std::endl;
    MPI_Abort(MPI_COMM_WORLD, 1);
    return 1;
  }
  MPI_Finalize();
  return 0;
}
