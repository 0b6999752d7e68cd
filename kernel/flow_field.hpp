// Interface to a gas-state field in the world frame (a CFD solution, or an
// analytic stand-in). Implementations live with their readers (io/,
// geometry/); the kernel only sees this interface. Thread-safe: Sample is
// const and keeps per-body search state in the caller's hint.
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernel/quat.hpp"

namespace dtraj {

// Per-body search state carried between calls: the last block and cell a body
// was found in, so that the next query starts its walk there. The result of
// a query depends on the point alone, never on the hint (the batch engine
// evaluates lanes at trial points the scalar path never visits, and both must
// agree bit for bit), so a hint only saves time.
struct FieldHint {
  std::int64_t block = -1;
  std::int64_t cell = -1;
  std::int32_t ijk[3] = {-1, -1, -1};  // structured: the cell's (i, j, k) when ijk[0] >= 0 (saves divisions)
};

struct GasSample {
  double rho_kgpm3 = 0;   // density [kg/m^3]
  double p_Pa = 0;        // pressure [Pa]
  double T_K = 0;         // temperature [K]
  double a_mps = 0;       // speed of sound [m/s]
  Vec3d v_air_W{0, 0, 0}; // gas velocity in W [m/s]
  double cell_size_m = 0; // local cell size, for the steps-per-cell limit [m]
};

// The gas states of a run of lanes, one array per quantity (the layout the
// batch integrator loads as vectors, and the transposed rows of a field's
// packed node values): quantity q of lane i is values[q * stride + i], in
// the order of Quantity, which is GasSample's. inside[i] says whether lane i
// lies in the field; the values of a lane outside are zeros.
struct GasLanes {
  enum Quantity : int { kRho, kP, kT, kA, kVx, kVy, kVz, kCellSize, kQuantities };
  double* values;  // kQuantities * stride
  int stride;      // at least the number of lanes
  bool* inside;

  double* row(int q) const { return values + static_cast<std::ptrdiff_t>(q) * stride; }
  double& at(int q, int lane) const { return row(q)[lane]; }
  // lane `lane` from a sample (inside) or zeros (outside)
  void Set(int lane, bool in, const GasSample& g) const {
    inside[lane] = in;
    const GasSample s = in ? g : GasSample{};
    const double v[kQuantities] = {s.rho_kgpm3, s.p_Pa, s.T_K, s.a_mps, s.v_air_W.x, s.v_air_W.y, s.v_air_W.z,
                                   s.cell_size_m};
    for (int q = 0; q < kQuantities; ++q) at(q, lane) = v[q];
  }
  GasSample Get(int lane) const {
    return {at(kRho, lane), at(kP, lane), at(kT, lane), at(kA, lane),
            {at(kVx, lane), at(kVy, lane), at(kVz, lane)}, at(kCellSize, lane)};
  }
};

class FlowField {
 public:
  virtual ~FlowField() = default;
  // Gas state at p_W and time t. Returns false outside the field's domain
  // (the case's ambient model then applies); `hint` may be updated.
  virtual bool Sample(const Vec3d& p_W, double t_s, FieldHint* hint, GasSample* out) const = 0;

  // The batch interface: n lanes of a tile at once, each with its own hint;
  // lane i of `out` is what Sample gives for lane i, bit for bit. One
  // virtual call per tile evaluation; implementations override it with a
  // loop that is not dispatched per lane.
  virtual void SampleLanes(int n, const double* x_W, const double* y_W, const double* z_W, const double* t_s,
                           FieldHint* hints, const GasLanes& out) const {
    for (int i = 0; i < n; ++i) SampleInto({x_W[i], y_W[i], z_W[i]}, t_s[i], &hints[i], out, i);
  }

 protected:
  // Sample into lane `lane` of a batch (the batch paths' lanes that take the one-point way).
  void SampleInto(const Vec3d& p_W, double t_s, FieldHint* hint, const GasLanes& out, int lane) const {
    GasSample g;
    const bool in = Sample(p_W, t_s, hint, &g);
    out.Set(lane, in, g);
  }
};

}  // namespace dtraj
