// CGNS files (io/cgns_reader.hpp ReadCgns): raw bytes written to a file and
// opened through the CGNS library (HDF5 or ADF storage), so the library's
// parsing of the damaged file and the reader's checks both see them; then the
// field-info text.
#include "fuzz/fuzz_support.hpp"
#include "fuzz/hdf5_leaks.hpp"
#include "io/cgns_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dtraj;
  const std::string path = fuzz::WriteWorkFile("field.cgns", fuzz::AsText(data, size));
  fuzz::Accepts([&] { (void)DescribeCgns(ReadCgns(path)); });
  fuzz::CloseLeakedHdf5();
  return 0;
}
