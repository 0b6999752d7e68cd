// Loci .vog grids (io/loci_reader.hpp ReadVog): raw bytes written to a file
// and opened through HDF5, so both HDF5's parsing of the damaged file and the
// reader's checks (cluster codec, closure, volumes) see them; then the
// field-info text.
#include "fuzz/fuzz_support.hpp"
#include "fuzz/hdf5_leaks.hpp"
#include "io/loci_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dtraj;
  const std::string path = fuzz::WriteWorkFile("grid.vog", fuzz::AsText(data, size));
  fuzz::Accepts([&] { (void)DescribeVog(ReadVog(path), {}); });
  fuzz::CloseLeakedHdf5();
  return 0;
}
