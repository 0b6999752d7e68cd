// Prescribed rigid motions (kernel/motion.hpp).
#include "kernel/motion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace dtraj {
namespace {

bool Finite(const Vec3d& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string Entry(const std::string& name, std::size_t i) {
  return "motion '" + name + "', entry " + std::to_string(i + 1) + ": ";
}

// The rotation vector theta n of a unit quaternion with w >= 0 (its shorter arc).
Vec3d RotationVector(const Quatd& q) {
  const Vec3d v{q.x, q.y, q.z};
  const double s = Norm(v);
  if (s < 1e-8) return (2.0 / q.w) * v;  // theta / s = 2 atan2(s, w) / s to O(s^2)
  return (2.0 * std::atan2(s, q.w) / s) * v;
}

// q rotated on by the body-axes rotation vector r (q (x) exp(r / 2)).
Quatd Advance(const Quatd& q, const Vec3d& r_F) {
  const double theta = Norm(r_F);
  if (theta == 0.0) return q;
  return Normalized(q * AxisAngle((1.0 / theta) * r_F, theta));
}

// v / h component by component (not (1 / h) v, whose 1 / h overflows for a
// subnormal h and turns a zero difference into 0 * inf = NaN).
Vec3d Over(const Vec3d& v, double h) { return {v.x / h, v.y / h, v.z / h}; }

Vec3d Unit(const Vec3d& v, const char* what) {
  const double n = Norm(v);
  if (!(n > 0.0) || !std::isfinite(n)) throw std::invalid_argument(std::string(what) + ": expected a nonzero, finite vector");
  return (1.0 / n) * v;
}

}  // namespace

Motion Motion::Fixed(std::string name, const Vec3d& p_W, const Quatd& q_WF) {
  return Table(std::move(name), {0.0}, {p_W}, {q_WF});
}

Motion Motion::Table(std::string name, std::vector<double> t_s, std::vector<Vec3d> p_W, std::vector<Quatd> q_WF,
                     std::vector<Vec3d> v_W) {
  const std::size_t n = t_s.size();
  if (n == 0) throw std::invalid_argument("motion '" + name + "': expected at least one time");
  if (p_W.size() != n || q_WF.size() != n || (!v_W.empty() && v_W.size() != n))
    throw std::invalid_argument("motion '" + name + "': expected one position, attitude (and velocity, if any) per time");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t_s[i])) throw std::invalid_argument(Entry(name, i) + "time is not finite");
    if (i > 0 && !(t_s[i] > t_s[i - 1]))
      throw std::invalid_argument(Entry(name, i) + "times must increase (this one is not after the one before)");
    if (!Finite(p_W[i]) || (!v_W.empty() && !Finite(v_W[i])))
      throw std::invalid_argument(Entry(name, i) + "position or velocity is not finite");
    const double qn = std::sqrt(NormSq(q_WF[i]));
    if (!(qn > 1e-12) || !std::isfinite(qn)) throw std::invalid_argument(Entry(name, i) + "attitude quaternion is zero");
    q_WF[i] = Normalized(q_WF[i]);
    // the same hemisphere as the one before, so that each slerp takes the shorter arc
    if (i > 0) {
      const Quatd& a = q_WF[i - 1];
      const Quatd& b = q_WF[i];
      if (a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z < 0.0) q_WF[i] = {-b.w, -b.x, -b.y, -b.z};
    }
  }
  Motion m;
  m.kind_ = Kind::kTable;
  m.name_ = std::move(name);
  if (v_W.empty()) {
    // three-point derivatives, exact for quadratics; a straight line for two points; none for one
    v_W.assign(n, Vec3d{0, 0, 0});
    if (n >= 2) {
      std::vector<Vec3d> d(n - 1);
      std::vector<double> h(n - 1);
      for (std::size_t i = 0; i + 1 < n; ++i) {
        h[i] = t_s[i + 1] - t_s[i];
        d[i] = Over(p_W[i + 1] - p_W[i], h[i]);
      }
      if (n == 2) {
        v_W[0] = v_W[1] = d[0];
      } else {
        v_W[0] = d[0] - (h[0] / (h[0] + h[1])) * (d[1] - d[0]);
        for (std::size_t i = 1; i + 1 < n; ++i) v_W[i] = (1.0 / (h[i - 1] + h[i])) * (h[i] * d[i - 1] + h[i - 1] * d[i]);
        v_W[n - 1] = d[n - 2] + (h[n - 2] / (h[n - 3] + h[n - 2])) * (d[n - 2] - d[n - 3]);
      }
    }
    // times so close (or positions so far apart) that the speed is beyond the range of doubles
    for (std::size_t i = 0; i < n; ++i) {
      if (!Finite(v_W[i]))
        throw std::invalid_argument(Entry(m.name_, i) +
                                    "the velocity estimated from the positions is not finite (times too close "
                                    "for the distance moved)");
    }
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Quatd dq = Normalized(Conj(q_WF[i]) * q_WF[i + 1]);  // w >= 0: same hemisphere
    m.w_F_.push_back(Over(RotationVector(dq), t_s[i + 1] - t_s[i]));
    if (!Finite(m.w_F_.back()))
      throw std::invalid_argument(Entry(m.name_, i + 1) +
                                  "the angular velocity from the attitude before is not finite (times too close "
                                  "for the angle turned)");
  }
  m.t_ = std::move(t_s);
  m.p_ = std::move(p_W);
  m.q_ = std::move(q_WF);
  m.v_ = std::move(v_W);
  return m;
}

Motion Motion::Liftoff(std::string name, const Vec3d& p0_W, const Quatd& q0_WF, const LiftoffLaw& law) {
  if (!Finite(p0_W) || !std::isfinite(law.release_time_s) || !std::isfinite(law.acceleration_mps2) ||
      !Finite(law.drift_mps2_W) || !std::isfinite(law.roll_rate_radps))
    throw std::invalid_argument("motion '" + name + "': the lift-off law's values must be finite");
  Motion m;
  m.kind_ = Kind::kLiftoff;
  m.name_ = std::move(name);
  m.law_ = law;
  m.law_.direction_W = Unit(law.direction_W, "lift-off direction");
  m.law_.roll_axis_F = Unit(law.roll_axis_F, "lift-off roll axis");
  m.p_ = {p0_W};
  m.q_ = {Normalized(q0_WF)};
  return m;
}

FramePose Motion::At(double t) const {
  FramePose f;
  if (kind_ == Kind::kLiftoff) {
    const double tau = std::max(0.0, t - law_.release_time_s);
    const Vec3d a = law_.acceleration_mps2 * law_.direction_W + law_.drift_mps2_W;
    f.p_W = p_[0] + (0.5 * tau * tau) * a;
    f.v_W = tau * a;
    f.q_WF = Advance(q_[0], (law_.roll_rate_radps * tau) * law_.roll_axis_F);
    if (tau > 0.0) f.w_W = Rotate(ToMatrix(q_[0]), law_.roll_rate_radps * law_.roll_axis_F);
    return f;
  }
  const std::size_t n = t_.size();
  if (n == 1 || t < t_[0]) {  // at rest at the first pose (from t_0 on, the table's velocity)
    f.p_W = p_[0];
    f.q_WF = q_[0];
    return f;
  }
  if (t >= t_[n - 1]) {  // on with the last velocity and angular velocity
    const double dt = t - t_[n - 1];
    f.p_W = p_[n - 1] + dt * v_[n - 1];
    f.v_W = v_[n - 1];
    f.q_WF = Advance(q_[n - 1], dt * w_F_[n - 2]);
    f.w_W = Rotate(ToMatrix(q_[n - 1]), w_F_[n - 2]);
    return f;
  }
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double h = t_[i + 1] - t_[i], s = (t - t_[i]) / h;
  const double s2 = s * s, s3 = s2 * s;
  // cubic Hermite basis and its derivative in s
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  f.p_W = h00 * p_[i] + (h10 * h) * v_[i] + h01 * p_[i + 1] + (h11 * h) * v_[i + 1];
  f.v_W = (d00 / h) * p_[i] + d10 * v_[i] + (d01 / h) * p_[i + 1] + d11 * v_[i + 1];
  f.q_WF = Advance(q_[i], (s * h) * w_F_[i]);
  f.w_W = Rotate(ToMatrix(q_[i]), w_F_[i]);  // the slerp's axis is fixed in both F and W
  return f;
}

}  // namespace dtraj
