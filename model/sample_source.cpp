// The samples of a built model (model/sample_source.hpp, docs/case_format.md "[dispersions]").
#include "model/sample_source.hpp"

#include <cmath>

#include "kernel/euler.hpp"
#include "model/model.hpp"

namespace dtraj {

CaseSampleSource::CaseSampleSource(const Case& c) : c_(c) {
  for (const DebrisSpec& d : c.debris) class_params_.push_back(MakeBody(d));
  release_times_ = c.monte_carlo.enabled && c.dispersions.release_time_s.has_value();
  for (const ReleaseSpec& r : c.releases) release_times_ = release_times_ || r.init.t0_s != 0.0;
}

bool CaseSampleSource::monte_carlo() const { return c_.monte_carlo.enabled; }

std::size_t CaseSampleSource::size() const {
  return c_.monte_carlo.enabled ? static_cast<std::size_t>(c_.monte_carlo.samples) : c_.releases.size();
}

std::string CaseSampleSource::SampleId(std::size_t k) const {
  if (!c_.monte_carlo.enabled) return c_.releases[k].id;
  return "sample_" + std::to_string(k);
}

std::vector<std::string> CaseSampleSource::ParameterNames() const {
  std::vector<std::string> names;
  if (release_times_) names.push_back("t_release_s");  // with or without Monte Carlo
  if (!c_.monte_carlo.enabled) return names;
  const DispersionSpec& d = c_.dispersions;
  const Units u = UnitsOf(c_.units);
  const std::string L = u.length_name, V = u.velocity_name;
  for (int i = 0; i < 3; ++i) {
    if (d.position_m[i]) names.push_back(std::string("d") + "xyz"[i] + "_" + L);
  }
  for (int i = 0; i < 3; ++i) {
    if (d.velocity_mps[i]) names.push_back(std::string("dv") + "xyz"[i] + "_" + V);
  }
  if (d.attitude != AttitudeDispersion::kNone) names.insert(names.end(), {"psi0_deg", "theta0_deg", "phi0_deg"});
  if (d.RateDispersed()) names.insert(names.end(), {"rate0_degps", "p0_degps", "q0_degps", "r0_degps"});
  if (d.mass_scale) names.insert(names.end(), {"mass_scale", std::string("mass_") + u.mass_name});
  if (d.inertia_scale) names.push_back("inertia_scale");
  if (d.cm_offset_scale) names.push_back("cm_offset_scale");
  return names;
}

BodyInit CaseSampleSource::Make(std::size_t k) const {
  BodyInit init;
  Draw(k, &init, nullptr, nullptr, nullptr);
  return init;
}

bool CaseSampleSource::weighted() const { return c_.monte_carlo.enabled && c_.dispersions.Weighted(); }

void CaseSampleSource::Draw(std::size_t k, BodyInit* init, std::vector<double>* params, int* release_index,
                            int* debris_index, double* weight, std::vector<StreamDraw>* draws) const {
  if (draws) draws->clear();
  double log_weight = 0.0;  // ln of the likelihood ratio of the draws so far
  struct SetWeight {  // on every way out
    double* out;
    const double& log_w;
    ~SetWeight() {
      if (out) *out = log_w == 0.0 ? 1.0 : std::exp(log_w);
    }
  } set_weight{weight, log_weight};
  const std::size_t n_releases = c_.releases.size();
  const std::size_t r = c_.monte_carlo.enabled ? k % n_releases : k;
  const ReleaseSpec& rel = c_.releases[r];
  *init = rel.init;
  if (release_index) *release_index = static_cast<int>(r);
  if (debris_index) *debris_index = rel.debris_index;
  if (params) params->clear();

  const DispersionSpec& d = c_.dispersions;
  const std::uint64_t seed = c_.monte_carlo.seed;
  const std::uint64_t sample = static_cast<std::uint64_t>(k);
  auto draw = [&](const Distribution& dist, std::uint32_t stream) {
    SampleRng rng(seed, sample, stream);
    const double x = dist.SampleWeighted(&rng, &log_weight);
    if (draws) draws->push_back({stream, x});
    return x;
  };
  // the release time (absolute, as the fields, surfaces and end.t_max see it): the release's, plus a draw
  if (c_.monte_carlo.enabled && d.release_time_s) init->t0_s += draw(*d.release_time_s, kStreamReleaseTime);
  if (release_times_ && params) params->push_back(init->t0_s);
  if (!c_.monte_carlo.enabled) return;

  auto put = [&](double v) {
    if (params) params->push_back(v);
  };
  const Units u = UnitsOf(c_.units);  // the reported values are in the case's units

  // the body: the release's, or the drawn class's (per-row overrides of a
  // release CSV belong to the release's own class and do not carry over)
  if (!d.debris_classes.empty()) {
    SampleRng rng(seed, sample, kStreamDebris);
    const bool proposed = !d.debris_proposal_cumulative.empty();
    const std::size_t i = DiscreteIndex(proposed ? d.debris_proposal_cumulative : d.debris_cumulative, rng.Uniform01());
    if (proposed) {  // the class's probability, nominal over proposed
      const auto share = [i](const std::vector<double>& c) { return (c[i] - (i > 0 ? c[i - 1] : 0.0)) / c.back(); };
      log_weight += std::log(share(d.debris_cumulative)) - std::log(share(d.debris_proposal_cumulative));
    }
    if (draws) draws->push_back({kStreamDebris, static_cast<double>(i)});
    const int cls = d.debris_classes[i];
    init->params = class_params_[static_cast<std::size_t>(cls)];
    if (debris_index) *debris_index = cls;
  }

  BodyState<double>& x = init->x0;
  // A release in a moving frame flies from where the frame is at this
  // sample's release time; its position and velocity disperse in the frame's
  // axes (about the point of the vehicle it leaves).
  const bool in_frame = rel.frame >= 0;
  const FramePose pose =
      in_frame ? c_.motions[static_cast<std::size_t>(rel.frame)].At(init->t0_s) : FramePose{};
  const Quatd q_W_euler = in_frame ? pose.q_WF : rel.q_W_euler;
  Vec3d p = in_frame ? rel.p_F : x.p_W(), v = in_frame ? rel.v_F : x.v_W();
  double* pc[3] = {&p.x, &p.y, &p.z};
  double* vc[3] = {&v.x, &v.y, &v.z};
  for (std::uint32_t i = 0; i < 3; ++i) {
    if (const std::optional<Distribution>& dist = d.position_m[i]) {
      const double dx = draw(*dist, kStreamPosition + i);
      *pc[i] += dx;
      put(dx / u.length);
    }
  }
  for (std::uint32_t i = 0; i < 3; ++i) {
    if (const std::optional<Distribution>& dist = d.velocity_mps[i]) {
      const double dv = draw(*dist, kStreamVelocity + i);
      *vc[i] += dv;
      put(dv / u.velocity);
    }
  }
  if (in_frame) {
    x = StateInFrame(pose, p, v, rel.euler_deg, rel.w_rel_B);
  } else {
    x.set_p_W(p);
    x.set_v_W(v);
  }

  if (d.attitude == AttitudeDispersion::kUniform) {
    // reported relative to the level frame at the release (local NED with the Earth model)
    const Quatd q_WL = LevelFrameAt(c_.model.env, rel.init.x0.p_W());
    SampleRng rng(seed, sample, kStreamAttitude);
    const Quatd q_WB = UniformRotation(&rng);
    x.set_q_WB(q_WB);
    const Euler321 e = Euler321FromQuat(Conj(q_WL) * q_WB);
    put(e.psi * kRadToDeg);
    put(e.theta * kRadToDeg);
    put(e.phi * kRadToDeg);
  } else if (d.attitude == AttitudeDispersion::kEuler) {
    // the release's composition, so zero offsets give the release's attitude
    double deg[3] = {rel.euler_deg.x, rel.euler_deg.y, rel.euler_deg.z};
    for (std::uint32_t i = 0; i < 3; ++i) {
      if (const std::optional<Distribution>& dist = d.euler_deg[i]) deg[i] += draw(*dist, kStreamAttitude + i);
    }
    x.set_q_WB(AttitudeFrom(q_W_euler, Vec3d{deg[0], deg[1], deg[2]}));
    for (double a : deg) put(a);
  }

  if (d.RateDispersed()) {
    const Vec3d w0 = x.w_B();
    const double nominal = Norm(w0);  // [rad/s]
    const double magnitude_deg = d.rate_magnitude_degps ? draw(*d.rate_magnitude_degps, kStreamRateMagnitude)
                                                        : nominal * kRadToDeg;
    const double magnitude = d.rate_magnitude_degps ? magnitude_deg * kDegToRad : nominal;
    Vec3d w{0, 0, 0};
    if (d.rate_direction == RateDirection::kUniform) {
      SampleRng rng(seed, sample, kStreamRateDirection);
      w = magnitude * UniformUnitVector(&rng);
    } else if (nominal > 0.0) {
      w = (magnitude / nominal) * w0;  // the release's rates when the magnitude is theirs
    }
    x.set_w_B(w);
    put(magnitude_deg);
    put(w.x * kRadToDeg);
    put(w.y * kRadToDeg);
    put(w.z * kRadToDeg);
  }

  if (d.mass_scale || d.inertia_scale || d.cm_offset_scale) {
    BodySpec b = BodySpecOf(init->params);
    if (d.mass_scale) {
      const double s = draw(*d.mass_scale, kStreamMassScale);
      b.mass_kg *= s;
      put(s);
      put(b.mass_kg / u.mass);
    }
    if (d.inertia_scale) {
      const double s = draw(*d.inertia_scale, kStreamInertiaScale);
      for (double& e : b.I_B.m) e *= s;
      put(s);
    }
    if (d.cm_offset_scale) {
      const double s = draw(*d.cm_offset_scale, kStreamCmOffsetScale);
      b.cm_offset_B_m = s * b.cm_offset_B_m;
      put(s);
    }
    init->params = MakeBody(b);
  }
}

}  // namespace dtraj
