// Internal to the CGNS reader (io/cgns_*.cpp): an open CGNS file held for
// one read, the mid-level library's errors as InputError, and the parts of a
// zone each source file reads. The mid-level library keeps global state, so
// a File also holds a process-wide lock for its lifetime: one CGNS read at a
// time (readers on other threads wait).
#pragma once

#include <cgnslib.h>

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "io/cgns_reader.hpp"
#include "io/input_error.hpp"

namespace dtraj::cgns {

// How a CGNS file is stored, from its first bytes (no library call).
enum class Storage { kHdf5, kAdf };
// Throws InputError "PATH: ..." for a missing file or one that is neither.
Storage SniffStorage(const std::string& path);

// Runs `read` (a whole read through the library) in a child process and
// returns its result, or throws the InputError (or std::bad_alloc) it threw.
// The CGNS library, and the HDF5 library under it, are not safe on damaged
// files: fuzzing found a heap overflow in the ADF code
// (ADFI_read_sub_node_table, from cg_is_cgns) and an invalid free in HDF5's
// group iteration (H5G__dense_iterate, from cg_open) that abort the process
// or corrupt its heap silently; dtraj cannot fix either. So the library runs
// only in a fork()ed child, which sends the field back as bytes (through a
// memfd). When the child dies by a signal, ends otherwise than by its own
// exit, or runs past a time limit (60 s + 1 s per MB), the file is refused
// with an InputError and the caller goes on. The library lock is held across
// fork(), so that no other thread's CGNS call is half done in the child.
CgnsField ReadInChild(const std::string& path, const std::function<CgnsField()>& read);
// False in the sanitizer test build, which runs `read` in the caller's
// process (io/CMakeLists.txt says why).
bool ReadsInChildProcess();

// A field as bytes and back (io/cgns_transfer.cpp); FromBytes throws
// std::runtime_error on bytes that are not ToBytes's.
std::string ToBytes(const CgnsField& field);
CgnsField FromBytes(const std::string& bytes);

class File {
 public:
  // Opens `path` read-only; throws InputError "PATH: not a CGNS file ..." when
  // the library refuses it. Takes the library lock (not in ReadInChild's
  // child, the only thread of its process, whose parent holds it).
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
  bool opened_ = false;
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
