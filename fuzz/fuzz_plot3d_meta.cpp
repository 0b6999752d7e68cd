// ParaView .p3d meta files (JSON; io/plot3d_reader.hpp ReadPlot3dMeta), then
// the whole field load of the series they describe (io/field_loader.hpp),
// beside the grids, Q and function files of fuzz/plot3d_files.hpp.
#include "fuzz/plot3d_files.hpp"
#include "io/field_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dtraj;
  (void)fuzz::Grids();
  fuzz::WriteVariantSolutions();
  const std::string path = fuzz::WriteWorkFile("series.p3d", fuzz::AsText(data, size));
  if (!fuzz::Accepts([&] { (void)ReadPlot3dMeta(path); })) return 0;
  FieldSpec spec;
  spec.format = FieldFormat::kPlot3d;
  spec.where = FileLoc{"case.toml", 1};
  spec.meta = path;
  spec.reference = fuzz::FuzzReference();
  fuzz::Accepts([&] { (void)LoadField(spec); });
  return 0;
}
