// Internal to the CGNS reader (io/cgns_*.cpp): an open CGNS file held for
// one read, the mid-level library's errors as InputError, and the parts of a
// zone each source file reads. The mid-level library keeps global state, so
// a File also holds a process-wide lock for its lifetime: one CGNS read at a
// time (readers on other threads wait).
#pragma once

#include <cgnslib.h>

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "io/cgns_reader.hpp"
#include "io/input_error.hpp"

namespace dtraj::cgns {

class File {
 public:
  // Opens `path` read-only; throws InputError "PATH: not a CGNS file ..." when
  // the library refuses it.
  explicit File(const std::string& path);
  ~File();
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  int fn() const { return fn_; }
  const std::string& path() const { return path_; }

  // Throws InputError "PATH: <where>: <what> (<the library's message>)"
  // when `ier` is not CG_OK.
  void Check(int ier, const std::string& where, const std::string& what) const;
  // An InputError at `where` ("base 'B'/zone 'Z'/...").
  [[noreturn]] void Fail(const std::string& where, const std::string& what) const;

 private:
  std::unique_lock<std::mutex> lock_;
  std::string path_;
  int fn_ = -1;
};

// "zone 'NAME'" and such, for messages (names printed safely).
std::string ZoneWhere(const std::string& base, const std::string& zone);

// The element sections and ZoneBC patches of unstructured zone Z of base B
// as a face mesh (io/cgns_unstructured.cpp). On entry zone->name, num_nodes
// and mesh.p_W (the zone's node positions) are set; fills mesh (faces, owner
// and neighbour cells, boundary tags), num_cells, the cell counts, sections,
// boundaries and untagged_tag/untagged_faces. `where` prefixes messages.
void ReadUnstructuredZone(const File& file, int B, int Z, const std::string& where, CgnsZone* zone);

}  // namespace dtraj::cgns
