// Monte Carlo draws (io/dispersions.hpp, docs/case_format.md "[dispersions]").
#include "io/dispersions.hpp"

#include <algorithm>
#include <cmath>

#include "io/case_reader.hpp"
#include "io/units.hpp"
#include "kernel/euler.hpp"

namespace dtraj {

namespace {

// Beyond this many standard deviations the truncated normal uses its
// asymptotic tail (the inverse distribution function runs out of range
// near 37, where Phi underflows).
constexpr double kTailStart = 30.0;

// Truncation intervals narrower than this (in standard deviations) are
// sampled by a linearised density instead of differences of Phi.
constexpr double kNarrow = 1e-6;

// Standardised bounds are kept finite: an infinite one (a bound over 1e300
// standard deviations away) acts as 1e300.
constexpr double kFarBound = 1e300;

// Truncated standard normal on [a, b] with a < b <= 0 (the lower side), by
// the inverse distribution function at v in [0, 1] (increasing in v).
double LowerTruncatedNormal(double a, double b, double v) {
  if (b < -kTailStart) {
    // Asymptotic tail: y = -x in [t, s] with density ~ y exp(-y^2 / 2),
    // whose distribution function inverts in closed form; v = 1 gives y = t.
    const double t = -b, s = -a;
    const double w = -std::expm1(-0.5 * (s - t) * (s + t));  // 1 - exp(-(s^2 - t^2) / 2)
    const double y = std::sqrt(t * t - 2.0 * std::log1p(-(1.0 - v) * w));
    return -std::clamp(y, t, s);
  }
  const double pa = StandardNormalCdf(a), pb = StandardNormalCdf(b);
  return StandardNormalQuantile(pa + v * (pb - pa));
}

// Truncated standard normal on a narrow [a, b] with a + b >= 0, where
// differences of Phi lose their digits: the density exp(-x^2 / 2) is
// exp(-m (x - a)) there to within a factor 1 + (b - a)^2 / 8, m >= 0 the
// midpoint, and that inverts in closed form (increasing in v in [0, 1]).
double NarrowTruncatedNormal(double a, double b, double v) {
  const double m = 0.5 * (a + b), w = b - a;
  if (m * w == 0.0) return a + v * w;
  return a - std::log1p(v * std::expm1(-m * w)) / m;
}

}  // namespace

const char* DistKindName(DistKind k) {
  switch (k) {
    case DistKind::kFixed: return "fixed";
    case DistKind::kUniform: return "uniform";
    case DistKind::kNormal: return "normal";
    case DistKind::kTruncatedNormal: return "truncated_normal";
    case DistKind::kLognormal: return "lognormal";
    case DistKind::kDiscrete: return "discrete";
  }
  return "unknown";
}

double TruncatedStandardNormal(double a, double b, double u) {
  double x;
  if (b - a < kNarrow) {
    x = 0.5 * (a + b) >= 0.0 ? NarrowTruncatedNormal(a, b, u) : -NarrowTruncatedNormal(-b, -a, 1.0 - u);
  } else if (a >= 0.0) {
    // Work on the side of the mean that holds the interval's nearer end, so
    // that Phi is evaluated where it is small and keeps its relative accuracy
    // (X on [a, b] is -X on [-b, -a]).
    x = -LowerTruncatedNormal(-b, -a, 1.0 - u);  // 1 - u is exact: x stays increasing in u
  } else if (b <= 0.0) {
    x = LowerTruncatedNormal(a, b, u);
  } else {
    // the interval holds the mean: Phi is well conditioned at both ends
    const double pa = StandardNormalCdf(a), pb = StandardNormalCdf(b);
    x = StandardNormalQuantile(pa + u * (pb - pa));
  }
  return std::clamp(x, a, b);
}

std::size_t DiscreteIndex(const std::vector<double>& cumulative, double u) {
  const double target = u * cumulative.back();
  std::size_t i = static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), target) -
                                           cumulative.begin());
  // u * total may round up to total: take the last entry of nonzero weight
  if (i >= cumulative.size()) {
    i = cumulative.size() - 1;
    while (i > 0 && cumulative[i - 1] == cumulative[i]) --i;
  }
  return i;
}

double Distribution::Sample(SampleRng* rng) const {
  switch (kind) {
    case DistKind::kFixed: return value;
    case DistKind::kUniform: return std::min(min + (max - min) * rng->Uniform01(), max);
    case DistKind::kNormal: return mean + sd * rng->Normal();
    case DistKind::kTruncatedNormal: {
      const double a = std::clamp((min - mean) / sd, -kFarBound, kFarBound);
      const double b = std::clamp((max - mean) / sd, -kFarBound, kFarBound);
      return std::clamp(mean + sd * TruncatedStandardNormal(a, b, rng->Uniform01()), min, max);
    }
    case DistKind::kLognormal: return std::exp(mu + sigma * rng->Normal());
    case DistKind::kDiscrete: return values[DiscreteIndex(cumulative, rng->Uniform01())];
  }
  return value;
}

Distribution Scaled(Distribution d, double unit) {
  d.value *= unit;
  d.min *= unit;
  d.max *= unit;
  d.mean *= unit;
  d.sd *= unit;
  d.mu += std::log(unit);  // ln(unit X) = ln(unit) + ln X; sigma is unchanged
  for (double& v : d.values) v *= unit;
  return d;
}

Quatd UniformRotation(SampleRng* rng) {
  const double u1 = rng->Uniform01(), u2 = rng->Uniform01(), u3 = rng->Uniform01();
  const double r1 = std::sqrt(1.0 - u1), r2 = std::sqrt(u1);
  const double t1 = 2.0 * kPi * u2, t2 = 2.0 * kPi * u3;
  return Normalized(Quatd{r2 * std::cos(t2), r1 * std::sin(t1), r1 * std::cos(t1), r2 * std::sin(t2)});
}

Vec3d UniformUnitVector(SampleRng* rng) {
  const double z = 2.0 * rng->Uniform01() - 1.0;
  const double phi = 2.0 * kPi * rng->Uniform01();
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// --- the samples of a case ------------------------------------------------------

CaseSampleSource::CaseSampleSource(const Case& c) : c_(c) {
  for (const DebrisSpec& d : c.debris) {
    // BodyParams holds the reference point seen from the CM: the negated offset
    class_params_.push_back(
        MakeBodyParams(d.mass_kg, d.I_B, d.ref_area_m2, d.ref_length_m, -d.cm_offset_B_m, d.aero_id, d.cd_3dof));
    class_params_.back().ref_lengths_B = d.ref_lengths_m;
  }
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

void CaseSampleSource::Draw(std::size_t k, BodyInit* init, std::vector<double>* params, int* release_index,
                            int* debris_index) const {
  const std::size_t n_releases = c_.releases.size();
  const std::size_t r = c_.monte_carlo.enabled ? k % n_releases : k;
  const ReleaseSpec& rel = c_.releases[r];
  *init = rel.init;
  if (release_index) *release_index = static_cast<int>(r);
  if (debris_index) *debris_index = rel.debris_index;
  if (params) params->clear();
  if (!c_.monte_carlo.enabled) return;

  const DispersionSpec& d = c_.dispersions;
  const std::uint64_t seed = c_.monte_carlo.seed;
  const std::uint64_t sample = static_cast<std::uint64_t>(k);
  auto draw = [&](const Distribution& dist, std::uint32_t stream) {
    SampleRng rng(seed, sample, stream);
    return dist.Sample(&rng);
  };
  auto put = [&](double v) {
    if (params) params->push_back(v);
  };
  const Units u = UnitsOf(c_.units);  // the reported values are in the case's units

  // the body: the release's, or the drawn class's (per-row overrides of a
  // release CSV belong to the release's own class and do not carry over)
  if (!d.debris_classes.empty()) {
    SampleRng rng(seed, sample, kStreamDebris);
    const int cls = d.debris_classes[DiscreteIndex(d.debris_cumulative, rng.Uniform01())];
    init->params = class_params_[static_cast<std::size_t>(cls)];
    if (debris_index) *debris_index = cls;
  }

  BodyState<double>& x = init->x0;
  Vec3d p = x.p_W(), v = x.v_W();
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
  x.set_p_W(p);
  x.set_v_W(v);

  // the level frame at the release (local NED with the Earth model), as the case reader composes it
  const Quatd q_WL = LevelFrameAt(c_.model.env, rel.init.x0.p_W());
  if (d.attitude == AttitudeDispersion::kUniform) {
    SampleRng rng(seed, sample, kStreamAttitude);
    const Quatd q_WB = UniformRotation(&rng);
    x.set_q_WB(q_WB);
    const Euler321 e = Euler321FromQuat(Conj(q_WL) * q_WB);
    put(e.psi * kRadToDeg);
    put(e.theta * kRadToDeg);
    put(e.phi * kRadToDeg);
  } else if (d.attitude == AttitudeDispersion::kEuler) {
    // the same composition as the case reader's, so zero offsets give the release's attitude
    double deg[3] = {rel.euler_deg.x, rel.euler_deg.y, rel.euler_deg.z};
    for (std::uint32_t i = 0; i < 3; ++i) {
      if (const std::optional<Distribution>& dist = d.euler_deg[i]) deg[i] += draw(*dist, kStreamAttitude + i);
    }
    const Euler321 e{deg[0] * kDegToRad, deg[1] * kDegToRad, deg[2] * kDegToRad};
    x.set_q_WB(Normalized(q_WL * QuatFromEuler321(e)));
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
    BodyParams<double>& b = init->params;
    double mass = b.mass_kg;
    Mat3d I = b.I_B;
    Vec3d ref = b.p_BcmRef_B;
    if (d.mass_scale) {
      const double s = draw(*d.mass_scale, kStreamMassScale);
      mass *= s;
      put(s);
      put(mass / u.mass);
    }
    if (d.inertia_scale) {
      const double s = draw(*d.inertia_scale, kStreamInertiaScale);
      for (double& e : I.m) e *= s;
      put(s);
    }
    if (d.cm_offset_scale) {
      const double s = draw(*d.cm_offset_scale, kStreamCmOffsetScale);
      ref = s * ref;
      put(s);
    }
    const Vec3d lengths = b.ref_lengths_B;
    b = MakeBodyParams(mass, I, b.ref_area_m2, b.ref_length_m, ref, static_cast<int>(b.aero_id), b.cd_3dof);
    b.ref_lengths_B = lengths;
  }
}

}  // namespace dtraj
