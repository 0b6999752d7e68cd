// The Loci output/ directory the fuzz_loci_output target reads: one valid
// iteration of an 8-node hex (tests/support/loci_fixture.hpp) in
// WorkDir()/output. Byte 0 of an input picks one of kOutputFiles, the rest
// replaces that file's bytes for one read.
#pragma once

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_support.hpp"
#include "io/loci_reader.hpp"
#include "support/loci_fixture.hpp"

namespace dtraj::fuzz {

inline constexpr const char* kLociCase = "c";
inline constexpr const char* kLociIteration = "10";
inline constexpr const char* kOutputFiles[] = {"r_sca",        "t_sca",    "pg_sca",      "a_sca",
                                               "v_vec",        "Pambient_par", "timestep_txt", "grid_pos",
                                               "grid_iblank",  "topo_file", "extra_sca"};
inline constexpr std::size_t kNumOutputFiles = sizeof(kOutputFiles) / sizeof(kOutputFiles[0]);

inline std::string LociOutputDir() { return (WorkDir() / "output").string(); }

inline std::string LociOutputFile(std::size_t which) {
  return test::loci::LociOutputPath(LociOutputDir(), kOutputFiles[which], kLociIteration, kLociCase);
}

// Writes the valid iteration (once) and returns each file's bytes, in kOutputFiles order.
inline const std::vector<std::string>& ValidLociOutput() {
  static const std::vector<std::string> files = [] {
    const PolyMesh m = test::loci::HexBox(1, 1, 1);
    test::loci::LociOutputOptions o;
    o.grid_pos = m.p_W;
    o.iblank = {0, 0, 1, 1, 2, 2, 1, 0};
    o.extra_scalars = {"extra"};
    test::loci::WriteLociOutput(LociOutputDir(), kLociCase, kLociIteration, test::loci::LinearGas(m), 101325.0, 0.25, o);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < kNumOutputFiles; ++i) {
      std::ifstream in(LociOutputFile(i), std::ios::binary);
      out.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    return out;
  }();
  return files;
}

// The grid of those solutions (for the field-info text), written and read once.
inline const VogGrid& LociGrid() {
  static const VogGrid grid = [] {
    const std::string path = (WorkDir() / "c.vog").string();
    test::loci::WriteVog(path, test::loci::HexBox(1, 1, 1));
    return ReadVog(path);
  }();
  return grid;
}

}  // namespace dtraj::fuzz
