// The grids the Plot3D solution targets (fuzz_plot3d_q, fuzz_plot3d_function,
// fuzz_plot3d_meta) read their input against: one per layout family, written
// by the tests' Plot3D fixture (tests/support/plot3d_fixture.hpp). The first
// input byte picks the grid (modulo the count), the rest is the file.
#pragma once

#include <string>
#include <vector>

#include "fuzz/fuzz_support.hpp"
#include "io/plot3d_reader.hpp"
#include "support/plot3d_fixture.hpp"

namespace dtraj::fuzz {

struct GridVariant {
  const char* file;  // name in WorkDir()
  test::P3dFormat format;
  bool iblank = false;
};

inline std::vector<GridVariant> GridVariants() {
  using test::P3dFormat;
  P3dFormat fortran;  // little-endian, 4-byte markers, multi, 3D, float32
  P3dFormat c_big;
  c_big.encoding = Plot3dEncoding::kC;
  c_big.order = ByteOrder::kBig;
  c_big.multi = false;
  c_big.real_bytes = 8;
  P3dFormat ascii;
  ascii.encoding = Plot3dEncoding::kAscii;
  ascii.repeats = true;
  P3dFormat c_2d;
  c_2d.encoding = Plot3dEncoding::kC;
  c_2d.ndim = 2;
  c_2d.real_bytes = 8;
  P3dFormat planes8;  // 8-byte markers, big-endian, PLANES, iblank
  planes8.order = ByteOrder::kBig;
  planes8.marker_bytes = 8;
  planes8.planes = true;
  P3dFormat sub;  // sub-records of 40 bytes
  sub.max_subrecord = 40;
  sub.real_bytes = 8;
  return {{"fortran.xyz", fortran, false}, {"c_big.xyz", c_big, false}, {"ascii.xyz", ascii, false},
          {"c_2d.xyz", c_2d, false},       {"planes8.xyz", planes8, true}, {"sub.xyz", sub, true}};
}

inline std::vector<StructuredBlock> VariantBlocks(const GridVariant& v) {
  return test::MakeBlocks(v.format.ndim, v.iblank, v.format.multi);
}

// Writes every variant's grid into WorkDir() and reads it back (once).
inline const std::vector<Plot3dGrid>& Grids() {
  static const std::vector<Plot3dGrid> grids = [] {
    std::vector<Plot3dGrid> out;
    for (const GridVariant& v : GridVariants()) {
      out.push_back(ReadPlot3dGrid(WriteWorkFile(v.file, test::WriteP3dGrid(VariantBlocks(v), v.format, v.iblank))));
    }
    return out;
  }();
  return grids;
}

// Also writes a Q file and a function file for every variant's grid
// (fortran.xyz -> fortran.q, fortran.f), so a .p3d meta file can name them.
inline void WriteVariantSolutions() {
  static const bool done = [] {
    for (const GridVariant& v : GridVariants()) {
      const std::vector<StructuredBlock> blocks = VariantBlocks(v);
      const std::string stem = std::string(v.file).substr(0, std::string(v.file).size() - 4);
      WriteWorkFile(stem + ".q", test::WriteP3dQ(test::MakeQ(blocks, v.format.ndim), v.format));
      WriteWorkFile(stem + ".f", test::WriteP3dFunction(test::MakeF(blocks), v.format));
    }
    return true;
  }();
  (void)done;
}

// A free stream for ConvertQ and the sanity checks.
inline ReferenceState FuzzReference() {
  ReferenceState ref;
  ref.p_inf_Pa = 101325;
  ref.T_inf_K = 288.15;
  ref.mach_inf = 0.5;
  return ref;
}

}  // namespace dtraj::fuzz
