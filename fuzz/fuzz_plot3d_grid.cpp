// Plot3D grid files (io/plot3d_reader.hpp, io/plot3d_detect.cpp): the layout
// detection of FORMATS.md §1.7 over raw bytes, then the field-info text.
#include "fuzz/fuzz_support.hpp"
#include "io/plot3d_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dtraj;
  const std::string path = fuzz::WriteWorkFile("grid.xyz", fuzz::AsText(data, size));
  fuzz::Accepts([&] {
    const Plot3dGrid g = ReadPlot3dGrid(path);
    (void)DescribePlot3d(g, {}, {});
  });
  return 0;
}
