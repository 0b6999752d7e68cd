// Reading HDF5 strings back in tests: 1-D datasets and attributes of
// variable-length UTF-8 strings, checked to be of that type.
#pragma once

#include <doctest/doctest.h>
#include <hdf5.h>

#include <string>
#include <vector>

#include "io/hdf5_util.hpp"

namespace dtraj::test {

// variable-length UTF-8 strings in memory (HDF5 does not convert between character sets)
inline h5::Id MemStringType() {
  h5::Id t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

// Strings of a 1-D dataset (or, with `attr`, of attribute `attr` of object `name`).
inline std::vector<std::string> ReadStrings(hid_t file, const std::string& name, const char* attr = nullptr) {
  const h5::Id obj(attr ? H5Oopen(file, name.c_str(), H5P_DEFAULT) : H5Dopen2(file, name.c_str(), H5P_DEFAULT),
                   attr ? H5Oclose : H5Dclose);
  REQUIRE_MESSAGE(obj.valid(), name);
  const h5::Id a(attr ? H5Aopen(obj.get(), attr, H5P_DEFAULT) : -1, H5Aclose);
  if (attr) REQUIRE_MESSAGE(a.valid(), attr);
  const h5::Id type(attr ? H5Aget_type(a.get()) : H5Dget_type(obj.get()), H5Tclose);
  CHECK(H5Tget_class(type.get()) == H5T_STRING);
  CHECK(H5Tis_variable_str(type.get()) > 0);
  CHECK(H5Tget_cset(type.get()) == H5T_CSET_UTF8);
  const h5::Id space(attr ? H5Aget_space(a.get()) : H5Dget_space(obj.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  REQUIRE(n >= 0);
  std::vector<char*> p(static_cast<std::size_t>(n), nullptr);
  std::vector<std::string> v;
  if (p.empty()) return v;
  const h5::Id mem = MemStringType();
  REQUIRE((attr ? H5Aread(a.get(), mem.get(), p.data())
                : H5Dread(obj.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data())) >= 0);
  for (char* s : p) {
    v.emplace_back(s);
    H5free_memory(s);
  }
  return v;
}

}  // namespace dtraj::test
