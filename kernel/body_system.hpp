// The environment, gravity and loads of a lane of bodies, as the System an
// integrator steps (kernel/integrators.hpp). One template for the scalar
// driver (V = double) and the batch engine (V = a SIMD lane type).
#pragma once

#include <limits>

#include "kernel/flow_field.hpp"
#include "kernel/rigid_body.hpp"
#include "kernel/stepper.hpp"
#include "kernel/track.hpp"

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
  TrackStations stations;      // downrange stations of the cross-range envelope (none by default)

  // unit horizontal axis of the cross-range: up x downrange
  Vec3d CrossRangeAxis() const;
  // horizontal unit axes of downrange and cross-range
  TrackAxes Axes() const;
};

template <class V>
class BodySystem {
 public:
  static constexpr int kWidth = LaneTraits<V>::kWidth;

  // `hints` holds kWidth field-search hints that persist between steps.
  BodySystem(const SimulationModel& model, const BodyParams<V>& body, FieldHint* hints)
      : model_(model), body_(body), hints_(hints), up_W_(model.env.up_W()) {}

  BodyState<V> Derivative(const V& t_s, const BodyState<V>& x) {
    AeroEval<V> e;
    return Evaluate(t_s, x, &e);
  }
  // Derivative plus the aero quantities (for history rows).
  BodyState<V> Evaluate(const V& t_s, const BodyState<V>& x, AeroEval<V>* e) {
    const LocalAir<V> air = AirAt(t_s, x.p_W());
    const BodyState<V> dx = Derivatives(model_.tables, model_.dynamics, body_, x, air, model_.env.earth, e);
    out_of_table_ = out_of_table_ || e->out_of_table;
    rate_clamped_ = rate_clamped_ || e->rate_clamped;
    return dx;
  }

  void ResetFlags() { out_of_table_ = rate_clamped_ = atmosphere_clamped_ = NoLanes<V>(); }
  MaskOf<V> OutOfTable() const { return out_of_table_; }
  MaskOf<V> RateClamped() const { return rate_clamped_; }
  MaskOf<V> AtmosphereClamped() const { return atmosphere_clamped_; }
  const Environment& environment() const { return model_.env; }
  // The environment's up direction, computed once with the system.
  const Vec3d& up_W() const { return up_W_; }
  const BodyParams<V>& body() const { return body_; }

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
  // The air at p_W: the CFD field's gas state where a lane is inside the
  // field, the ambient model (atmosphere and wind) elsewhere. The ambient
  // model is evaluated only when some lane needs it: inside a field it is
  // the larger part of the environment's cost.
  LocalAir<V> AirAt(const V& t_s, const Vec3<V>& p_W) {
    const Environment& env = model_.env;
    const V zero(0.0), inf(std::numeric_limits<double>::infinity());
    LocalAir<V> la{{zero, zero, zero, zero, zero}, {zero, zero, zero}, GravityAt(env, p_W, up_W_)};
    cell_size_m_ = inf;
    MaskOf<V> in_field = NoLanes<V>();
    if (env.field) in_field = SampleField(t_s, p_W, &la);
    if (!AllOf(in_field)) {
      const Ambient<V> amb = SampleAmbient(env, p_W, up_W_);
      la.air = {Select(in_field, la.air.rho, amb.air.rho), Select(in_field, la.air.p, amb.air.p),
                Select(in_field, la.air.T, amb.air.T), Select(in_field, la.air.a, amb.air.a),
                Select(in_field, la.air.mu, amb.air.mu)};
      la.v_air_W = Select(in_field, la.v_air_W, amb.v_air_W);
      cell_size_m_ = Select(in_field, cell_size_m_, amb.cell_size_m);
      atmosphere_clamped_ = atmosphere_clamped_ || (amb.atmosphere_clamped && !in_field);
    }
    return la;
  }

  // A CFD field is sampled for the whole lane group through its batch
  // interface; returns the lanes inside its domain, whose gas state and cell
  // size it sets (viscosity by Sutherland's law, as US76 does).
  MaskOf<V> SampleField(const V& t_s, const Vec3<V>& p_W, LocalAir<V>* la) {
    double px[kWidth], py[kWidth], pz[kWidth], t[kWidth];
    StoreLanes(p_W.x, px);
    StoreLanes(p_W.y, py);
    StoreLanes(p_W.z, pz);
    StoreLanes(t_s, t);
    alignas(64) double gas[GasLanes::kQuantities * kWidth];
    bool inside[kWidth];
    const GasLanes g{gas, kWidth, inside};
    model_.env.field->SampleLanes(kWidth, px, py, pz, t, hints_, g);
    double in_d[kWidth];
    for (int i = 0; i < kWidth; ++i) in_d[i] = inside[i] ? 1.0 : 0.0;
    const MaskOf<V> in = LoadLanes<V>(in_d) > V(0.0);
    // outside lanes get harmless values (the ambient replaces them)
    auto quantity = [&](int q, double outside) { return Select(in, LoadLanes<V>(g.row(q)), V(outside)); };
    const V T_K = quantity(GasLanes::kT, 1.0);
    la->air = {quantity(GasLanes::kRho, 1.0), quantity(GasLanes::kP, 1.0), T_K, quantity(GasLanes::kA, 1.0),
               V(us76::kSutherlandBeta) * T_K * Sqrt(T_K) / (T_K + V(us76::kSutherlandS))};
    la->v_air_W = {quantity(GasLanes::kVx, 0.0), quantity(GasLanes::kVy, 0.0), quantity(GasLanes::kVz, 0.0)};
    cell_size_m_ = quantity(GasLanes::kCellSize, std::numeric_limits<double>::infinity());
    return in;
  }

  const SimulationModel& model_;
  const BodyParams<V>& body_;
  FieldHint* hints_;
  Vec3d up_W_;  // the environment's, once per system (not per evaluation)
  V cell_size_m_ = V(std::numeric_limits<double>::infinity());
  MaskOf<V> out_of_table_ = NoLanes<V>(), rate_clamped_ = NoLanes<V>(), atmosphere_clamped_ = NoLanes<V>();
};

}  // namespace dtraj
