// A flow field whose grid moves rigidly with a prescribed motion (a plume
// solution in the rising vehicle's frame): points are located in the grid's
// own frame F at the sample's time, and the gas velocity is returned in W.
#pragma once

#include <memory>

#include "kernel/flow_field.hpp"
#include "kernel/motion.hpp"

namespace dtraj {

// What the solution's velocities are.
enum class GasVelocityFrame {
  kWorld,  // absolute (relative to W), in the grid's axes: v_W = R v_F (a moving-grid solver's output)
  kGrid,   // relative to the moving grid, in its axes: v_W = R v_F + v_F0 + w x (p - p_F0) (a vehicle-frame solution)
};

class MovingField final : public FlowField {
 public:
  // `grid` is the field in its frame F (as placed at the motion's identity).
  MovingField(std::shared_ptr<const FlowField> grid, std::shared_ptr<const Motion> motion, GasVelocityFrame velocity);

  bool Sample(const Vec3d& p_W, double t_s, FieldHint* hint, GasSample* out) const override;
  void SampleLanes(int n, const double* x_W, const double* y_W, const double* z_W, const double* t_s,
                   FieldHint* hints, const GasLanes& out) const override;

  const FlowField& grid() const { return *grid_; }
  const Motion& motion() const { return *motion_; }
  GasVelocityFrame velocity_frame() const { return velocity_; }

 private:
  // The gas velocity of a grid sample, in W.
  Vec3d VelocityW(const FramePose& P, const Vec3d& p_W, const Vec3d& v_F) const;
  std::shared_ptr<const FlowField> grid_;
  std::shared_ptr<const Motion> motion_;
  GasVelocityFrame velocity_;
};

}  // namespace dtraj
