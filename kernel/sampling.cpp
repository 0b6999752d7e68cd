// Sampling maths (kernel/sampling.hpp).
#include "kernel/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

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

Distribution Distribution::Fixed(double value) {
  Distribution d;
  d.value = value;
  return d;
}

Distribution Distribution::Uniform(double min, double max) {
  Distribution d;
  d.kind = DistKind::kUniform;
  d.min = min;
  d.max = max;
  return d;
}

Distribution Distribution::Normal(double mean, double sd) {
  Distribution d;
  d.kind = DistKind::kNormal;
  d.mean = mean;
  d.sd = sd;
  return d;
}

Distribution Distribution::TruncatedNormal(double mean, double sd, double min, double max) {
  Distribution d = Normal(mean, sd);
  d.kind = DistKind::kTruncatedNormal;
  d.min = min;
  d.max = max;
  return d;
}

Distribution Distribution::Lognormal(double mu, double sigma) {
  Distribution d;
  d.kind = DistKind::kLognormal;
  d.mu = mu;
  d.sigma = sigma;
  return d;
}

Distribution Distribution::Discrete(std::vector<double> values, const std::vector<double>& weights) {
  Distribution d;
  d.kind = DistKind::kDiscrete;
  double sum = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    sum += weights.empty() ? 1.0 : i < weights.size() ? weights[i] : 0.0;
    d.cumulative.push_back(sum);
  }
  d.values = std::move(values);
  return d;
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

}  // namespace dtraj
