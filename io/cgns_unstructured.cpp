// Unstructured CGNS zones: element sections and ZoneBC patches as a face mesh.
// (Being written on branch helper/cgns-unstructured; this placeholder refuses.)
#include "io/cgns_file.hpp"

namespace dtraj::cgns {

void ReadUnstructuredZone(const File& file, int, int, const std::string& where, CgnsZone*) {
  file.Fail(where, "unstructured CGNS zones are not read yet");
}

}  // namespace dtraj::cgns
