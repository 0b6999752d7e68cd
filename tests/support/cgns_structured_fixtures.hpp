// Structured CGNS fixtures (written with the CGNS library): Cartesian zones
// carrying an analytic gas state, with the knobs the reader's tests turn
// (variables, units, nondimensional data, rind, time series, moving grids,
// blanking, boundary patches, storage).
#pragma once

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "kernel/quat.hpp"
#include "support/cgns_write.hpp"

namespace dtraj::test {

constexpr double kCgGamma = 1.4, kCgR = 287.05;

// The analytic gas: linear in x, y, z and t (density, velocity, pressure);
// T and a follow from the ideal gas.
struct CgGas {
  double rho, vx, vy, vz, p;
  double T() const { return p / (rho * kCgR); }
  double a() const { return std::sqrt(kCgGamma * p / rho); }
};
inline CgGas LinearGas(const Vec3d& p, double t = 0) {
  return {1.2 + 0.01 * p.x - 0.005 * p.y + 0.002 * p.z + 0.001 * t, 10 + p.x + t, -2 + 0.5 * p.y, 3 * p.z - 1,
          1.0e5 + 100 * p.x + 50 * p.y - 20 * p.z + 10 * t};
}

struct CgZone {
  std::string name = "Zone1";
  int ni = 4, nj = 3, nk = 3;
  Vec3d origin_m{0, 0, 0};
  double h_m = 1.0;
  Vec3d Node(int i, int j, int k) const { return origin_m + Vec3d{i * h_m, j * h_m, k * h_m}; }
};

enum class CgVars { kPrimitive, kConservative, kEnergyOnly };

struct CgStructured {
  int storage = CG_FILE_HDF5;
  int cell_dim = 3;                     // 2: a 2D base (CellDimension 2, PhysicalDimension 2)
  std::vector<CgZone> zones{CgZone{}};
  CgVars vars = CgVars::kPrimitive;
  bool rind = false;                    // one rind plane on every side of coordinates and solutions
  int snapshots = 1;                    // > 1: BaseIterativeData + ZoneIterativeData pointers
  bool pointers = true;                 //   with FlowSolutionPointers (else only as many solutions as steps)
  double move_dx_per_snapshot_m = 0;    // != 0: GridCoordinates per snapshot, shifted in x
  double stretch_per_snapshot = 0;      //   and x scaled by 1 + this per snapshot (a grid that deforms)
  bool imperial = false;                // slug, foot, Rankine units (the base's DimensionalUnits)
  bool nondimensional = false;          // NormalizedByUnknownDimensional with a ReferenceState
  bool dimensional_reference = false;   //   the ReferenceState dimensional (solution = value / reference)
  double rho_inf = 1.2, a_inf = 340.0;  //   the free stream the data is normalised by
  double mach = 0.1;                    //   the ReferenceState's Mach
  bool iblank_field = false;            // an Iblank field: node (0,0,0) of each zone is a hole
  bool holes = false;                   // OversetHoles: node (1,1,1) by PointList
  bool bcs = false;                     // a wall patch on k = 1 (Vertex PointRange, family "Pad") and an i-max FaceCenter patch
  bool cell_centred = false;            // the solution at CellCenter instead of Vertex
  bool extra_cell_solution = false;     // plus a CellCenter solution (ignored with a warning)
  bool nan_at_node0 = false;            // density NaN at the first node
};

// One zone's node values of a quantity (with rind planes when `rind`).
template <class F>
std::vector<double> CgNodeValues(const CgZone& z, int cell_dim, bool rind, F f) {
  const int r = rind ? 1 : 0;
  const int nk = cell_dim == 2 ? 1 : z.nk, rk = cell_dim == 2 ? 0 : r;
  std::vector<double> v;
  for (int k = -rk; k < nk + rk; ++k)
    for (int j = -r; j < z.nj + r; ++j)
      for (int i = -r; i < z.ni + r; ++i) v.push_back(f(z.Node(i, j, cell_dim == 2 ? 0 : k)));
  return v;
}

inline void WriteCgStructured(const std::string& path, const CgStructured& s) {
  CgnsWriter w(path, s.storage);
  const int fn = w.fn();
  int B = 0;
  CgOk(cg_base_write(fn, "Base", s.cell_dim, s.cell_dim, &B));
  const double L = s.imperial ? 0.3048 : 1.0, M = s.imperial ? 14.593902937206364 : 1.0, Th = s.imperial ? 5.0 / 9.0 : 1.0;
  CgOk(cg_goto(fn, B, "end"));
  if (s.imperial) {
    CgOk(cg_dataclass_write(CGNS_ENUMV(Dimensional)));
    CgOk(cg_units_write(CGNS_ENUMV(Slug), CGNS_ENUMV(Foot), CGNS_ENUMV(Second), CGNS_ENUMV(Rankine), CGNS_ENUMV(Degree)));
  } else if (s.nondimensional) {
    CgOk(cg_dataclass_write(CGNS_ENUMV(NormalizedByUnknownDimensional)));
  } else {
    CgOk(cg_dataclass_write(CGNS_ENUMV(Dimensional)));
    CgOk(cg_units_write(CGNS_ENUMV(Kilogram), CGNS_ENUMV(Meter), CGNS_ENUMV(Second), CGNS_ENUMV(Kelvin), CGNS_ENUMV(Radian)));
  }
  if (s.nondimensional) {
    CgOk(cg_state_write("free stream"));
    CgOk(cg_goto(fn, B, "ReferenceState_t", 1, "end"));
    const cgsize_t one = 1;
    const double rho = s.dimensional_reference ? s.rho_inf : 1.0, a = s.dimensional_reference ? s.a_inf : 1.0, mach = s.mach;
    CgOk(cg_array_write("Density", CGNS_ENUMV(RealDouble), 1, &one, &rho));
    CgOk(cg_array_write("VelocitySound", CGNS_ENUMV(RealDouble), 1, &one, &a));
    CgOk(cg_array_write("Mach", CGNS_ENUMV(RealDouble), 1, &one, &mach));
    if (s.dimensional_reference) {
      CgOk(cg_dataclass_write(CGNS_ENUMV(Dimensional)));
      CgOk(cg_units_write(CGNS_ENUMV(Kilogram), CGNS_ENUMV(Meter), CGNS_ENUMV(Second), CGNS_ENUMV(Kelvin), CGNS_ENUMV(Radian)));
    }
  }
  std::vector<double> times;
  for (int t = 0; t < s.snapshots; ++t) times.push_back(0.5 * t);
  if (s.snapshots > 1) {
    CgOk(cg_biter_write(fn, B, "TimeIterValues", s.snapshots));
    CgOk(cg_goto(fn, B, "BaseIterativeData_t", 1, "end"));
    const cgsize_t n = s.snapshots;
    CgOk(cg_array_write("TimeValues", CGNS_ENUMV(RealDouble), 1, &n, times.data()));
  }
  for (const CgZone& z : s.zones) {
    const int nk = s.cell_dim == 2 ? 1 : z.nk;
    cgsize_t size[9] = {};
    if (s.cell_dim == 3) {
      const cgsize_t v[9] = {z.ni, z.nj, z.nk, z.ni - 1, z.nj - 1, z.nk - 1, 0, 0, 0};
      std::memcpy(size, v, sizeof v);
    } else {
      const cgsize_t v[6] = {z.ni, z.nj, z.ni - 1, z.nj - 1, 0, 0};
      std::memcpy(size, v, sizeof v);
    }
    int Z = 0;
    CgOk(cg_zone_write(fn, B, z.name.c_str(), size, CGNS_ENUMV(Structured), &Z));
    const int rind[6] = {1, 1, 1, 1, s.cell_dim == 3 ? 1 : 0, s.cell_dim == 3 ? 1 : 0};
    auto write_grid = [&](const char* gname, double dx, double sx = 1.0) {
      int G = 0, C = 0;
      CgOk(cg_grid_write(fn, B, Z, gname, &G));
      if (s.rind) {
        CgOk(cg_goto(fn, B, "Zone_t", Z, "GridCoordinates_t", G, "end"));
        CgOk(cg_rind_write(rind));
      }
      const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
      for (int c = 0; c < s.cell_dim; ++c) {
        const std::vector<double> x = CgNodeValues(z, s.cell_dim, s.rind, [&](const Vec3d& p) {
          return (c == 0 ? p.x * sx + dx : c == 1 ? p.y : p.z) / L;
        });
        if (std::string(gname) == "GridCoordinates") {
          CgOk(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), names[c], x.data(), &C));
        } else {
          CgOk(cg_goto(fn, B, "Zone_t", Z, "GridCoordinates_t", G, "end"));
          cgsize_t dims[3] = {z.ni + (s.rind ? 2 : 0), z.nj + (s.rind ? 2 : 0), nk + (s.rind && s.cell_dim == 3 ? 2 : 0)};
          CgOk(cg_array_write(names[c], CGNS_ENUMV(RealDouble), s.cell_dim, dims, x.data()));
        }
      }
    };
    write_grid("GridCoordinates", 0);
    std::vector<std::string> sol_names, grid_names;
    for (int t = 0; t < s.snapshots; ++t) {
      const std::string sname = s.snapshots == 1 ? "FlowSolution" : "FlowSolution" + std::to_string(t + 1);
      sol_names.push_back(sname);
      int S = 0, F = 0;
      CgOk(cg_sol_write(fn, B, Z, sname.c_str(), s.cell_centred ? CGNS_ENUMV(CellCenter) : CGNS_ENUMV(Vertex), &S));
      if (s.rind) {
        CgOk(cg_goto(fn, B, "Zone_t", Z, "FlowSolution_t", S, "end"));
        CgOk(cg_rind_write(rind));
      }
      const double tt = times[static_cast<std::size_t>(t)];
      const double rs = s.nondimensional ? 1 / s.rho_inf : 1, vs = s.nondimensional ? 1 / s.a_inf : 1;
      const double ps = s.nondimensional ? rs * vs * vs : 1;
      auto field = [&](const char* name, auto f) {
        std::vector<double> v = CgNodeValues(z, s.cell_dim, s.rind, [&](const Vec3d& p) { return f(LinearGas(p, tt)); });
        if (s.nan_at_node0 && std::string(name) == "Density") v[s.rind ? static_cast<std::size_t>(z.ni + 3) : 0] = std::nan("");
        if (s.cell_centred) v.resize(static_cast<std::size_t>((z.ni - 1) * (z.nj - 1) * (nk > 1 ? nk - 1 : 1)));
        CgOk(cg_field_write(fn, B, Z, S, CGNS_ENUMV(RealDouble), name, v.data(), &F));
      };
      const double rho_f = M / (L * L * L), v_f = L, p_f = M / L, T_f = Th;  // SI per file unit
      field("Density", [&](const CgGas& g) { return g.rho / rho_f * rs; });
      if (s.vars == CgVars::kPrimitive) {
        field("VelocityX", [&](const CgGas& g) { return g.vx / v_f * vs; });
        field("VelocityY", [&](const CgGas& g) { return g.vy / v_f * vs; });
        if (s.cell_dim == 3) field("VelocityZ", [&](const CgGas& g) { return g.vz / v_f * vs; });
        field("Pressure", [&](const CgGas& g) { return g.p / p_f * ps; });
        if (!s.nondimensional) {
          field("Temperature", [&](const CgGas& g) { return g.T() / T_f; });
          field("SpeedOfSound", [&](const CgGas& g) { return g.a() / v_f; });
        }
      } else {
        const bool z3 = s.cell_dim == 3;
        field("MomentumX", [&](const CgGas& g) { return g.rho * g.vx / (rho_f * v_f) * rs * vs; });
        field("MomentumY", [&](const CgGas& g) { return g.rho * g.vy / (rho_f * v_f) * rs * vs; });
        if (z3) field("MomentumZ", [&](const CgGas& g) { return g.rho * g.vz / (rho_f * v_f) * rs * vs; });
        field("EnergyStagnationDensity", [&](const CgGas& g) {
          const double v2 = g.vx * g.vx + g.vy * g.vy + (z3 ? g.vz * g.vz : 0);
          return (g.p / (kCgGamma - 1) + 0.5 * g.rho * v2) / p_f * ps;
        });
      }
      if (s.iblank_field) {
        std::vector<double> ib = CgNodeValues(z, s.cell_dim, s.rind, [](const Vec3d&) { return 1.0; });
        ib[s.rind ? static_cast<std::size_t>(z.ni + 3) : 0] = 0;
        CgOk(cg_field_write(fn, B, Z, S, CGNS_ENUMV(RealDouble), "Iblank", ib.data(), &F));
      }
      if (s.move_dx_per_snapshot_m != 0) {
        const std::string gname = t == 0 ? "GridCoordinates" : "GridCoordinates" + std::to_string(t + 1);
        if (t > 0) write_grid(gname.c_str(), s.move_dx_per_snapshot_m * t, 1 + s.stretch_per_snapshot * t);
        grid_names.push_back(gname);
      }
    }
    if (s.extra_cell_solution) {
      int S = 0, F = 0;
      CgOk(cg_sol_write(fn, B, Z, "CellData", CGNS_ENUMV(CellCenter), &S));
      std::vector<double> v(static_cast<std::size_t>((z.ni - 1) * (z.nj - 1) * (nk > 1 ? nk - 1 : 1)), 1.0);
      CgOk(cg_field_write(fn, B, Z, S, CGNS_ENUMV(RealDouble), "Density", v.data(), &F));
    }
    if (s.snapshots > 1 && s.pointers) {
      CgOk(cg_ziter_write(fn, B, Z, "ZoneIterativeData"));
      CgOk(cg_goto(fn, B, "Zone_t", Z, "ZoneIterativeData_t", 1, "end"));
      auto write_names = [&](const char* what, const std::vector<std::string>& names) {
        std::string buf(32 * names.size(), ' ');
        for (std::size_t k = 0; k < names.size(); ++k) buf.replace(32 * k, names[k].size(), names[k]);
        const cgsize_t dims[2] = {32, static_cast<cgsize_t>(names.size())};
        CgOk(cg_array_write(what, CGNS_ENUMV(Character), 2, dims, buf.data()));
      };
      write_names("FlowSolutionPointers", sol_names);
      if (!grid_names.empty()) write_names("GridCoordinatesPointers", grid_names);
    }
    if (s.holes) {
      int I = 0;
      const cgsize_t pt[3] = {2, 2, 2};
      CgOk(cg_hole_write(fn, B, Z, "Hole", CGNS_ENUMV(Vertex), CGNS_ENUMV(PointList), 1, 1, pt, &I));
    }
    if (s.bcs) {
      int BC = 0;
      const cgsize_t range[6] = {1, 1, 1, z.ni, z.nj, 1};
      CgOk(cg_boco_write(fn, B, Z, "ground", CGNS_ENUMV(FamilySpecified), CGNS_ENUMV(PointRange), 2, range, &BC));
      CgOk(cg_goto(fn, B, "Zone_t", Z, "ZoneBC_t", 1, "BC_t", BC, "end"));
      CgOk(cg_famname_write("Pad"));
      // i = ni faces by face index: j 1..nj-1, k 1..nk-1
      const cgsize_t frange[6] = {z.ni, 1, 1, z.ni, z.nj - 1, z.nk - 1};
      CgOk(cg_boco_write(fn, B, Z, "outflow", CGNS_ENUMV(BCOutflow), CGNS_ENUMV(PointRange), 2, frange, &BC));
      CgOk(cg_boco_gridlocation_write(fn, B, Z, BC, CGNS_ENUMV(IFaceCenter)));
    }
  }
}

// Adds a vertex solution "Flow" of the linear gas (and an Iblank blanking node 0
// when asked) to zone 1 of base 1 of an HDF5 file (any zone kind).
inline void AddLinearCgSolution(const std::string& path, bool iblank = false) {
  std::vector<Vec3d> p;
  {
    CgnsWriter r(path, CG_FILE_HDF5, CG_MODE_READ);
    char name[33] = {};
    cgsize_t size[3] = {};
    CgOk(cg_zone_read(r.fn(), 1, 1, name, size));
    std::vector<double> xyz[3];
    cgsize_t lo = 1, hi = size[0];
    const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    for (int c = 0; c < 3; ++c) {
      xyz[c].resize(static_cast<std::size_t>(size[0]));
      CgOk(cg_coord_read(r.fn(), 1, 1, names[c], CGNS_ENUMV(RealDouble), &lo, &hi, xyz[c].data()));
    }
    for (std::size_t i = 0; i < xyz[0].size(); ++i) p.push_back({xyz[0][i], xyz[1][i], xyz[2][i]});
  }
  CgnsWriter w(path, CG_FILE_HDF5, CG_MODE_MODIFY);
  int S = 0, F = 0;
  CgOk(cg_sol_write(w.fn(), 1, 1, "Flow", CGNS_ENUMV(Vertex), &S));
  auto field = [&](const char* name, auto f) {
    std::vector<double> v;
    for (const Vec3d& q : p) v.push_back(f(LinearGas(q)));
    CgOk(cg_field_write(w.fn(), 1, 1, S, CGNS_ENUMV(RealDouble), name, v.data(), &F));
  };
  field("Density", [](const CgGas& g) { return g.rho; });
  field("VelocityX", [](const CgGas& g) { return g.vx; });
  field("VelocityY", [](const CgGas& g) { return g.vy; });
  field("VelocityZ", [](const CgGas& g) { return g.vz; });
  field("Pressure", [](const CgGas& g) { return g.p; });
  if (iblank) {
    std::vector<double> ib(p.size(), 1.0);
    ib[0] = 0;
    CgOk(cg_field_write(w.fn(), 1, 1, S, CGNS_ENUMV(RealDouble), "Iblank", ib.data(), &F));
  }
}

}  // namespace dtraj::test
