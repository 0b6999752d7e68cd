// Dimensional gas state at the nodes of a CFD grid, one snapshot in time.
// Readers (io/plot3d_*, io/loci_*) produce it; the fields in geometry/ pack
// it for interpolation. Structure of arrays, node order of the grid.
#pragma once

#include <cstddef>
#include <vector>

namespace dtraj {

struct NodalGas {
  std::vector<double> rho_kgpm3;  // density [kg/m^3]
  std::vector<double> p_Pa;       // absolute static pressure [Pa]
  std::vector<double> T_K;        // static temperature [K]
  std::vector<double> a_mps;      // speed of sound [m/s]
  std::vector<double> vx_mps, vy_mps, vz_mps;  // gas velocity in the grid frame W [m/s]

  std::size_t size() const { return rho_kgpm3.size(); }
  void Resize(std::size_t n) {
    for (auto* v : {&rho_kgpm3, &p_Pa, &T_K, &a_mps, &vx_mps, &vy_mps, &vz_mps}) v->assign(n, 0.0);
  }
};

}  // namespace dtraj
