// An ensemble flown by every rank of an MPI communicator (README,
// "Distributed runs"). Rank 0 hands out chunks of sample ids on demand (a
// slow rank takes fewer), flies chunks itself in between, and writes every
// finished chunk, its own or a rank's, as a part file into DIR/checkpoint/
// as it arrives, so that its memory stays that of a chunk and a job that
// dies leaves finished chunks a resume uses. When every chunk is in, rank 0
// writes the result set from the parts with the run layer
// (ResumeIntoFolder): the single-process run's files, byte for byte,
// whatever the rank count. Ranks talk only with rank 0; MPI is called from
// the main thread alone (MPI_THREAD_FUNNELED: the engine's progress
// callback, on the calling thread, serves the other ranks while rank 0 flies).
#pragma once

#include <mpi.h>

#include <cstddef>
#include <functional>
#include <string>

#include "io/case_reader.hpp"
#include "run/run_folder.hpp"

namespace dtraj {

struct MpiRunOptions {
  FolderRunOptions folder;        // threads per rank, histories, memory check, progress (rank 0), cancel
  std::size_t chunk_samples = 0;  // samples handed out at once; 0: the ensemble over 8 chunks per rank, at most 8192
  bool resume = false;            // fly only what DIR/checkpoint/ lacks (the ensemble size is the checkpoint's)
};

// Collective: every rank calls it with the case read from the same file.
// Returns rank 0's report of the folder written (others: an empty one).
// Throws on the rank where something fails (the caller ends the job with
// MPI_Abort and a message); the parts written by then stay usable.
FolderRunReport MpiRunIntoFolder(MPI_Comm comm, Case c, const std::string& dir, const MpiRunOptions& opt);

}  // namespace dtraj
