// The Loci output/ directory (io/loci_reader.hpp ListLociIterations,
// ReadLociSolution) with one of its files replaced by the input
// (fuzz/loci_files.hpp: byte 0 picks the file), then the field-info text.
#include "fuzz/hdf5_leaks.hpp"
#include "fuzz/loci_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dtraj;
  const std::vector<std::string>& valid = fuzz::ValidLociOutput();
  const VogGrid& grid = fuzz::LociGrid();
  if (size < 1) return 0;
  const std::size_t which = data[0] % fuzz::kNumOutputFiles;
  const std::string path = fuzz::LociOutputFile(which);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << fuzz::AsText(data + 1, size - 1);
  fuzz::Accepts([&] {
    const std::string dir = fuzz::LociOutputDir();
    for (const std::string& it : ListLociIterations(dir, fuzz::kLociCase)) {
      (void)DescribeVog(grid, {ReadLociSolution(dir, fuzz::kLociCase, it, grid.mesh.num_nodes())});
    }
  });
  fuzz::CloseLeakedHdf5();
  std::ofstream(path, std::ios::binary | std::ios::trunc) << valid[which];
  return 0;
}
