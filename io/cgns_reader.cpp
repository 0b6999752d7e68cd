#include "io/cgns_reader.hpp"

#include "io/cgns_file.hpp"

namespace dtraj {

CgnsField ReadCgns(const std::string& path, const CgnsOptions&) {
  cgns::File file(path);
  file.Fail("", "CGNS fields are not read yet");
}

bool IsCgnsFile(const std::string& path) {
  int type = CG_FILE_NONE;
  return cg_is_cgns(path.c_str(), &type) == CG_OK;
}

std::string DescribeCgns(const CgnsField& field) { return field.path; }

}  // namespace dtraj
