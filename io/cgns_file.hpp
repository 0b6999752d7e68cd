// Internal to the CGNS reader (io/cgns_*.cpp): an open CGNS file held for
// one read, the mid-level library's errors as InputError, and the parts of a
// zone each source file reads. The mid-level library keeps global state, so
// a File also holds a process-wide lock for its lifetime: one CGNS read at a
// time (readers on other threads wait).
#pragma once

#include <cgnslib.h>

#include <cstdint>
#include <map>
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

// The DataClass and DimensionalUnits in effect at a node (SIDS: the nearest
// one up the tree wins), with the node's own DataConversion
// (value = raw * scale + offset). Units are SI factors; temperatures also
// have an offset (Celsius, Fahrenheit) applied to absolute temperatures only.
struct NodeClass {
  int data_class = 0;            // DataClass_t; 0 (DataClassNull): none given on the way
  bool class_given = false, units_given = false;
  double mass = 1, length = 1, time = 1, temperature = 1, temperature_offset = 0;
  double scale = 1, offset = 0;
  bool conversion_given = false;
};

// Mass, length, time and temperature exponents of a quantity.
struct Dims {
  int mass = 0, length = 0, time = 0, temperature = 0;
};

// `parent` with what the current cg_goto node states (io/cgns_gas.cpp); its
// DataConversion only when it is a DataArray_t (`data_array`).
NodeClass ClassHere(const File& file, const NodeClass& parent, const std::string& where, bool data_array = false);
// The SIDS names dtraj reads and their dimensions.
const std::map<std::string, Dims>& SidsDims();
double SiFactor(const NodeClass& c, const Dims& d);
// Raw values of SIDS quantity `name` to SI in place (DataConversion, then
// units); NormalizedByUnknownDimensional and NondimensionalParameter data are
// left as they are and *nondimensional set.
void Dimensionalise(const File& file, const std::string& where, const std::string& name, const NodeClass& c,
                    std::vector<double>* values, bool* nondimensional);

// "zone 'NAME'" and such, for messages (names printed safely).
std::string ZoneWhere(const std::string& base, const std::string& zone);

// The element sections and ZoneBC patches of unstructured zone Z of base B
// as a face mesh (io/cgns_unstructured.cpp). On entry zone->name, num_nodes
// and mesh.p_W (the zone's node positions) are set; fills mesh (faces, owner
// and neighbour cells, boundary tags), num_cells, the cell counts, sections,
// boundaries and untagged_tag/untagged_faces. `where` prefixes messages.
void ReadUnstructuredZone(const File& file, int B, int Z, const std::string& where, CgnsZone* zone);

}  // namespace dtraj::cgns
