// Ambient environment without CFD: atmosphere, wind and gravity models, all
// lane-generic (docs/physics.md §3-5). A CFD field, where the case has one,
// overrides the ambient air inside its domain (kernel/flow_field.hpp).
// With the optional Earth model (kernel/earth.hpp, Environment::earth on),
// altitude is the geodetic height, gravity is the model's gravitation, and W
// rotates with the Earth (the rotating-frame terms are in kernel/rigid_body.hpp).
#pragma once

#include <limits>
#include <memory>
#include <vector>

#include "kernel/atmosphere_us76_table.hpp"
#include "kernel/earth.hpp"
#include "kernel/euler.hpp"
#include "kernel/interp.hpp"
#include "kernel/quat.hpp"
#include "kernel/wind_power_law.hpp"

namespace dtraj {

class FlowField;
class SurfaceScene;

enum class AtmosphereKind { kUniform, kUs76 };
enum class WindKind { kNone, kConstant, kPowerLaw, kLinearShear, kTable };
// The axes the wind vectors are given in: W, or the local north-east-down
// frame at each point (Earth model only; with the flat Earth they are W).
enum class WindFrame { kWorld, kNed };
enum class GravityKind { kConstant, kInverseSquare };

struct UniformAir {
  double rho_kgpm3 = 1.225;
  double p_Pa = 101325.0;
  double T_K = 288.15;
  double a_mps = 340.29398744;  // US76 sea level
  double mu_Pas = 1.7894e-5;
};

// Wind profiles as functions of the altitude h above the datum, h_s = h -
// surface_altitude_m the height above the surface:
//   constant:     v = v_ref_W
//   power law:    v = v_ref_W (max(h_s, 0)/ref_height_m)^exponent   (boundary layer)
//   linear shear: v = v_ref_W + shear_W (h_s - ref_height_m)
//   table:        linear in h between rows, held constant beyond the ends
// The vectors (v_ref_W, shear_W, the table's) are in W, or in local NED
// (components north, east, down) when frame is kNed and the Earth model is on;
// the names keep _W either way. The power law is evaluated from a table
// (kernel/wind_power_law.hpp) that PrepareWind builds once the fields are
// set; without it, or for fields changed since, from its formula.
struct WindModel {
  WindKind kind = WindKind::kNone;
  WindFrame frame = WindFrame::kWorld;
  Vec3d v_ref_W{0, 0, 0};     // [m/s]
  double ref_height_m = 10.0; // [m]
  double exponent = 1.0 / 7.0;
  double surface_altitude_m = 0.0;  // [m]
  Vec3d shear_W{0, 0, 0};     // dv/dh [1/s]
  std::vector<double> table_h_m;  // increasing altitudes [m]
  std::vector<double> table_vx_W, table_vy_W, table_vz_W;  // [m/s]
  std::shared_ptr<const PowerLawTable> power_law;  // built by PrepareWind (shared, read-only)
};

// Builds what the wind model evaluates from (the power law's table); set-up
// code, to be called once the fields are final (BuildModel does).
inline void PrepareWind(WindModel& w) {
  w.power_law = w.kind == WindKind::kPowerLaw ? MakePowerLawTable(w.exponent, w.ref_height_m) : nullptr;
}

struct GravityModel {
  GravityKind kind = GravityKind::kConstant;
  Vec3d g_W{0, 0, -kStandardGravity};  // at altitude 0 for inverse-square [m/s^2]
  double r0_m = 6356766.0;  // Earth radius of the inverse-square law (US76 r0) [m]
};

struct Environment {
  AtmosphereKind atmosphere = AtmosphereKind::kUs76;
  UniformAir uniform;
  WindModel wind;
  GravityModel gravity;            // flat Earth only (ignored when earth.on)
  double origin_altitude_m = 0.0;  // altitude of the world origin [m] (flat Earth only; else the anchor height)
  EarthModel earth;                // default: flat (off); build with MakeEarthModel
  const FlowField* field = nullptr;  // optional CFD field (not owned)
  const SurfaceScene* surfaces = nullptr;  // optional facility surfaces (not owned)

  // unit vector opposite to gravity; +z_W when there is no gravity. With the
  // Earth model: z_W, the geodetic up at the anchor.
  Vec3d up_W() const {
    if (earth.on) return {0.0, 0.0, 1.0};
    const double g = Norm(gravity.g_W);
    return g > 0.0 ? (-1.0 / g) * gravity.g_W : Vec3d{0.0, 0.0, 1.0};
  }
};

template <class V>
struct Ambient {
  AirState<V> air;
  Vec3<V> v_air_W;     // air velocity [m/s]
  V cell_size_m;       // infinity without a CFD field
  MaskOf<V> atmosphere_clamped;  // altitude outside the atmosphere model's range
};

// altitude of p_W above the datum [m]: flat Earth, along up_W (env.up_W(),
// which a caller evaluating many points computes once: its square root and
// division are scalar work on the divider the lanes need) from the origin's
// altitude; with the Earth model, the geodetic height
template <class V>
DTRAJ_HD V Altitude(const Environment& env, const Vec3<V>& p_W, const Vec3d& up_W) {
  if (env.earth.on) return GeodeticPointFromWorld(env.earth, p_W).h_m;
  return V(env.origin_altitude_m) + Dot(p_W, Splat<V>(up_W));
}
template <class V>
DTRAJ_HD V Altitude(const Environment& env, const Vec3<V>& p_W) {
  return Altitude(env, p_W, env.up_W());
}

template <class V>
DTRAJ_HD Vec3<V> WindAt(const WindModel& w, const V& h_m) {
  const Vec3<V> v_ref = Splat<V>(w.v_ref_W);
  const V hs = h_m - V(w.surface_altitude_m);
  switch (w.kind) {
    case WindKind::kNone: return {V(0.0), V(0.0), V(0.0)};
    case WindKind::kConstant: return v_ref;
    case WindKind::kPowerLaw:  // 0 at and below the surface
      return PowerLawFactor(w.power_law.get(), w.exponent, w.ref_height_m, hs) * v_ref;
    case WindKind::kLinearShear: return v_ref + (hs - V(w.ref_height_m)) * Splat<V>(w.shear_W);
    case WindKind::kTable: {
      // one profile for every lane: shared ordinates
      const Interval<V> iv = Locate(w.table_h_m.data(), V(0.0), V(double(w.table_h_m.size())), h_m, 0.0, V(0.0),
                                    nullptr, V(-1.0), true);
      auto lerp = [&](const std::vector<double>& f) {
        const V f0 = Gather(f.data(), ToIndex(iv.i));
        const V f1 = Gather(f.data(), ToIndex(Min(iv.i + V(1.0), V(double(f.size() - 1)))));
        return (V(1.0) - iv.w) * f0 + iv.w * f1;
      };
      return {lerp(w.table_vx_W), lerp(w.table_vy_W), lerp(w.table_vz_W)};
    }
  }
  return {V(0.0), V(0.0), V(0.0)};
}

// The ambient air (atmosphere and wind, wind vectors as the model gives them)
// at altitude h.
template <class V>
DTRAJ_HD Ambient<V> AmbientAtAltitude(const Environment& env, const V& h) {
  MaskOf<V> clamped = NoLanes<V>();
  const UniformAir& u = env.uniform;
  // one expression for the air (GCC copies a struct of vectors assigned in
  // branches through memory, in 8-byte pieces)
  const AirState<V> air = env.atmosphere == AtmosphereKind::kUs76
                              ? Us76(h, &clamped)
                              : AirState<V>{V(u.rho_kgpm3), V(u.p_Pa), V(u.T_K), V(u.a_mps), V(u.mu_Pas)};
  return {air, WindAt(env.wind, h), V(std::numeric_limits<double>::infinity()), clamped};
}

// The ambient air at p_W; with the Earth model, at its geodetic height, and
// NED wind vectors turned into W at the point. up_W: env.up_W().
template <class V>
DTRAJ_HD Ambient<V> SampleAmbient(const Environment& env, const Vec3<V>& p_W, const Vec3d& up_W) {
  if (env.earth.on) {
    // one geodetic solution for the altitude and the NED axes of the wind
    const GeodeticPoint<V> g = GeodeticPointFromWorld(env.earth, p_W);
    Ambient<V> out = AmbientAtAltitude<V>(env, g.h_m);
    if (env.wind.frame == WindFrame::kNed && env.wind.kind != WindKind::kNone)
      out.v_air_W = NedAxesW(env.earth, g) * out.v_air_W;
    return out;
  }
  return AmbientAtAltitude<V>(env, Altitude(env, p_W, up_W));
}
template <class V>
DTRAJ_HD Ambient<V> SampleAmbient(const Environment& env, const Vec3<V>& p_W) {
  return SampleAmbient(env, p_W, env.up_W());
}

// Gravity at p_W: constant, or scaled by (r0/(r0 + h))^2 with the altitude.
// With the Earth model: its gravitation (inverse-square or J2; the
// centrifugal term is a rotating-frame term, kernel/rigid_body.hpp).
template <class V>
DTRAJ_HD Vec3<V> GravityAt(const Environment& env, const Vec3<V>& p_W, const Vec3d& up_W) {
  if (env.earth.on) return EarthGravitationW(env.earth, p_W);
  const Vec3<V> g0 = Splat<V>(env.gravity.g_W);
  if (env.gravity.kind == GravityKind::kConstant) return g0;
  const V r0(env.gravity.r0_m);
  const V ratio = r0 / (r0 + Altitude(env, p_W, up_W));
  return (ratio * ratio) * g0;
}
template <class V>
DTRAJ_HD Vec3<V> GravityAt(const Environment& env, const Vec3<V>& p_W) {
  return GravityAt(env, p_W, env.up_W());
}

// q_WL: the level frame L of docs/conventions.md §2 at p_W (for Euler angles): from
// the gravity vector on the flat Earth (the same everywhere), local geodetic
// NED with the Earth model. Set-up and output code only.
inline Quatd LevelFrameAt(const Environment& env, const Vec3d& p_W) {
  return env.earth.on ? NedFrameAt(env.earth, p_W) : LevelFrameFromGravity(env.gravity.g_W);
}

}  // namespace dtraj
