// A Plot3D solution for the free-stream check's user box (docs/field_formats.md §1.5):
// like a launch-pad solution, its outer faces are no free stream, but the
// flow inside is. Built in memory; tests write it with plot3d_fixture.hpp.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "io/plot3d_reader.hpp"

namespace dtraj::test {

// One nondimensional state, a-infinity scaling (gamma 1.4).
struct PadState {
  double q1, u, pstar;  // rho/rho_inf, V*_x, p*
};
inline constexpr PadState kPadFreeStream{1.0, 0.5, 1 / 1.4};  // M 0.5 along x
inline constexpr PadState kPadJet{0.3, 2.0, 1.0};             // light, fast, high pressure: a plume exit

// Standard 3D Q (or 2D: rho, rho u, rho v, e0) of `s` at point i.
inline void SetPadState(Plot3dQBlock* b, int ndim, std::size_t i, const PadState& s) {
  const std::size_t n = b->num_points();
  b->q[i] = s.q1;
  b->q[n + i] = s.q1 * s.u;
  b->q[2 * n + i] = 0;
  if (ndim == 3) b->q[3 * n + i] = 0;
  b->q[static_cast<std::size_t>(ndim + 1) * n + i] = s.pstar / 0.4 + 0.5 * s.q1 * s.u * s.u;
}

struct FreeStreamPad {
  std::vector<StructuredBlock> grid;
  std::vector<Plot3dQBlock> q;
};

// Block 0: 6 x 6 x 6 points at x, y, z = 0 .. 5 (grid units) with the jet on
// every outer-face point (152) around a free-stream interior (x, y, z = 1 .. 4,
// 64 points). Block 1: 4 x 4 x 4 points of free stream at x = -4 .. -1,
// y, z = 0 .. 3. The headers state M 0.5.
inline FreeStreamPad MakeFreeStreamPad() {
  FreeStreamPad pad;
  const int n[2] = {6, 4};
  const double x0[2] = {0, -4};
  for (int g = 0; g < 2; ++g) {
    StructuredBlock b;
    b.ni = b.nj = b.nk = n[g];
    Plot3dQBlock q;
    q.ni = q.nj = q.nk = n[g];
    q.fsmach = 0.5;
    q.nvar = 5;
    q.q.assign(5 * q.num_points(), 0.0);
    const int last = n[g] - 1;
    for (int k = 0; k < n[g]; ++k) {
      for (int j = 0; j < n[g]; ++j) {
        for (int i = 0; i < n[g]; ++i) {
          b.p_W.push_back({x0[g] + i, static_cast<double>(j), static_cast<double>(k)});
          const bool face = i == 0 || i == last || j == 0 || j == last || k == 0 || k == last;
          SetPadState(&q, 3, b.p_W.size() - 1, g == 0 && face ? kPadJet : kPadFreeStream);
        }
      }
    }
    pad.grid.push_back(std::move(b));
    pad.q.push_back(std::move(q));
  }
  return pad;
}

}  // namespace dtraj::test
