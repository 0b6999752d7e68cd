// Plot3D Q files (standard and OVERFLOW) against a known grid
// (fuzz/plot3d_files.hpp: byte 0 picks it), then the conversion to the
// dimensional gas state, the free-stream checks and the field-info text.
#include "fuzz/plot3d_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dtraj;
  if (size < 1) return 0;
  const std::vector<Plot3dGrid>& grids = fuzz::Grids();
  const Plot3dGrid& grid = grids[data[0] % grids.size()];
  const std::string path = fuzz::WriteWorkFile("flow.q", fuzz::AsText(data + 1, size - 1));
  Plot3dSolution q;
  if (!fuzz::Accepts([&] { q = ReadPlot3dSolution(path, grid); })) return 0;
  (void)DescribePlot3d(grid, {q}, {});
  const ReferenceState ref = fuzz::FuzzReference();
  fuzz::Accepts([&] { (void)CheckFreeStream(grid, q, ref); });
  for (int b = 0; b < static_cast<int>(q.blocks.size()); ++b) {
    std::vector<std::string> warnings;
    fuzz::Accepts([&] { (void)ConvertQ(q, b, ref, &warnings); });
  }
  return 0;
}
