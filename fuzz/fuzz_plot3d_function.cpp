// Plot3D function files against a known grid (fuzz/plot3d_files.hpp: byte 0
// picks it), then the field-info text.
#include "fuzz/plot3d_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dtraj;
  if (size < 1) return 0;
  const std::vector<Plot3dGrid>& grids = fuzz::Grids();
  const Plot3dGrid& grid = grids[data[0] % grids.size()];
  const std::string path = fuzz::WriteWorkFile("flow.f", fuzz::AsText(data + 1, size - 1));
  fuzz::Accepts([&] { (void)DescribePlot3d(grid, {}, {ReadPlot3dFunction(path, grid)}); });
  return 0;
}
