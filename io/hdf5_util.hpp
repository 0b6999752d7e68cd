// Small HDF5 helpers for the readers (Loci .vog and output/ store files,
// docs/field_formats.md §2): RAII ids (every HDF5 id dtraj opens is held by an Id from
// the call that returns it, so every path out, errors included, closes it),
// suppression of HDF5's own error-stack printing,
// and reads that go through HDF5's type conversion into native types
// (integers of any width and byte order, float32 or float64, compound members
// by name), never a memcpy of raw file bytes. Every failure throws one
// InputError "FILE: what, reason" naming the object and what was expected.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "io/input_error.hpp"
#include "kernel/quat.hpp"

namespace dtraj::h5 {

// An HDF5 id closed when it goes out of scope (movable, not copyable).
class Id {
 public:
  Id() = default;
  Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Id() { Reset(); }
  Id(Id&& o) noexcept : id_(std::exchange(o.id_, -1)), close_(o.close_) {}
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      Reset();
      id_ = std::exchange(o.id_, -1);
      close_ = o.close_;
    }
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void Reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

// Turns off HDF5's automatic printing of its error stack in the calling
// thread, for the rest of the process (every reader and writer calls it
// before its first HDF5 call): dtraj turns each HDF5 failure into one message
// of its own. It is never turned back on, because HDF5 1.10 keeps internal
// objects alive after some failed opens of a corrupt file (a datatype message
// it cannot decode), although every id dtraj holds is closed; its shutdown at
// exit then prints "HDF5: infinite loop closing library" and a line of codes
// after dtraj's error whenever automatic printing is on.
void QuietLibrary();

// The innermost descriptions of the current HDF5 error stack, joined by "; "
// (empty when the stack is empty). Call right after the failing HDF5 call.
std::string ErrorStackText();

// A read-only HDF5 file with checked, converting reads. Object paths are
// absolute ("/face_info/cluster_sizes") or relative to the file root.
class File {
 public:
  // Opens `path` read-only; a missing file, a file without the HDF5
  // signature, or one HDF5 refuses (truncated, open for write) throws
  // InputError with the reason.
  explicit File(std::string path);

  const std::string& path() const { return path_; }
  hid_t id() const { return file_.get(); }

  // Whether every link on `obj_path` exists (no error when a parent is missing).
  bool Exists(const std::string& obj_path) const;
  // Whether `obj_path` is a group (false when missing).
  bool IsGroup(const std::string& obj_path) const;
  // Names of the links directly under group `group` (by name order).
  std::vector<std::string> Children(const std::string& group) const;
  // Whether object `obj` carries attribute `attr`.
  bool HasAttribute(const std::string& obj, const std::string& attr) const;

  // One integer attribute (shape [1] or scalar; any integer type, e.g. int64 BE).
  std::int64_t IntAttribute(const std::string& obj, const std::string& attr) const;
  // A 1-D (or scalar) integer dataset, converted to int64.
  std::vector<std::int64_t> ReadInts(const std::string& dataset) const;
  // A 1-D uint8/int8 dataset (a byte stream such as cluster_info).
  std::vector<std::uint8_t> ReadBytes(const std::string& dataset) const;
  // A 1-D (or scalar) float32/float64 dataset, converted to double.
  std::vector<double> ReadReals(const std::string& dataset) const;
  // A 1-D compound dataset with real members x, y, z (any float width),
  // read by member name into doubles.
  std::vector<Vec3d> ReadXyz(const std::string& dataset) const;
  // Number of elements of a 1-D (or scalar) dataset.
  std::size_t Length(const std::string& dataset) const;
  // The type class of a dataset (H5T_INTEGER, H5T_FLOAT, H5T_COMPOUND, ...).
  H5T_class_t TypeClass(const std::string& dataset) const;

  // Throws InputError{path, message}.
  [[noreturn]] void Fail(const std::string& message) const;

 private:
  Id OpenDataset(const std::string& dataset) const;
  std::size_t Length1D(hid_t space, const std::string& what) const;
  // Fails when `n` elements of `type` cannot be the data of `d` (a damaged
  // file): a number type of an impossible width, or more than it stores.
  void CheckNumbers(hid_t d, hid_t type, std::size_t n, const std::string& dataset) const;

  std::string path_;
  Id file_;
};

// Writer-side helpers used by test fixtures (tests/support/loci_fixture.hpp).
// They throw std::runtime_error on failure.
namespace write {
// A creation property list of class `cls` (H5P_FILE_CREATE, H5P_GROUP_CREATE,
// H5P_DATASET_CREATE) whose objects carry no modification times, so that
// equal contents written in the same order give equal bytes (README,
// "Outputs": a merged or distributed run's files equal a single run's).
Id UntimedCreation(hid_t cls);
Id CreateFile(const std::string& path);
Id CreateGroup(hid_t loc, const std::string& name);
// 1-D dataset of `n` elements of file type `file_type`, written from `data` in `mem_type`.
void Dataset(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type, std::size_t n, const void* data);
// Attribute of shape [n] (file type, memory type, data).
void Attribute(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type, std::size_t n,
               const void* data);
// Compound {x,y,z} dataset, members of file type `real_type` (H5T_IEEE_F32LE or F64LE).
void XyzDataset(hid_t loc, const std::string& name, hid_t real_type, const std::vector<Vec3d>& v);
}  // namespace write

}  // namespace dtraj::h5
