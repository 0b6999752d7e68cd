// The TOML case reader (io/case_reader.hpp, docs/case_format.md), from text,
// beside the files a case may name: those of fuzz/case_files.hpp, the Plot3D
// grids and solutions of fuzz/plot3d_files.hpp (fortran.xyz, fortran.q, ...)
// and the Loci grid c.vog with its output/ folder (fuzz/loci_files.hpp).
#include "fuzz/case_files.hpp"
#include "fuzz/hdf5_leaks.hpp"
#include "fuzz/loci_files.hpp"
#include "fuzz/plot3d_files.hpp"
#include "io/case_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dtraj;
  const std::string path = fuzz::CaseWorkFiles();
  (void)fuzz::Grids();
  fuzz::WriteVariantSolutions();
  (void)fuzz::LociGrid();
  (void)fuzz::ValidLociOutput();
  fuzz::Accepts([&] { (void)ParseCase(fuzz::AsText(data, size), path); });
  fuzz::CloseLeakedHdf5();
  return 0;
}
