#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <system_error>

namespace dtraj {
namespace fs = std::filesystem;

namespace {

std::string Errno() { return std::strerror(errno); }

// Creates a new, empty file `.NAME.<pid>-<serial>-<ticks>.tmp` beside `path`
// with O_EXCL (so it is this writer's alone, whatever else writes into the
// folder) and mode 0666 less the umask, as any new output file; returns its name.
std::string CreateUniqueTemp(const std::string& path) {
  static std::atomic<std::uint64_t> serial{0};
  const fs::path target(path);
  std::string stem = ".";  // appends only: GCC 12 gives a false -Wrestrict on "." + string&&
  stem += target.filename().string();
  stem += '.';
  stem += std::to_string(::getpid());
  stem += '-';
  int last_errno = 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const auto ticks = static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
    std::string name = stem;
    name += std::to_string(serial++);
    name += '-';
    name += std::to_string(ticks % 1000000);
    name += ".tmp";
    const std::string tmp = (target.parent_path() / name).string();
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return tmp;
    }
    last_errno = errno;
    if (last_errno != EEXIST) break;
  }
  throw std::runtime_error(path + ": cannot create a temporary file beside it: " + std::strerror(last_errno));
}

}  // namespace

namespace {

// Whether process `pid` still runs: it exists and is not a zombie (a killed
// writer stays one until its parent reaps it).
bool ProcessRuns(pid_t pid) {
  if (::kill(pid, 0) != 0 && errno == ESRCH) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;  // cannot tell: leave its files alone
  const std::size_t paren = line.rfind(')');  // "pid (comm) S ...": the state follows the name
  return paren == std::string::npos || paren + 2 >= line.size() || line[paren + 2] != 'Z';
}

}  // namespace

std::size_t RemoveStaleTemporaries(const std::string& dir) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() < 6 || name[0] != '.' || name.compare(name.size() - 4, 4, ".tmp") != 0) continue;
    // .NAME.<pid>-<serial>-<ticks>.tmp: the pid follows the last '.' before the suffix
    const std::string body = name.substr(0, name.size() - 4);
    const std::size_t dot = body.rfind('.');
    if (dot == std::string::npos || dot == 0) continue;
    const std::string tail = body.substr(dot + 1);
    const std::size_t dash = tail.find('-');
    if (dash == std::string::npos || dash == 0) continue;
    long pid = 0;
    bool digits = true;
    for (std::size_t k = 0; k < dash; ++k) {
      if (tail[k] < '0' || tail[k] > '9') digits = false;
      else pid = pid * 10 + (tail[k] - '0');
      if (pid > 1 << 30) digits = false;
    }
    if (!digits || pid <= 0) continue;
    if (ProcessRuns(static_cast<pid_t>(pid))) continue;
    std::error_code rm;
    if (fs::remove(e.path(), rm)) ++removed;
  }
  return removed;
}

struct AtomicFile::Stream {
  std::ofstream os;
};

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(CreateUniqueTemp(path_)) {}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  os_.reset();
  std::error_code ec;
  fs::remove(tmp_, ec);
}

std::ostream& AtomicFile::stream() {
  if (!os_) {
    os_ = std::make_unique<Stream>();
    os_->os.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!os_->os) throw std::runtime_error(path_ + ": cannot open " + tmp_);
  }
  return os_->os;
}

void AtomicFile::Commit() {
  auto fail = [&](const std::string& why) {
    os_.reset();
    std::error_code ec;
    fs::remove(tmp_, ec);
    committed_ = true;  // nothing left to remove
    throw std::runtime_error(path_ + ": " + why);
  };
  if (os_) {
    os_->os.flush();
    if (!os_->os) fail("write error (disk full?)");
    os_->os.close();
    if (os_->os.fail()) fail("write error on close");
    os_.reset();
  }
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) fail("cannot rename " + tmp_ + " onto it: " + ec.message());
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  AtomicFile f(path);
  write(f.stream());  // an exception leaves f uncommitted: its temporary file is removed
  f.Commit();
}

FolderLock::FolderLock(const std::string& folder, const std::string& who) {
  const std::string lock_path = (fs::path(folder) / kFileName).string();
  fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) throw std::runtime_error(folder + ": cannot create the lock file " + kFileName + ": " + Errno());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::string holder;
    char buf[32] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    for (ssize_t i = 0; i < n && buf[i] >= '0' && buf[i] <= '9'; ++i) holder += buf[i];
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      throw std::runtime_error(folder + ": another dtraj process" + (holder.empty() ? "" : " (pid " + holder + ")") +
                               " is writing into this folder (it holds " + kFileName + "); " + who +
                               " refuses to share it: wait for that one to end, or choose another folder");
    }
    throw std::runtime_error(folder + ": cannot lock " + kFileName + ": " + std::strerror(err));
  }
  // the holder's pid, for the message of a refused run (best effort)
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t w = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  [[maybe_unused]] const int rc = ::ftruncate(fd_, 0);
  ::close(fd_);  // releases the lock
}

}  // namespace dtraj
