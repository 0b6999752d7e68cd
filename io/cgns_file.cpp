#include "io/cgns_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <thread>

#include <hdf5.h>

#include "io/hdf5_util.hpp"

namespace dtraj::cgns {

namespace {

// The mid-level library's state (its open files, the current cg_goto node,
// its error text) is global: one reader at a time in the process.
std::mutex& LibraryMutex() {
  static std::mutex m;
  return m;
}

// Closes the HDF5 objects still open on file `path` (none after a good
// cg_close). The CGNS library's HDF5 layer leaves some open after it refuses
// a damaged file (cg_is_cgns on a file damaged near its superblock leaks a
// file object): they would pin the file in HDF5's cache, so that the next
// open of the same path sees the damaged one, and count against any check of
// open ids. Only objects of this path are closed; other files' are not
// touched.
void CloseHdf5Leftovers(const std::string& path) {
  const ssize_t n = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (n <= 0) return;
  std::vector<hid_t> ids(static_cast<std::size_t>(n));
  const ssize_t got = H5Fget_obj_ids(H5F_OBJ_ALL, H5F_OBJ_ALL, ids.size(), ids.data());
  std::error_code ec;
  const std::filesystem::path want = std::filesystem::weakly_canonical(path, ec);
  std::vector<hid_t> files;
  for (ssize_t k = 0; k < got; ++k) {
    const hid_t id = ids[static_cast<std::size_t>(k)];
    char name[4096] = {};
    if (H5Fget_name(id, name, sizeof name) < 0) continue;
    std::error_code ec2;
    if (std::filesystem::weakly_canonical(name, ec2) != want) continue;
    switch (H5Iget_type(id)) {
      case H5I_FILE: files.push_back(id); break;  // last, after what lies in them
      case H5I_GROUP: H5Gclose(id); break;
      case H5I_DATASET: H5Dclose(id); break;
      case H5I_ATTR: H5Aclose(id); break;
      case H5I_DATATYPE: H5Tclose(id); break;
      default: break;
    }
  }
  for (hid_t id : files) H5Fclose(id);
}

}  // namespace

Storage SniffStorage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError({path, 0}, "cannot open: no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0}, "cannot open");
  char head[2056] = {};
  in.read(head, sizeof head);
  const auto got = static_cast<std::size_t>(in.gcount());
  // HDF5's signature at 0 or after a user block (512, 1024, 2048 bytes)
  static constexpr char kHdf5[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  for (std::size_t at : {std::size_t{0}, std::size_t{512}, std::size_t{1024}, std::size_t{2048}})
    if (got >= at + 8 && std::memcmp(head + at, kHdf5, 8) == 0) return Storage::kHdf5;
  static constexpr char kAdf[] = "ADF Database Version";
  if (got >= 4 + sizeof kAdf - 1 && std::memcmp(head + 4, kAdf, sizeof kAdf - 1) == 0) return Storage::kAdf;
  throw InputError({path, 0}, "not a CGNS file (neither HDF5 nor ADF storage)");
}

HdfCopyOfAdf::HdfCopyOfAdf(const std::string& adf_path) {
  static std::atomic<unsigned> counter{0};
  copy_ = (std::filesystem::temp_directory_path() /
           ("dtraj-adf-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".cgns"))
              .string();
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(adf_path, ec);
  const double limit_s = 60.0 + (ec ? 0.0 : static_cast<double>(bytes) / 1e6);
  int pipe_fd[2] = {-1, -1};
  if (pipe(pipe_fd) != 0)
    throw InputError({adf_path, 0}, std::string("cannot read the ADF file: pipe failed: ") + std::strerror(errno));
  std::unique_lock<std::mutex> lock(LibraryMutex());
  const pid_t pid = fork();
  if (pid < 0) {
    close(pipe_fd[0]), close(pipe_fd[1]);
    throw InputError({adf_path, 0}, std::string("cannot read the ADF file: fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // The child: this thread only, and _exit, so nothing of the parent's runs twice. Silent:
    // what the library (or glibc's heap check) prints as it fails is the parent's message's job.
    close(pipe_fd[0]);
    const int null_fd = open("/dev/null", O_WRONLY);
    if (null_fd >= 0) dup2(null_fd, STDERR_FILENO), dup2(null_fd, STDOUT_FILENO);
    int fn = -1;
    int type = CG_FILE_NONE;
    const bool is_cgns = cg_is_cgns(adf_path.c_str(), &type) == CG_OK;
    const bool ok = is_cgns && cg_open(adf_path.c_str(), CG_MODE_READ, &fn) == CG_OK &&
                    cg_save_as(fn, copy_.c_str(), CG_FILE_HDF5, 0) == CG_OK;
    if (!ok) {
      // (cg_is_cgns sets no error text)
      const char* e = is_cgns ? cg_get_error() : "the CGNS library does not take it for a CGNS file (a damaged ADF file?)";
      const ssize_t n = write(pipe_fd[1], e, strnlen(e, 512));
      (void)n;
    }
    if (fn >= 0) cg_close(fn);
    _exit(ok ? 0 : 3);
  }
  lock.unlock();
  close(pipe_fd[1]);
  int status = 0;
  const auto start = std::chrono::steady_clock::now();
  bool timed_out = false;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > limit_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  char msg[513] = {};
  const ssize_t got = read(pipe_fd[0], msg, 512);
  close(pipe_fd[0]);
  const std::string library = got > 0 ? Printable(std::string(msg, static_cast<std::size_t>(got))) : "";
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && !timed_out) return;
  std::filesystem::remove(copy_, ec);
  std::ostringstream m;
  if (timed_out) {
    m << "a damaged ADF file: the CGNS library did not finish reading it in " << limit_s << " s";
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 3) {
    m << "not a readable CGNS file: " << library;
  } else {
    m << "a damaged ADF file: the CGNS library's ADF reader "
      << (WIFSIGNALED(status) ? std::string("crashed on it (") + strsignal(WTERMSIG(status)) + ")"
                              : "failed on it (exit status " + std::to_string(WEXITSTATUS(status)) + ")")
      << " in a separate process; the file is not read";
  }
  throw InputError({adf_path, 0}, m.str());
}

HdfCopyOfAdf::~HdfCopyOfAdf() {
  std::error_code ec;
  std::filesystem::remove(copy_, ec);
}

File::File(const std::string& path, const std::string& shown_as) : lock_(LibraryMutex()), path_(shown_as.empty() ? path : shown_as) {
  // HDF5 files: the library's HDF5 calls must not print HDF5's error stack
  h5::QuietLibrary();
  (void)SniffStorage(path);
  int type = CG_FILE_NONE;
  // cg_is_cgns opens and closes the file itself; it refuses what is neither HDF5 nor ADF
  if (cg_is_cgns(path.c_str(), &type) != CG_OK) {
    CloseHdf5Leftovers(path);
    throw InputError({path_, 0}, "not a CGNS file (neither HDF5 nor ADF storage the CGNS library can open)");
  }
  if (cg_open(path.c_str(), CG_MODE_READ, &fn_) != CG_OK) {
    const std::string error = Printable(cg_get_error());
    // cg_open numbers the file before it reads the tree: a refusal there
    // leaves the file open (its handle, and HDF5 refusing to open it again)
    if (fn_ >= 0) cg_close(fn_);
    fn_ = -1;
    CloseHdf5Leftovers(path);
    throw InputError({path_, 0}, "not a readable CGNS file: " + error);
  }
  opened_ = path;
}

File::~File() {
  if (fn_ >= 0) cg_close(fn_);
  if (!opened_.empty()) CloseHdf5Leftovers(opened_);
}

void File::Check(int ier, const std::string& where, const std::string& what) const {
  if (ier == CG_OK) return;
  Fail(where, what + " (" + Printable(cg_get_error()) + ")");
}

void File::Fail(const std::string& where, const std::string& what) const {
  throw InputError({path_, 0}, where.empty() ? what : where + ": " + what);
}

std::string ZoneWhere(const std::string& base, const std::string& zone) {
  return "base '" + Printable(base) + "', zone '" + Printable(zone) + "'";
}

}  // namespace dtraj::cgns
