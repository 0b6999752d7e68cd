// Writes the generated part of the seed corpora (README.md, "Fuzzing"): Plot3D
// grids, Q and function files of every layout family of fuzz/plot3d_files.hpp,
// small .vog grids and the files of a Loci output/ iteration, from the tests'
// fixtures. Usage: make_seeds CORPUS_DIR (writes CORPUS_DIR/<target>/...).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "fuzz/loci_files.hpp"
#include "fuzz/plot3d_files.hpp"
#include "support/cgns_structured_fixtures.hpp"

namespace {

namespace fs = std::filesystem;
using namespace dtraj;

void Put(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary | std::ios::trunc) << bytes;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds CORPUS_DIR\n");
    return 2;
  }
  const fs::path out = argv[1];
  const std::vector<fuzz::GridVariant> variants = fuzz::GridVariants();
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const fuzz::GridVariant& v = variants[i];
    const std::vector<StructuredBlock> blocks = fuzz::VariantBlocks(v);
    const std::string stem = std::string(v.file).substr(0, std::string(v.file).size() - 4);
    const std::string pick(1, static_cast<char>(i));
    Put(out / "fuzz_plot3d_grid", stem + ".xyz", test::WriteP3dGrid(blocks, v.format, v.iblank));
    Put(out / "fuzz_plot3d_q", stem + ".q", pick + test::WriteP3dQ(test::MakeQ(blocks, v.format.ndim), v.format));
    Put(out / "fuzz_plot3d_function", stem + ".f", pick + test::WriteP3dFunction(test::MakeF(blocks), v.format));
    if (v.format.encoding == Plot3dEncoding::kFortran) {  // OVERFLOW Q: Fortran only
      std::vector<Plot3dQBlock> q = test::MakeQ(blocks, v.format.ndim, 6);
      for (Plot3dQBlock& b : q) {
        b.gaminf = 1.4;
        b.beta_deg = 0;
        b.tinf_R = 518.7;
        b.overflow_fsmach = 0.5;
      }
      Put(out / "fuzz_plot3d_q", stem + "_overflow.q", pick + test::WriteP3dQ(q, v.format, true, 0));
    }
  }
  const fs::path tmp = fuzz::WorkDir();
  auto vog = [&](const std::string& name, const test::loci::VogContents& c) {
    const std::string path = (tmp / name).string();
    test::loci::WriteVogContents(path, c);
    Put(out / "fuzz_vog", name, Slurp(path));
  };
  vog("tet.vog", test::loci::MakeVogContents(test::loci::SingleTet()));
  vog("mixed.vog", test::loci::MakeVogContents(test::loci::MixedShapes(), {{1, "inlet"}, {2, "outlet"}, {7, "unused"}},
                                               {{"Main", 1, {{0, 5}}}, {"rest", 2, {{6, 10}}}}));
  test::loci::VogContents f32 = test::loci::MakeVogContents(test::loci::HexBox(2, 1, 1));
  f32.positions_float32 = true;
  f32.positions_zyx_order = true;
  vog("hex_f32.vog", f32);
  const std::vector<std::string>& files = fuzz::ValidLociOutput();
  for (std::size_t i = 0; i < files.size(); ++i) {
    Put(out / "fuzz_loci_output", fuzz::kOutputFiles[i], std::string(1, static_cast<char>(i)) + files[i]);
  }
  // CGNS: small structured files in both storages, with the knobs the reader turns
  auto cgns = [&](const std::string& name, test::CgStructured c) {
    const std::string path = (tmp / name).string();
    test::WriteCgStructured(path, c);
    Put(out / "fuzz_cgns", name, Slurp(path));
  };
  test::CgStructured c;
  c.zones[0].ni = 3, c.zones[0].nj = 2, c.zones[0].nk = 2;
  cgns("plain.cgns", c);
  test::CgStructured a = c;
  a.storage = CG_FILE_ADF;
  cgns("plain_adf.cgns", a);
  test::CgStructured t = c;
  t.snapshots = 2, t.move_dx_per_snapshot_m = 0.5, t.bcs = true, t.holes = true, t.iblank_field = true, t.rind = true;
  cgns("time_bc.cgns", t);
  test::CgStructured n = c;
  n.nondimensional = true, n.dimensional_reference = true, n.vars = test::CgVars::kConservative, n.imperial = false;
  cgns("nondim.cgns", n);
  return 0;
}
