// HDF5 handles a reader leaves open. HDF5 shares one open file between opens
// of the same path, so a leaked handle would let one input change how the next
// is read; the HDF5 targets close what is left after every input. A leak is a
// known finding (issue 14 item 16: RAII on every error path); with
// DTRAJ_FUZZ_HDF5_LEAKS=fatal in the environment it aborts, as a finding.
#pragma once

#include <hdf5.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace dtraj::fuzz {

inline void CloseLeakedHdf5() {
  const ssize_t n = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (n <= 0) return;
  static const bool fatal = [] {
    const char* v = std::getenv("DTRAJ_FUZZ_HDF5_LEAKS");
    return v && std::strcmp(v, "fatal") == 0;
  }();
  static bool told = false;
  if (fatal || !told) {
    std::fprintf(stderr, "dtraj fuzz: the reader left %zd HDF5 object(s) open%s\n", n,
                 fatal ? "" : " (closed; DTRAJ_FUZZ_HDF5_LEAKS=fatal makes this a finding)");
    told = true;
    if (fatal) std::abort();
  }
  std::vector<hid_t> ids(static_cast<std::size_t>(n));
  const ssize_t got = H5Fget_obj_ids(H5F_OBJ_ALL, H5F_OBJ_ALL, static_cast<std::size_t>(n), ids.data());
  for (ssize_t i = 0; i < got; ++i) {
    const hid_t id = ids[static_cast<std::size_t>(i)];
    switch (H5Iget_type(id)) {
      case H5I_FILE: H5Fclose(id); break;
      case H5I_GROUP: H5Gclose(id); break;
      case H5I_DATASET: H5Dclose(id); break;
      case H5I_ATTR: H5Aclose(id); break;
      case H5I_DATATYPE: H5Tclose(id); break;
      default: break;
    }
  }
}

}  // namespace dtraj::fuzz
