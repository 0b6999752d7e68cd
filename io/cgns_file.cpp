#include "io/cgns_file.hpp"

#include <filesystem>
#include <system_error>

#include "io/hdf5_util.hpp"

namespace dtraj::cgns {

namespace {

// The mid-level library's state (its open files, the current cg_goto node,
// its error text) is global: one reader at a time in the process.
std::mutex& LibraryMutex() {
  static std::mutex m;
  return m;
}

}  // namespace

File::File(const std::string& path) : lock_(LibraryMutex()), path_(path) {
  // HDF5 files: the library's HDF5 calls must not print HDF5's error stack
  h5::QuietLibrary();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError({path, 0}, "cannot open: no such file");
  int type = CG_FILE_NONE;
  // cg_is_cgns opens and closes the file itself; it refuses what is neither HDF5 nor ADF
  if (cg_is_cgns(path.c_str(), &type) != CG_OK)
    throw InputError({path, 0}, "not a CGNS file (neither HDF5 nor ADF storage the CGNS library can open)");
  if (cg_open(path.c_str(), CG_MODE_READ, &fn_) != CG_OK) {
    const std::string error = Printable(cg_get_error());
    // cg_open numbers the file before it reads the tree: a refusal there
    // leaves the file open (its handle, and HDF5 refusing to open it again)
    if (fn_ >= 0) cg_close(fn_);
    fn_ = -1;
    throw InputError({path, 0}, "not a readable CGNS file: " + error);
  }
}

File::~File() {
  if (fn_ >= 0) cg_close(fn_);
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
