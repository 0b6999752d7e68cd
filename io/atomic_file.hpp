// How dtraj writes its output files and guards its output folder: every file
// is written under a temporary name of its own in the target folder, then
// renamed onto its name, so that a reader (or an interrupted or concurrent
// run) never sees a half-written file; and a run holds a lock on its output
// folder (OUT/.dtraj.lock, flock), so that a second run into the same folder
// is refused instead of tearing the first one's files (README, "Outputs").
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>

namespace dtraj {

// Writes `write`'s output to a new temporary file `.NAME.<unique>.tmp` beside
// PATH (created with O_EXCL, so no two writers ever share one, and with the
// usual permissions of a new file), flushes and checks the stream, then
// renames it onto PATH (atomic on POSIX file systems). On any failure,
// including an exception from `write`, the temporary file is removed and the
// error propagates; std::runtime_error names the path.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// A file written under a temporary name of its own beside PATH (as
// WriteFileAtomically does) over several calls, for outputs that grow while
// a run streams into them: stream() is the temporary file (opened on first
// use; or write temp_path() with another library, e.g. HDF5), Commit()
// flushes and renames it onto PATH, and a writer destroyed uncommitted
// removes it, so an interrupted or failed run leaves no partial file.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream();
  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return tmp_; }
  // std::runtime_error naming the path on a write or rename failure (the temporary file is removed)
  void Commit();

 private:
  struct Stream;
  std::string path_, tmp_;
  std::unique_ptr<Stream> os_;
  bool committed_ = false;
};

// Removes from `dir` (not its subfolders) the temporary files AtomicFile
// makes (`.NAME.<pid>-<serial>-<ticks>.tmp`) whose process has ended: what a
// writer killed outright (SIGKILL, a crash) leaves. Returns how many.
std::size_t RemoveStaleTemporaries(const std::string& dir);

// An exclusive lock on an output folder, held while the object lives: the
// file FOLDER/.dtraj.lock, locked with flock(2). The kernel releases the lock
// when the process ends in any way (exit, crash, SIGKILL), so a stale lock
// never blocks a later run; the file itself stays (removing it would let two
// runs lock two different files). The folder must exist.
class FolderLock {
 public:
  // Takes the lock, or throws std::runtime_error naming the folder (and the
  // process id of the holder where it could be read) when another process
  // holds it; `who` says what the refused command is, e.g. "dtraj run".
  FolderLock(const std::string& folder, const std::string& who);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  static constexpr const char* kFileName = ".dtraj.lock";

 private:
  int fd_ = -1;
};

}  // namespace dtraj
