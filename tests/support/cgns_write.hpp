// Test fixtures written with the CGNS mid-level library (the library the
// reader uses, so a fixture is what a solver linking it would write).
#pragma once

#include <cgnslib.h>

#include <stdexcept>
#include <string>

namespace dtraj::test {

// Throws std::runtime_error with the library's message when `ier` fails.
inline void CgOk(int ier) {
  if (ier != CG_OK) throw std::runtime_error(std::string("CGNS write failed: ") + cg_get_error());
}

// A CGNS file open for writing, in HDF5 (default) or ADF storage, closed
// (and so complete on disk) at scope exit.
class CgnsWriter {
 public:
  // mode CG_MODE_MODIFY adds to an existing file
  explicit CgnsWriter(const std::string& path, int file_type = CG_FILE_HDF5, int mode = CG_MODE_WRITE) {
    CgOk(cg_set_file_type(file_type));
    CgOk(cg_open(path.c_str(), mode, &fn_));
  }
  ~CgnsWriter() { Close(); }
  CgnsWriter(const CgnsWriter&) = delete;
  CgnsWriter& operator=(const CgnsWriter&) = delete;
  int fn() const { return fn_; }
  void Close() {
    if (fn_ >= 0) cg_close(fn_);
    fn_ = -1;
  }

 private:
  int fn_ = -1;
};

}  // namespace dtraj::test
