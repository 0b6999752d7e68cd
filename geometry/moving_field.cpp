#include "geometry/moving_field.hpp"

#include <stdexcept>
#include <vector>

namespace dtraj {

MovingField::MovingField(std::shared_ptr<const FlowField> grid, std::shared_ptr<const Motion> motion,
                         GasVelocityFrame velocity)
    : grid_(std::move(grid)), motion_(std::move(motion)), velocity_(velocity) {
  if (!grid_ || !motion_) throw std::invalid_argument("a moving field needs a field and a motion");
}

Vec3d MovingField::VelocityW(const FramePose& P, const Vec3d& p_W, const Vec3d& v_F) const {
  const Vec3d v = P.VectorW(v_F);
  return velocity_ == GasVelocityFrame::kGrid ? v + P.PointVelocityW(p_W) : v;
}

bool MovingField::Sample(const Vec3d& p_W, double t_s, FieldHint* hint, GasSample* out) const {
  const FramePose P = motion_->At(t_s);
  if (!grid_->Sample(P.PointF(p_W), t_s, hint, out)) return false;
  out->v_air_W = VelocityW(P, p_W, out->v_air_W);
  return true;
}

void MovingField::SampleLanes(int n, const double* x_W, const double* y_W, const double* z_W, const double* t_s,
                              FieldHint* hints, const GasLanes& out) const {
  // the lanes' points in F (each at its own time), one batch lookup, then the
  // velocities back to W: lane by lane the same arithmetic as Sample
  thread_local std::vector<double> x, y, z;
  thread_local std::vector<FramePose> poses;
  x.resize(static_cast<std::size_t>(n)), y.resize(x.size()), z.resize(x.size()), poses.resize(x.size());
  for (int i = 0; i < n; ++i) {
    poses[i] = motion_->At(t_s[i]);
    const Vec3d p_F = poses[i].PointF({x_W[i], y_W[i], z_W[i]});
    x[i] = p_F.x, y[i] = p_F.y, z[i] = p_F.z;
  }
  grid_->SampleLanes(n, x.data(), y.data(), z.data(), t_s, hints, out);
  for (int i = 0; i < n; ++i) {
    if (!out.inside[i]) continue;
    const Vec3d v = VelocityW(poses[i], {x_W[i], y_W[i], z_W[i]},
                              {out.at(GasLanes::kVx, i), out.at(GasLanes::kVy, i), out.at(GasLanes::kVz, i)});
    out.at(GasLanes::kVx, i) = v.x, out.at(GasLanes::kVy, i) = v.y, out.at(GasLanes::kVz, i) = v.z;
  }
}

}  // namespace dtraj
