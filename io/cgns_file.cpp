#include "io/cgns_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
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

namespace {

// Set in ReadInChild's child: its copy of the library lock is held by the parent's thread.
bool in_child = false;

// What the child sends: a tag byte, then the field or the error.
enum : char { kField = 0, kInputError = 1, kBadAlloc = 2, kOtherError = 3 };

void PutString(std::string* b, const std::string& s) {
  const std::uint64_t n = s.size();
  b->append(reinterpret_cast<const char*>(&n), sizeof n);
  b->append(s);
}

std::string TakeString(const std::string& b, std::size_t* at) {
  std::uint64_t n = 0;
  if (*at + sizeof n > b.size()) throw std::runtime_error("CGNS transfer: the bytes end early");
  std::memcpy(&n, b.data() + *at, sizeof n);
  *at += sizeof n;
  if (n > b.size() - *at) throw std::runtime_error("CGNS transfer: the bytes end early");
  std::string s = b.substr(*at, static_cast<std::size_t>(n));
  *at += static_cast<std::size_t>(n);
  return s;
}

// The message of an InputError without its "FILE[:LINE]: " prefix.
std::string MessageOf(const InputError& e) {
  std::string prefix = e.loc().file;
  if (e.loc().line > 0) prefix += ":" + std::to_string(e.loc().line);
  prefix += ": ";
  const std::string what = e.what();
  return what.compare(0, prefix.size(), prefix) == 0 ? what.substr(prefix.size()) : what;
}

bool WriteAll(int fd, const std::string& b) {
  std::size_t done = 0;
  while (done < b.size()) {
    const ssize_t n = write(fd, b.data() + done, b.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

}  // namespace dtraj::cgns

// libFuzzer's (and the sanitizers') death callback, when linked in: a child
// that the library crashes must not report itself as the fuzzer's finding.
extern "C" void __sanitizer_set_death_callback(void (*)()) __attribute__((weak));

namespace dtraj::cgns {

bool ReadsInChildProcess() {
#if defined(DTRAJ_CGNS_IN_PROCESS)
  return false;
#else
  return true;
#endif
}

CgnsField ReadInChild(const std::string& path, const std::function<CgnsField()>& read) {
  if (!ReadsInChildProcess()) return read();
  std::error_code ec;
  const auto file_bytes = std::filesystem::file_size(path, ec);
  const double limit_s = 60.0 + (ec ? 0.0 : static_cast<double>(file_bytes) / 1e6);
  const int mem = memfd_create("dtraj-cgns", MFD_CLOEXEC);
  if (mem < 0) throw InputError({path, 0}, std::string("cannot read the CGNS file: memfd_create failed: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { close(fd); }
  } closer{mem};
  std::unique_lock<std::mutex> lock(LibraryMutex());
  const pid_t pid = fork();
  if (pid < 0) throw InputError({path, 0}, std::string("cannot read the CGNS file: fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // The child: this thread only, and _exit, so nothing of the parent's runs twice. Silent:
    // what the libraries (or glibc's heap check) print as they fail is the parent's message's job.
    in_child = true;
    if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
    const int null_fd = open("/dev/null", O_WRONLY);
    if (null_fd >= 0) dup2(null_fd, STDERR_FILENO), dup2(null_fd, STDOUT_FILENO);
    std::string out;
    try {
      const CgnsField f = read();
      out = std::string(1, kField) + ToBytes(f);
    } catch (const InputError& e) {
      out = std::string(1, kInputError);
      PutString(&out, e.loc().file);
      const std::int64_t line = e.loc().line;
      out.append(reinterpret_cast<const char*>(&line), sizeof line);
      PutString(&out, MessageOf(e));
    } catch (const std::bad_alloc&) {
      out = std::string(1, kBadAlloc);
    } catch (const std::exception& e) {
      out = std::string(1, kOtherError);
      PutString(&out, e.what());
    } catch (...) {
      out = std::string(1, kOtherError);
      PutString(&out, "an unknown exception");
    }
    _exit(WriteAll(mem, out) ? 0 : 5);
  }
  lock.unlock();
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
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  if (timed_out) {
    std::ostringstream m;
    m << "a damaged file? the CGNS library did not finish reading it in " << limit_s << " s";
    throw InputError({path, 0}, m.str());
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFSIGNALED(status) ? std::string("crashed on it (") + strsignal(WTERMSIG(status)) + ")"
                                                : "failed on it (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
    throw InputError({path, 0}, "a damaged file: the CGNS library " + how + " in a separate process; the file is not read");
  }
  // the child's bytes
  struct stat st {};
  if (fstat(mem, &st) != 0 || st.st_size < 1) throw InputError({path, 0}, "the CGNS read sent nothing back");
  std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = pread(mem, bytes.data() + got, bytes.size() - got, static_cast<off_t>(got));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError({path, 0}, "the CGNS read's result could not be taken back");
    got += static_cast<std::size_t>(n);
  }
  std::size_t at = 1;
  switch (bytes[0]) {
    case kField: return FromBytes(bytes.substr(1));
    case kInputError: {
      FileLoc loc;
      loc.file = TakeString(bytes, &at);
      std::int64_t line = 0;
      if (at + sizeof line > bytes.size()) throw std::runtime_error("CGNS transfer: the bytes end early");
      std::memcpy(&line, bytes.data() + at, sizeof line);
      at += sizeof line;
      loc.line = static_cast<int>(line);
      throw InputError(loc, TakeString(bytes, &at));
    }
    case kBadAlloc: throw std::bad_alloc();
    default: throw std::runtime_error(TakeString(bytes, &at));
  }
}

File::File(const std::string& path) : path_(path) {
  if (!in_child) lock_ = std::unique_lock<std::mutex>(LibraryMutex());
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
  opened_ = true;
}

File::~File() {
  if (fn_ >= 0) cg_close(fn_);
  if (opened_) CloseHdf5Leftovers(path_);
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
