// The environment, gravity and loads of a lane of bodies, as the System an
// integrator steps (kernel/integrators.hpp). One template for the scalar
// driver (V = double) and the batch engine (V = a SIMD lane type).
#pragma once

#include <limits>

#include "kernel/flow_field.hpp"
#include "kernel/rigid_body.hpp"
#include "kernel/stepper.hpp"

namespace dtraj {

struct SimulationModel;

// Everything that stays fixed while bodies fly: shared read-only by all threads.
struct SimulationModel {
  AeroTableSet tables;
  DynamicsSettings dynamics;
  Environment env;
  IntegratorSettings integrator;
  EndConditions end;
  Vec3d downrange_W{1, 0, 0};  // reference direction of downrange and cross-range (made horizontal)

  // unit horizontal axis of the cross-range: up x downrange
  Vec3d CrossRangeAxis() const;
};

template <class V>
class BodySystem {
 public:
  static constexpr int kWidth = LaneTraits<V>::kWidth;

  // `hints` holds kWidth field-search hints that persist between steps.
  BodySystem(const SimulationModel& model, const BodyParams<V>& body, FieldHint* hints)
      : model_(model), body_(body), hints_(hints) {}

  BodyState<V> Derivative(const V& t_s, const BodyState<V>& x) {
    AeroEval<V> e;
    return Evaluate(t_s, x, &e);
  }
  // Derivative plus the aero quantities (for history rows).
  BodyState<V> Evaluate(const V& t_s, const BodyState<V>& x, AeroEval<V>* e) {
    const LocalAir<V> air = AirAt(t_s, x.p_W());
    const BodyState<V> dx = Derivatives(model_.tables, model_.dynamics, body_, x, air, e);
    out_of_table_ = out_of_table_ || e->out_of_table;
    rate_clamped_ = rate_clamped_ || e->rate_clamped;
    return dx;
  }

  void ResetFlags() { out_of_table_ = rate_clamped_ = atmosphere_clamped_ = NoLanes<V>(); }
  MaskOf<V> OutOfTable() const { return out_of_table_; }
  MaskOf<V> RateClamped() const { return rate_clamped_; }
  MaskOf<V> AtmosphereClamped() const { return atmosphere_clamped_; }
  const Environment& environment() const { return model_.env; }

  // The largest step that keeps `steps_per_cell` steps in a cell of size cell_m.
  V StepLimit(const BodyState<V>& x, const V& cell_m, double steps_per_cell) const {
    const V speed = Norm(x.v_W());
    const V inf(std::numeric_limits<double>::infinity());
    const MaskOf<V> limited = (cell_m < inf) && (speed > V(0.0));
    return Select(limited, cell_m / (V(steps_per_cell) * Select(limited, speed, V(1.0))), inf);
  }
  // The CFD cell size at the point of the last evaluation (inf outside a field).
  V CellSize() const { return cell_size_m_; }

 private:
  LocalAir<V> AirAt(const V& t_s, const Vec3<V>& p_W) {
    const Environment& env = model_.env;
    const Ambient<V> amb = SampleAmbient(env, p_W);
    LocalAir<V> la{amb.air, amb.v_air_W, amb.w_air_W, GravityAt(env, p_W)};
    cell_size_m_ = amb.cell_size_m;
    atmosphere_clamped_ = atmosphere_clamped_ || amb.atmosphere_clamped;
    if (env.field) SampleField(t_s, p_W, &la);
    return la;
  }

  // A CFD field is sampled for the whole lane group through its batch
  // interface; lanes outside its domain keep the ambient values.
  void SampleField(const V& t_s, const Vec3<V>& p_W, LocalAir<V>* la) {
    double px[kWidth], py[kWidth], pz[kWidth], t[kWidth];
    StoreLanes(p_W.x, px);
    StoreLanes(p_W.y, py);
    StoreLanes(p_W.z, pz);
    StoreLanes(t_s, t);
    GasSample g[kWidth];
    bool inside[kWidth];
    model_.env.field->SampleLanes(kWidth, px, py, pz, t, hints_, g, inside);
    double rho[kWidth], p[kWidth], T[kWidth], a[kWidth], vx[kWidth], vy[kWidth], vz[kWidth], cell[kWidth];
    StoreLanes(la->air.rho, rho);
    StoreLanes(la->air.p, p);
    StoreLanes(la->air.T, T);
    StoreLanes(la->air.a, a);
    StoreLanes(la->v_air_W.x, vx);
    StoreLanes(la->v_air_W.y, vy);
    StoreLanes(la->v_air_W.z, vz);
    StoreLanes(cell_size_m_, cell);
    for (int i = 0; i < kWidth; ++i) {
      if (!inside[i]) continue;
      rho[i] = g[i].rho_kgpm3;
      p[i] = g[i].p_Pa;
      T[i] = g[i].T_K;
      a[i] = g[i].a_mps;
      vx[i] = g[i].v_air_W.x;
      vy[i] = g[i].v_air_W.y;
      vz[i] = g[i].v_air_W.z;
      cell[i] = g[i].cell_size_m;
    }
    la->air.rho = LoadLanes<V>(rho);
    la->air.p = LoadLanes<V>(p);
    la->air.T = LoadLanes<V>(T);
    la->air.a = LoadLanes<V>(a);
    la->v_air_W = {LoadLanes<V>(vx), LoadLanes<V>(vy), LoadLanes<V>(vz)};
    cell_size_m_ = LoadLanes<V>(cell);
  }

  const SimulationModel& model_;
  const BodyParams<V>& body_;
  FieldHint* hints_;
  V cell_size_m_ = V(std::numeric_limits<double>::infinity());
  MaskOf<V> out_of_table_ = NoLanes<V>(), rate_clamped_ = NoLanes<V>(), atmosphere_clamped_ = NoLanes<V>();
};

}  // namespace dtraj
