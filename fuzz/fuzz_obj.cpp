// Wavefront OBJ meshes (io/mesh_reader.hpp), read from a file.
#include "fuzz/check_mesh.hpp"
#include "fuzz/fuzz_support.hpp"
#include "io/mesh_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dtraj;
  const std::string path = fuzz::WriteWorkFile("mesh.obj", fuzz::AsText(data, size));
  std::vector<std::string> warnings;
  fuzz::Accepts([&] { fuzz::CheckMesh(ReadObj(path, &warnings)); });
  return 0;
}
